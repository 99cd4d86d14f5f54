// Writing behavior documents in the canonical form: fixed key order, two-space indentation, empty
// optional fields left out, short mappings of names on one line. Same model, same bytes.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>

#include "scalar.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::model {

namespace {

using detail::append_double;
using detail::append_string;

constexpr std::size_t flow_width = 100;

class Writer {
 public:
  std::string take() { return std::move(out_); }

  void document(const Document& d) {
    out_.reserve(4096 + d.state_count() * 200);
    out_ += "format: ";
    out_ += std::to_string(current_format);
    out_ += '\n';
    text_field(0, "name", d.name, true);
    text_field(0, "description", d.description, true);
    text_field(0, "author", d.author, true);
    text_field(0, "date", d.date, false);
    if (!d.tags.empty()) names_field(0, "tags", d.tags);
    if (!d.parameters.empty()) {
      out_ += "parameters:\n";
      for (const auto& p : d.parameters) parameter(p);
    }
    if (!d.interface.outcomes.empty() || !d.interface.input_keys.empty() || !d.interface.output_keys.empty()) {
      out_ += "interface:\n";
      names_field(2, "outcomes", d.interface.outcomes);
      if (!d.interface.input_keys.empty()) names_field(2, "input_keys", d.interface.input_keys);
      if (!d.interface.output_keys.empty()) names_field(2, "output_keys", d.interface.output_keys);
    }
    if (!d.userdata.empty()) userdata(0, d.userdata);
    out_ += "root:\n";
    container_body(2, d.root, true);
  }

 private:
  void indent(int n) { out_.append(static_cast<std::size_t>(n), ' '); }

  void key(int n, std::string_view k) {
    indent(n);
    append_string(out_, k);
    out_ += ':';
  }

  void text_field(int n, std::string_view k, std::string_view value, bool always) {
    if (value.empty() && !always) return;
    key(n, k);
    out_ += ' ';
    append_string(out_, value, n + 2);  // "" when empty
    out_ += '\n';
  }

  template <typename Range, typename Text>
  void flow_list(const Range& items, Text text_of) {
    out_ += '[';
    bool first = true;
    for (const auto& item : items) {
      if (!first) out_ += ", ";
      first = false;
      append_string(out_, text_of(item));
    }
    out_ += ']';
  }

  void names_field(int n, std::string_view k, const std::vector<Name>& names) {
    key(n, k);
    out_ += ' ';
    flow_list(names, [](const Name& x) -> std::string_view { return x.text; });
    out_ += '\n';
  }

  void names_field(int n, std::string_view k, const std::vector<std::string>& names) {
    key(n, k);
    out_ += ' ';
    flow_list(names, [](const std::string& x) -> std::string_view { return x; });
    out_ += '\n';
  }

  void number_field(int n, std::string_view k, double v) {
    key(n, k);
    out_ += ' ';
    append_double(out_, v, false);
    out_ += '\n';
  }

  void position_value(const Position& p) {
    out_ += '[';
    append_double(out_, p.x, false);
    out_ += ", ";
    append_double(out_, p.y, false);
    out_ += ']';
  }

  void position_field(int n, std::string_view k, const Position& p) {
    key(n, k);
    out_ += ' ';
    position_value(p);
    out_ += '\n';
  }

  /// A value that fits on the line after "key:" (a scalar, an empty or short flat list).
  [[nodiscard]] static bool inline_value(const Value& v) {
    if (v.is_array()) {
      if (v.size() > 16) return false;
      for (const auto& x : v) {
        if (x.is_array() || x.is_object()) return false;
        if (x.is_string() && (x.get_ref<const std::string&>().size() > 40 ||
                              x.get_ref<const std::string&>().find('\n') != std::string::npos)) {
          return false;
        }
      }
      return true;
    }
    return !v.is_object() || v.empty();
  }

  void scalar(const Value& v, int block_indent) {
    switch (v.type()) {
      case Value::value_t::null: out_ += "null"; break;
      case Value::value_t::boolean: out_ += v.get<bool>() ? "true" : "false"; break;
      case Value::value_t::number_integer: out_ += std::to_string(v.get<std::int64_t>()); break;
      case Value::value_t::number_unsigned: out_ += std::to_string(v.get<std::uint64_t>()); break;
      case Value::value_t::number_float: append_double(out_, v.get<double>(), true); break;
      case Value::value_t::string: append_string(out_, v.get_ref<const std::string&>(), block_indent); break;
      case Value::value_t::array:
        out_ += '[';
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (i) out_ += ", ";
          scalar(v[i], -1);
        }
        out_ += ']';
        break;
      case Value::value_t::object: out_ += "{}"; break;
      default: out_ += "null"; break;  // binary and discarded values never come from the reader
    }
  }

