// Reading behavior documents from YAML: libfyaml's event stream (yaml_events.hpp, shared with the
// test files' reader), fed to the reader shared with the JSON form (reader.hpp), which reads it
// straight into the model (no intermediate tree): that is what makes loading fast. This file says
// what is YAML's own: the document in the stream, the events in the reader's terms and the one tag
// of the format.

#include <libfyaml.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "reader.hpp"
#include "scalar.hpp"
#include "text.hpp"
#include "yaml_events.hpp"

namespace tandem::model {

namespace {

using detail::Event;
using detail::YamlEvents;

/// YAML text as the reader's events (see reader.hpp for what a source provides).
class YamlSource {
public:
  using Place = Location;
  static constexpr bool unique_keys = false;
  static constexpr bool stable_text = false;
  static constexpr std::string_view reference_syntax = "!param NAME";
  static constexpr std::string_view document_shape = "a mapping starting with 'format: 1'";
  static constexpr std::string_view format_hint = "'format: 1' as its first line";

  YamlSource(std::string_view text, const std::string& file, std::vector<Diagnostic>& out)
      : file_(file), out_(out), events_(text, file, "behavior documents", out) {}

  /// Opens the stream and moves to the document's first event; false when there is none to read.
  bool begin() {
    if (!events_.open()) return false;
    // STREAM_START, then a document, or STREAM_END for empty text.
    if (!next()) return false;
    if (!next()) return false;
    if (events_.type() == FYET_STREAM_END) {
      events_.error("missing-field", "the file is empty: a behavior document starts with 'format: 1'", {1, 1});
      return false;
    }
    if (events_.type() != FYET_DOCUMENT_START) return false;  // cannot happen after a good STREAM_START
    return next();
  }

  void end() {
    if (!next()) return;  // DOCUMENT_END
    if (!next()) return;
    if (events_.type() == FYET_DOCUMENT_START) {
      events_.error("yaml-unsupported", "the file holds more than one YAML document: put each behavior in its own file",
                    here());
    }
  }

  /// Moves to the next event. False (and fatal) on broken YAML or past the end of the stream.
  bool next() {
    if (!events_.next()) {
      type_ = Event::none;
      return false;
    }
    switch (events_.type()) {
      case FYET_SCALAR: type_ = Event::scalar; break;
      case FYET_MAPPING_START: type_ = Event::mapping; break;
      case FYET_MAPPING_END: type_ = Event::mapping_end; break;
      case FYET_SEQUENCE_START: type_ = Event::sequence; break;
      case FYET_SEQUENCE_END: type_ = Event::sequence_end; break;
      case FYET_ALIAS: type_ = Event::other; break;  // reported by YamlEvents
      default: type_ = Event::none; break;
    }
    check_tag();
    return true;
  }

  [[nodiscard]] bool fatal() const noexcept { return events_.fatal(); }
  [[nodiscard]] Event type() const noexcept { return type_; }
  [[nodiscard]] Location here() const noexcept { return events_.here(); }
  [[nodiscard]] static Location location(Location where) noexcept { return where; }

  /// The current scalar's text (valid until the next event).
  [[nodiscard]] std::string_view text() const noexcept { return events_.text(); }
  /// Every scalar is text; a plain null (~, null, nothing) is "".
  [[nodiscard]] std::optional<std::string_view> string() const noexcept {
    const std::string_view t = text();
    if (events_.plain() && detail::is_plain_null(t)) return std::string_view{};
    return t;
  }
  /// YAML 1.2 core schema: a plain scalar is null, bool, number or text; a quoted one is text.
  [[nodiscard]] Value value() const {
    return events_.plain() ? detail::resolve_plain(text()) : Value(std::string(text()));
  }
  [[nodiscard]] bool reference() const noexcept { return param_tag_; }

  /// Skips the node the current event starts; leaves the current event at its last event.
  void skip() {
    if (type_ != Event::mapping && type_ != Event::sequence) return;
    int depth = 1;
    while (depth > 0 && next()) {
      if (type_ == Event::mapping || type_ == Event::sequence) ++depth;
      if (type_ == Event::mapping_end || type_ == Event::sequence_end) --depth;
    }
  }

  /// Unknown before the node is read.
  [[nodiscard]] static std::size_t size() noexcept { return 0; }

  [[nodiscard]] static const char* shape(Event e) noexcept {
    switch (e) {
      case Event::mapping: return "a mapping";
      case Event::sequence: return "a list";
      case Event::scalar: return "a scalar";
      case Event::other: return "an alias";
      default: return "nothing";
    }
  }
  /// The current node, for messages: "a list", "'fast'".
  [[nodiscard]] std::string found() const {
    if (type_ != Event::scalar) return shape(type_);
    if (events_.plain() && text().empty()) return "an empty value";
    return "'" + detail::clip(text(), 40) + "'";
  }

  [[nodiscard]] Diagnostic diagnostic(std::string code, std::string message, Location where) const {
    return {Severity::error, std::move(code), std::move(message), {}, file_, where};
  }
  [[nodiscard]] std::vector<Diagnostic>& diagnostics() noexcept { return out_; }

private:
  /// The only tag of the format is `!param`, on parameter values (anchors and aliases: YamlEvents).
  void check_tag() {
    param_tag_ = false;
    fy_token* tag = events_.tag();
    if (!tag) return;
    const std::string written = YamlEvents::tag_text(tag);
    if (type_ == Event::scalar && written == "!param") {
      param_tag_ = true;
    } else {
      events_.error(
          "yaml-unsupported",
          "the tag '" + written + "' is not supported: the only tag of the format is !param, on parameter values",
          events_.token_location(tag));
    }
  }

  const std::string& file_;
  std::vector<Diagnostic>& out_;
  YamlEvents events_;
  Event type_ = Event::none;
  bool param_tag_ = false;
};

}  // namespace

ParseResult parse_document(std::string_view text, std::string file) {
  ParseResult result;
  result.document.file = file;
  YamlSource source(text, file, result.diagnostics);
  if (source.begin()) detail::Reader<YamlSource>(source, file).read(result.document);
  return result;
}

ParseResult load_document(const std::filesystem::path& file) {
  const auto unreadable = [&](const std::string& why) {
    ParseResult r;
    r.document.file = file.string();
    r.diagnostics.push_back({Severity::error, "file-unreadable", why, {}, file.string(), {}});
    return r;
  };
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return unreadable("it is a directory, not a behavior document");
  std::ifstream in(file, std::ios::binary);
  if (!in) return unreadable("the file cannot be opened: " + std::string(std::strerror(errno)));
  std::string text;
  if (const auto size = std::filesystem::file_size(file, ec); !ec) text.reserve(static_cast<std::size_t>(size));
  text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) return unreadable("the file cannot be read: " + std::string(std::strerror(errno)));
  return parse_document(text, file.string());
}

}  // namespace tandem::model
