// A YAML file read into a tree that remembers where each value was (libfyaml's event stream), and
// the helpers that read such a tree by a format's rules, failing with the value's place.

#include "tandem/sim/yaml.hpp"

#include <libfyaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

namespace tandem::sim {

namespace {

using yaml::fail;

struct ParserDeleter {
  void operator()(fy_parser* p) const noexcept { fy_parser_destroy(p); }
};
struct DiagDeleter {
  void operator()(fy_diag* d) const noexcept { fy_diag_destroy(d); }
};

class TreeReader {
public:
  TreeReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
    fy_diag_cfg dcfg;
    fy_diag_cfg_default(&dcfg);
    dcfg.fp = nullptr;
    dcfg.output_fn = [](fy_diag*, void*, const char*, size_t) {};
    diag_.reset(fy_diag_create(&dcfg));
    if (!diag_) throw SiteError(file_ + ": cannot create the YAML diagnostics");
    fy_diag_set_collect_errors(diag_.get(), true);
    fy_parse_cfg cfg{};
    cfg.flags = static_cast<fy_parse_cfg_flags>(FYPCF_QUIET | FYPCF_COLLECT_DIAG | FYPCF_DEFAULT_VERSION_1_2);
    cfg.diag = diag_.get();
    parser_.reset(fy_parser_create(&cfg));
    if (!parser_ || fy_parser_set_string(parser_.get(), text_.data(), text_.size()) != 0) {
      throw SiteError(file_ + ": cannot start the YAML parser");
    }
  }

  Yaml read() {
    expect(FYET_STREAM_START);
    fy_event* e = next();
    if (e->type == FYET_STREAM_END) {
      release(e);
      fail({file_, 1, 1}, "the file is empty: a site starts with 'format: 1'");
    }
    release(e);  // DOCUMENT_START
    Yaml root = node(0);
    return root;
  }

private:
  fy_event* next() {
    fy_event* e = fy_parser_parse(parser_.get());
    if (!e) syntax_error();
    return e;
  }
  void release(fy_event* e) { fy_parser_event_free(parser_.get(), e); }
  void expect(fy_event_type type) {
    fy_event* e = next();
    const bool ok = e->type == type;
    release(e);
    if (!ok) fail({file_, 1, 1}, "unexpected YAML structure");
  }

  [[noreturn]] void syntax_error() {
    void* it = nullptr;
    if (const fy_diag_error* de = fy_diag_errors_iterate(diag_.get(), &it)) {
      fail({file_, std::max(de->line, 1), std::max(de->column, 1)},
           std::string("the YAML is malformed: ") + (de->msg ? de->msg : "syntax error"));
    }
    fail({file_, 0, 0}, "the YAML is malformed");
  }

  /// An event without a place of its own (an empty value) takes the place of the one before.
  Place place_of(fy_event* e) {
    if (const fy_mark* m = fy_event_start_mark(e)) last_ = Place{file_, m->line + 1, m->column + 1};
    return last_;
  }

  Yaml node(int depth) { return node_from(next(), depth); }

  /// The value that starts with event `e` (taken already), up to its end.
  Yaml node_from(fy_event* e, int depth) {
    Yaml y;
    y.place = place_of(e);
    const fy_event_type type = e->type;
    if (depth > 32) {
      release(e);
      fail(y.place, "values are nested too deeply");
    }
    if (type == FYET_SCALAR) {
      std::size_t len = 0;
      const char* t = fy_token_get_text(e->scalar.value, &len);
      y.text = t ? std::string(t, len) : std::string();
      y.plain = fy_token_scalar_style(e->scalar.value) == FYSS_PLAIN;
      y.kind = y.plain && (y.text.empty() || y.text == "null" || y.text == "~") ? Yaml::Kind::null : Yaml::Kind::scalar;
      release(e);
      return y;
    }
    release(e);
    if (type == FYET_ALIAS) fail(y.place, "aliases (*name) are not part of the site format: write the value out");
    if (type != FYET_MAPPING_START && type != FYET_SEQUENCE_START) fail(y.place, "unexpected YAML structure");
    const bool is_mapping = type == FYET_MAPPING_START;
    y.kind = is_mapping ? Yaml::Kind::mapping : Yaml::Kind::sequence;
    for (;;) {
      fy_event* item = next();
      if (item->type == (is_mapping ? FYET_MAPPING_END : FYET_SEQUENCE_END)) {
        release(item);
        return y;
      }
      Yaml first = node_from(item, depth + 1);
      if (!is_mapping) {
        y.items.push_back(std::move(first));
        continue;
      }
      if (first.kind != Yaml::Kind::scalar) fail(first.place, "a key must be a plain name");
      Yaml value = node(depth + 1);
      y.fields.emplace_back(std::move(first), std::move(value));
    }
  }