  /// Writes the rest of a "key:" line for `v`, then its block lines (deeper than `n`).
  void value_after_key(int n, const Value& v) {
    if (inline_value(v)) {
      out_ += ' ';
      scalar(v, n + 2);
      out_ += '\n';
      return;
    }
    out_ += '\n';
    block_value(n + 2, v);
  }

  /// A non-inline value as block lines at indentation `n`.
  void block_value(int n, const Value& v) {
    if (v.is_object()) {
      for (const auto& [k, x] : v.items()) {
        key(n, k);
        value_after_key(n, x);
      }
      return;
    }
    for (const auto& x : v) {
      indent(n);
      out_ += '-';
      if (inline_value(x)) {
        out_ += ' ';
        scalar(x, n + 2);
        out_ += '\n';
      } else if (x.is_object()) {
        // "- key: value" with the following keys aligned under the first one.
        bool first = true;
        for (const auto& [k, y] : x.items()) {
          if (first) {
            out_ += ' ';
            append_string(out_, k);
            out_ += ':';
            first = false;
          } else {
            key(n + 2, k);
          }
          value_after_key(n + 2, y);
        }
      } else {
        out_ += '\n';
        block_value(n + 2, x);
      }
    }
  }

  void parameter(const BehaviorParameter& p) {
    out_ += "  - name: ";
    append_string(out_, p.name);
    out_ += '\n';
    out_ += "    type: ";
    out_ += to_string(p.type);
    out_ += '\n';
    text_field(4, "label", p.label, false);
    text_field(4, "hint", p.hint, false);
    if (p.default_value) {
      key(4, "default");
      value_after_key(4, *p.default_value);
    }
    if (p.min) number_field(4, "min", *p.min);
    if (p.max) number_field(4, "max", *p.max);
    if (!p.options.empty()) names_field(4, "options", p.options);
  }

  void userdata(int n, const std::vector<UserdataEntry>& entries) {
    key(n, "userdata");
    out_ += '\n';
    for (const auto& e : entries) {
      key(n + 2, e.key);
      value_after_key(n + 2, e.value);
    }
  }

