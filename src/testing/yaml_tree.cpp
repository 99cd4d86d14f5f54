// YAML text -> a tree of located nodes, from libfyaml's event stream (see yaml_tree.hpp).

#include "yaml_tree.hpp"

#include <libfyaml.h>

#include <algorithm>
#include <memory>

#include "scalar.hpp"  // src/model: the YAML 1.2 core-schema scalars behavior documents use

namespace tandem::testing::detail {

namespace {

using model::Diagnostic;
using model::Location;

constexpr int max_depth = 64;

struct ParserDeleter {
  void operator()(fy_parser* p) const noexcept { fy_parser_destroy(p); }
};
struct DiagDeleter {
  void operator()(fy_diag* d) const noexcept { fy_diag_destroy(d); }
};

class TreeReader {
public:
  TreeReader(std::string_view text, const std::string& file, std::vector<Diagnostic>& out)
      : text_(text), file_(file), out_(out) {}

  std::optional<YamlNode> read() {
    if (const std::size_t bad = model::detail::invalid_utf8(text_); bad != std::string_view::npos) {
      error("encoding-invalid",
            "the text is not valid UTF-8 (byte " + std::to_string(bad) + "): save the file as UTF-8",
            location_of_offset(bad));
      return std::nullopt;
    }
    if (!open()) return std::nullopt;
    if (!next() || !next()) return std::nullopt;  // STREAM_START, then DOCUMENT_START or STREAM_END
    if (type() == FYET_STREAM_END) return std::nullopt;
    if (type() != FYET_DOCUMENT_START || !next()) return std::nullopt;
    std::optional<YamlNode> root = node(0);
    if (fatal_ || !root) return fatal_ ? std::nullopt : root;
    if (!next() || !next()) return fatal_ ? std::nullopt : root;  // DOCUMENT_END, then STREAM_END or more
    if (type() == FYET_DOCUMENT_START) {
      error("yaml-unsupported", "the file holds more than one YAML document: put each test in its own file", here_);
    }
    return root;
  }

private:
  bool open() {
    fy_diag_cfg dcfg;
    fy_diag_cfg_default(&dcfg);
    dcfg.fp = nullptr;
    dcfg.output_fn = [](fy_diag*, void*, const char*, size_t) {};
    diag_.reset(fy_diag_create(&dcfg));
    if (!diag_) return internal("cannot create the YAML diagnostics");
    fy_diag_set_collect_errors(diag_.get(), true);
    fy_parse_cfg cfg{};
    cfg.flags = static_cast<fy_parse_cfg_flags>(FYPCF_QUIET | FYPCF_COLLECT_DIAG | FYPCF_DEFAULT_VERSION_1_2);
    cfg.diag = diag_.get();
    parser_.reset(fy_parser_create(&cfg));
    if (!parser_) return internal("cannot create the YAML parser");
    if (fy_parser_set_string(parser_.get(), text_.data(), text_.size()) != 0) {
      return internal("cannot hand the text to the YAML parser");
    }
    return true;
  }

  bool internal(const std::string& what) {
    error("yaml-syntax", what, {});
    fatal_ = true;
    return false;
  }

  bool next() {
    if (fatal_) return false;
    event_.reset();
    fy_event* e = fy_parser_parse(parser_.get());
    if (!e) {
      fatal_ = true;
      syntax_error();
      return false;
    }
    event_ = EventPtr(e, EventDeleter{parser_.get()});
    if (const fy_mark* m = fy_event_start_mark(e)) {
      here_ = {static_cast<std::uint32_t>(m->line + 1), static_cast<std::uint32_t>(m->column + 1)};
    }
    return true;
  }

  void syntax_error() {
    // What was said before the YAML broke may follow from the break: the break alone is reported.
    out_.clear();
    void* it = nullptr;
    if (const fy_diag_error* de = fy_diag_errors_iterate(diag_.get(), &it)) {
      error("yaml-syntax", std::string("the YAML is malformed: ") + (de->msg ? de->msg : "malformed YAML"),
            {static_cast<std::uint32_t>(std::max(de->line, 1)), static_cast<std::uint32_t>(std::max(de->column, 1))});
    } else if (fy_parser_get_stream_error(parser_.get())) {
      error("yaml-syntax", "the YAML is malformed", location_of_offset(text_.size()));
    }
  }

  [[nodiscard]] fy_event_type type() const noexcept { return event_ ? event_->type : FYET_NONE; }

  [[nodiscard]] Location token_location(fy_token* token) const noexcept {
    const fy_mark* m = fy_token_start_mark(token);
    if (!m) return here_;
    return {static_cast<std::uint32_t>(m->line + 1), static_cast<std::uint32_t>(m->column + 1)};
  }

  [[nodiscard]] Location location_of_offset(std::size_t offset) const noexcept {
    Location l{1, 1};
    for (std::size_t i = 0; i < offset && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++l.line;
        l.column = 1;
      } else {
        ++l.column;
      }
    }
    return l;
  }