  std::string_view text_;
  std::string file_;
  std::unique_ptr<fy_diag, DiagDeleter> diag_;
  std::unique_ptr<fy_parser, ParserDeleter> parser_;
  Place last_{file_, 1, 1};
};

}  // namespace

Yaml read_yaml(std::string_view text, const std::string& file) {
  return TreeReader(text, file).read();
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SiteError(file.string() + ": cannot read the file (does it exist?)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace yaml {

void fail(const Place& at, const std::string& message) {
  throw SiteError(at.str() + ": " + message);
}

// ---- reading the tree by the format's rules ----

std::string kind_name(const Yaml& y) {
  switch (y.kind) {
    case Yaml::Kind::null: return "nothing";
    case Yaml::Kind::scalar: return "'" + y.text + "'";
    case Yaml::Kind::sequence: return "a list";
    case Yaml::Kind::mapping: return "a mapping";
  }
  return "?";
}

const Yaml& mapping(const Yaml& y, const std::string& what) {
  if (y.kind != Yaml::Kind::mapping) fail(y.place, what + " must be a mapping (key: value), not " + kind_name(y));
  return y;
}

const Yaml& sequence(const Yaml& y, const std::string& what) {
  if (y.kind != Yaml::Kind::sequence) fail(y.place, what + " must be a list, not " + kind_name(y));
  return y;
}

/// Refuses keys outside `allowed`, and a key given twice.
void only(const Yaml& map, std::initializer_list<std::string_view> allowed, const std::string& what) {
  std::set<std::string> seen;
  for (const auto& [key, value] : map.fields) {
    if (!seen.insert(key.text).second) fail(key.place, "'" + key.text + "' is given twice in " + what);
    bool known = false;
    std::string list;
    for (const auto a : allowed) {
      known = known || a == key.text;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known) fail(key.place, "unknown key '" + key.text + "' in " + what + " (expected: " + list + ")");
  }
}

const Yaml* field(const Yaml& map, std::string_view key) {
  for (const auto& [k, v] : map.fields) {
    if (k.text == key) return &v;
  }
  return nullptr;
}

const Yaml& required(const Yaml& map, std::string_view key, const std::string& what) {
  const Yaml* v = field(map, key);
  if (!v) fail(map.place, what + " needs '" + std::string(key) + "'");
  return *v;
}

double number(const Yaml& y, const std::string& what) {
  if (y.kind == Yaml::Kind::scalar && y.plain) {
    const char* begin = y.text.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end != begin && *end == '\0' && std::isfinite(v)) return v;
  }
  fail(y.place, what + " must be a number, not " + kind_name(y));
}

double number(const Yaml& map, std::string_view key, double fallback, const std::string& what) {
  const Yaml* v = field(map, key);
  return v ? number(*v, what + " '" + std::string(key) + "'") : fallback;
}

double positive(const Yaml& y, const std::string& what) {
  const double v = number(y, what);
  if (v <= 0) fail(y.place, what + " must be greater than 0, not " + y.text);
  return v;
}

double positive(const Yaml& map, std::string_view key, double fallback, const std::string& what) {
  const Yaml* v = field(map, key);
  return v ? positive(*v, what + " '" + std::string(key) + "'") : fallback;
}

bool boolean(const Yaml& y, const std::string& what) {
  if (y.kind == Yaml::Kind::scalar && y.plain && (y.text == "true" || y.text == "false")) return y.text == "true";
  fail(y.place, what + " must be true or false, not " + kind_name(y));
}

std::string text_of(const Yaml& y, const std::string& what) {
  if (y.kind != Yaml::Kind::scalar) fail(y.place, what + " must be a text, not " + kind_name(y));
  return y.text;
}

std::string name(const Yaml& y, const std::string& what) {
  std::string t = text_of(y, what);
  const bool ok = !t.empty() && t.find_first_of(" \t\n\"'") == std::string::npos;
  if (!ok) fail(y.place, what + " must be a name without spaces, not '" + t + "'");
  return t;
}

void check_format(const Yaml& root, const std::string& what) {
  const Yaml* f = field(root, "format");
  if (!f) fail(root.place, what + " needs 'format: 1' (the version of the site format)");
  if (f->kind != Yaml::Kind::scalar || f->text != "1") {
    fail(f->place, "format " + f->text + " is not known: this Tandem reads format 1");
  }
}

}  // namespace yaml

}  // namespace tandem::sim
