// YAML text -> a tree of located nodes, from libfyaml's event stream (see yaml_tree.hpp).

#include "yaml_tree.hpp"

#include <algorithm>

#include "scalar.hpp"       // src/model: the YAML 1.2 core-schema scalars behavior documents use
#include "text.hpp"         // src/model: clip
#include "yaml_events.hpp"  // src/model: the event stream as the document reader reads it

namespace tandem::testing::detail {

namespace {

using model::Diagnostic;
using model::Location;
using model::detail::YamlEvents;

constexpr int max_depth = 64;

class TreeReader {
public:
  TreeReader(std::string_view text, const std::string& file, std::vector<Diagnostic>& out)
      : events_(text, file, "test files", out) {}

  std::optional<YamlNode> read() {
    if (!events_.open()) return std::nullopt;
    if (!next() || !next()) return std::nullopt;  // STREAM_START, then DOCUMENT_START or STREAM_END
    if (type() == FYET_STREAM_END) return std::nullopt;
    if (type() != FYET_DOCUMENT_START || !next()) return std::nullopt;
    std::optional<YamlNode> root = node(0);
    if (events_.fatal()) return std::nullopt;
    if (!next() || !next()) return events_.fatal() ? std::nullopt : root;  // DOCUMENT_END, then STREAM_END or more
    if (type() == FYET_DOCUMENT_START) {
      events_.error("yaml-unsupported", "the file holds more than one YAML document: put each test in its own file",
                    events_.here());
    }
    return root;
  }

private:
  /// The next event; test files use no tags (anchors and aliases: YamlEvents).
  bool next() {
    if (!events_.next()) return false;
    if (fy_token* tag = events_.tag()) {
      events_.error("yaml-unsupported",
                    "the tag '" + YamlEvents::tag_text(tag) + "' is not supported: test files use no tags",
                    events_.token_location(tag));
    }
    return true;
  }

  [[nodiscard]] fy_event_type type() const noexcept { return events_.type(); }

  /// The node the current event starts; leaves the current event at the node's last event.
  std::optional<YamlNode> node(int depth) {
    YamlNode n;
    n.where = events_.here();
    if (depth > max_depth) {
      events_.fail("wrong-type", "the value is nested too deeply (more than 64 levels)", n.where);
      return std::nullopt;
    }
    switch (type()) {
      case FYET_ALIAS: return n;  // already reported; an empty scalar stands in for it
      case FYET_SCALAR:
        n.text = std::string(events_.text());
        n.plain = events_.plain();
        return n;
      case FYET_SEQUENCE_START:
        n.kind = YamlNode::Kind::sequence;
        while (next() && type() != FYET_SEQUENCE_END) {
          auto item = node(depth + 1);
          if (!item) return std::nullopt;
          n.items.push_back(std::move(*item));
        }
        return events_.fatal() ? std::nullopt : std::optional<YamlNode>(std::move(n));
      case FYET_MAPPING_START:
        n.kind = YamlNode::Kind::mapping;
        while (next() && type() != FYET_MAPPING_END) {
          auto key = node(depth + 1);
          if (!key || !next()) return std::nullopt;
          auto value = node(depth + 1);
          if (!value) return std::nullopt;
          if (!key->is_scalar()) {
            events_.error("wrong-type", "the keys of a mapping must be names, not " + key->shape(), key->where);
            continue;
          }
          if (n.find(key->text)) {
            events_.error("duplicate-key", "'" + key->text + "' appears twice in one mapping: keep one", key->where);
            continue;
          }
          n.entries.push_back({std::move(key->text), key->where, std::move(*value)});
        }
        return events_.fatal() ? std::nullopt : std::optional<YamlNode>(std::move(n));
      default: return std::nullopt;
    }
  }

  YamlEvents events_;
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
  return is_null() ? "nothing" : "'" + model::detail::clip(text, 40) + "'";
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

}  // namespace tandem::testing::detail