  /// Anchors and tags: test files use neither.
  void check_properties(fy_token* anchor, fy_token* tag) {
    if (anchor) {
      error("yaml-unsupported", "anchors (&name) are not supported in test files: write the value out",
            token_location(anchor));
    }
    if (tag) {
      std::size_t hl = 0, sl = 0;
      const char* h = fy_tag_token_handle(tag, &hl);
      const char* s = fy_tag_token_suffix(tag, &sl);
      error("yaml-unsupported",
            "the tag '" + std::string(h ? h : "", h ? hl : 0) + std::string(s ? s : "", s ? sl : 0) +
                "' is not supported: test files use no tags",
            token_location(tag));
    }
  }

  /// The node the current event starts; leaves the current event at the node's last event.
  std::optional<YamlNode> node(int depth) {
    YamlNode n;
    n.where = here_;
    if (depth > max_depth) {
      error("wrong-type", "the value is nested too deeply (more than 64 levels)", here_);
      fatal_ = true;
      return std::nullopt;
    }
    switch (type()) {
      case FYET_ALIAS:
        error("yaml-unsupported", "aliases (*name) are not supported in test files: write the value out", here_);
        return n;  // an empty scalar stands in for it
      case FYET_SCALAR: {
        check_properties(event_->scalar.anchor, event_->scalar.tag);
        std::size_t len = 0;
        const char* t = fy_token_get_text(event_->scalar.value, &len);
        n.text = t ? std::string(t, len) : std::string{};
        n.plain = fy_token_scalar_style(event_->scalar.value) == FYSS_PLAIN;
        return n;
      }
      case FYET_SEQUENCE_START:
        check_properties(event_->sequence_start.anchor, event_->sequence_start.tag);
        n.kind = YamlNode::Kind::sequence;
        while (next() && type() != FYET_SEQUENCE_END) {
          auto item = node(depth + 1);
          if (!item) return std::nullopt;
          n.items.push_back(std::move(*item));
        }
        return fatal_ ? std::nullopt : std::optional<YamlNode>(std::move(n));
      case FYET_MAPPING_START:
        check_properties(event_->mapping_start.anchor, event_->mapping_start.tag);
        n.kind = YamlNode::Kind::mapping;
        while (next() && type() != FYET_MAPPING_END) {
          auto key = node(depth + 1);
          if (!key || !next()) return std::nullopt;
          auto value = node(depth + 1);
          if (!value) return std::nullopt;
          if (!key->is_scalar()) {
            error("wrong-type", "the keys of a mapping must be names, not " + key->shape(), key->where);
            continue;
          }
          if (n.find(key->text)) {
            error("duplicate-key", "'" + key->text + "' appears twice in one mapping: keep one", key->where);
            continue;
          }
          n.entries.push_back({std::move(key->text), key->where, std::move(*value)});
        }
        return fatal_ ? std::nullopt : std::optional<YamlNode>(std::move(n));
      default: return std::nullopt;
    }
  }

  void error(std::string code, std::string message, Location where) {
    out_.push_back({Severity::error, std::move(code), std::move(message), {}, file_, where});
  }

  struct EventDeleter {
    fy_parser* parser;
    void operator()(fy_event* e) const noexcept { fy_parser_event_free(parser, e); }
  };
  using EventPtr = std::unique_ptr<fy_event, EventDeleter>;

  std::string_view text_;
  const std::string& file_;
  std::vector<Diagnostic>& out_;
  std::unique_ptr<fy_diag, DiagDeleter> diag_;
  std::unique_ptr<fy_parser, ParserDeleter> parser_;
  EventPtr event_{nullptr, EventDeleter{nullptr}};
  Location here_{1, 1};
  bool fatal_ = false;
};

}  // namespace

bool YamlNode::is_null() const {
  return is_scalar() && plain && model::detail::resolve_plain(text).is_null();
}

std::string YamlNode::shape() const {
  switch (kind) {
    case Kind::mapping: return "a mapping";
    case Kind::sequence: return "a list";
    case Kind::scalar: break;
  }
  return is_null() ? "nothing" : "'" + clip(text, 40) + "'";
}

Value YamlNode::value() const {
  switch (kind) {
    case Kind::scalar: return plain ? model::detail::resolve_plain(text) : Value(text);
    case Kind::sequence: {
      Value out = Value::array();
      for (const auto& i : items) out.push_back(i.value());
      return out;
    }
    case Kind::mapping: {
      Value out = Value::object();
      for (const auto& e : entries) out[e.key] = e.value.value();
      return out;
    }
  }
  return nullptr;
}

const YamlEntry* YamlNode::find(std::string_view key) const noexcept {
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const YamlEntry& e) { return e.key == key; });
  return it == entries.end() ? nullptr : &*it;
}

YamlTree read_yaml(std::string_view text, const std::string& file) {
  YamlTree tree;
  TreeReader reader(text, file, tree.diagnostics);
  tree.root = reader.read();
  return tree;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest(std::string_view word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) best_distance = d, best = k;
  }
  return best;
}

std::string clip(std::string_view text, std::size_t n) {
  if (text.size() <= n) return std::string(text);
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return std::string(text.substr(0, n)) + "...";
}

}  // namespace tandem::testing::detail