  template <typename Item, typename First, typename Second>
  void pairs(int n, std::string_view k, const std::vector<Item>& items, First first, Second second) {
    // On one line when short; else one entry per line.
    std::string line;
    line += '{';
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i) line += ", ";
      append_string(line, first(items[i]));
      line += ": ";
      append_string(line, second(items[i]));
    }
    line += '}';
    if (line.size() + static_cast<std::size_t>(n) + k.size() + 2 <= flow_width) {
      key(n, k);
      out_ += ' ';
      out_ += line;
      out_ += '\n';
      return;
    }
    key(n, k);
    out_ += '\n';
    for (const auto& item : items) {
      key(n + 2, first(item));
      out_ += ' ';
      append_string(out_, second(item));
      out_ += '\n';
    }
  }

  void parameters(int n, const std::vector<ParameterValue>& values) {
    key(n, "parameters");
    out_ += '\n';
    for (const auto& p : values) {
      key(n + 2, p.name);
      if (p.is_reference()) {
        out_ += " !param ";
        append_string(out_, p.reference);
        out_ += '\n';
      } else {
        value_after_key(n + 2, p.literal);
      }
    }
  }

  void container_body(int n, const Container& c, bool root) {
    if (root) {
      key(n, "container");
      out_ += ' ';
      out_ += to_string(c.kind);
      out_ += '\n';
    }
    if (!root) {
      if (!c.outcomes.empty()) names_field(n, "outcomes", c.outcomes);
      if (!c.input_keys.empty()) names_field(n, "input_keys", c.input_keys);
      if (!c.output_keys.empty()) names_field(n, "output_keys", c.output_keys);
      if (!c.userdata.empty()) userdata(n, c.userdata);
    }
    container_tail(n, c, root);
  }

  void container_tail(int n, const Container& c, bool /*root*/) {
    if (!c.initial.text.empty()) {
      key(n, "initial");
      out_ += ' ';
      append_string(out_, c.initial.text);
      out_ += '\n';
    }
    if (!c.conditions.empty()) {
      key(n, "conditions");
      out_ += '\n';
      for (const auto& cond : c.conditions) {
        indent(n + 2);
        out_ += "- outcome: ";
        append_string(out_, cond.outcome);
        out_ += '\n';
        pairs(
            n + 4, "when", cond.when, [](const Transition& t) -> std::string_view { return t.outcome; },
            [](const Transition& t) -> std::string_view { return t.target; });
      }
    }
    if (!c.layout.empty()) {
      key(n, "layout");
      out_ += '\n';
      if (!c.layout.outcomes.empty()) {
        key(n + 2, "outcomes");
        out_ += '\n';
        for (const auto& [name, p] : c.layout.outcomes) position_field(n + 4, name, p);
      }
      if (!c.layout.notes.empty()) {
        key(n + 2, "notes");
        out_ += '\n';
        for (const auto& note : c.layout.notes) {
          indent(n + 4);
          out_ += "- text: ";
          append_string(out_, note.text, n + 8);
          out_ += '\n';
          position_field(n + 6, "position", note.position);
          if (note.size) position_field(n + 6, "size", *note.size);
        }
      }
    }
    if (!c.states.empty()) {
      key(n, "states");
      out_ += '\n';
      for (const auto& s : c.states) state(n + 2, s);
    } else {
      key(n, "states");
      out_ += " []\n";
    }
  }

  void state(int n, const State& s) {
    indent(n);
    out_ += "- name: ";
    append_string(out_, s.name);
    out_ += '\n';
    const int m = n + 2;
    switch (s.kind) {
      case StateKind::implementation: key(m, "implementation"); break;
      case StateKind::behavior: key(m, "behavior"); break;
      case StateKind::container: key(m, "container"); break;
    }
    out_ += ' ';
    if (s.kind == StateKind::container) {
      out_ += to_string(s.container.kind);
    } else {
      append_string(out_, s.implementation);
    }
    out_ += '\n';
    if (s.kind != StateKind::container && !s.parameters.empty()) parameters(m, s.parameters);
    if (s.kind == StateKind::container) {
      const Container& c = s.container;
      if (!c.outcomes.empty()) names_field(m, "outcomes", c.outcomes);
      if (!c.input_keys.empty()) names_field(m, "input_keys", c.input_keys);
      if (!c.output_keys.empty()) names_field(m, "output_keys", c.output_keys);
      if (!c.userdata.empty()) userdata(m, c.userdata);
    }
    if (!s.transitions.empty()) {
      pairs(
          m, "transitions", s.transitions, [](const Transition& t) -> std::string_view { return t.outcome; },
          [](const Transition& t) -> std::string_view { return t.target; });
    }
    if (!s.autonomy.empty()) {
      pairs(
          m, "autonomy", s.autonomy, [](const AutonomyGuard& a) -> std::string_view { return a.outcome; },
          [](const AutonomyGuard& a) -> std::string_view { return to_string(a.level); });
    }
    if (!s.remapping.empty()) {
      pairs(
          m, "remapping", s.remapping, [](const KeyRemap& r) -> std::string_view { return r.key; },
          [](const KeyRemap& r) -> std::string_view { return r.to; });
    }
    if (s.rate_hz && s.kind == StateKind::implementation) number_field(m, "rate", *s.rate_hz);
    if (s.position) position_field(m, "position", *s.position);
    if (s.kind == StateKind::container) container_tail(m, s.container, false);
  }

  std::string out_;
};

/// A file descriptor that closes itself.
class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& file, int error) {
  throw std::filesystem::filesystem_error(what, file, std::error_code(error, std::generic_category()));
}

}  // namespace

std::string write_document(const Document& document) {
  Writer w;
  w.document(document);
  return w.take();
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::string temp = (dir / ("." + file.filename().string() + ".XXXXXX")).string();
  Fd fd(::mkstemp(temp.data()));
  if (fd.get() < 0) fail("cannot create a temporary file beside the document", file, errno);
  struct Cleanup {
    std::string path;
    bool armed = true;
    ~Cleanup() {
      if (armed) ::unlink(path.c_str());
    }
  } cleanup{temp};
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd.get(), p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write the document", file, errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fchmod(fd.get(), 0644) != 0) fail("cannot set the document's permissions", file, errno);
  if (::fsync(fd.get()) != 0) fail("cannot flush the document to disk", file, errno);
  if (::close(fd.release()) != 0) fail("cannot close the document", file, errno);
  if (::rename(temp.c_str(), file.c_str()) != 0) fail("cannot replace the document", file, errno);
  cleanup.armed = false;
  // Make the rename itself durable.
  Fd dfd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY));
  if (dfd.get() >= 0) (void)::fsync(dfd.get());
}

void save_document(const Document& document, const std::filesystem::path& file) {
  write_file_atomically(file, write_document(document));
}

}  // namespace tandem::model
