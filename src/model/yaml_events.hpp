#pragma once
// libfyaml's event stream as the YAML readers use it (behavior documents, src/model/parse.cpp; test
// files, src/testing): one event at a time with its line and column (1-based), text that is not
// UTF-8 and broken YAML as one diagnostic each, anchors and aliases reported where they are written,
// and the tag of each node for the reader to judge. Codes: docs/checks.md, section "Reading".

#include <libfyaml.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/model/diagnostic.hpp"

namespace tandem::model::detail {

class YamlEvents {
public:
  /// `kind` names the files in messages: "behavior documents", "test files".
  YamlEvents(std::string_view text, std::string file, std::string_view kind, std::vector<Diagnostic>& out)
      : text_(text), file_(std::move(file)), kind_(kind), out_(out) {}

  /// Checks the encoding and creates the parser. False (and fatal()) when the text cannot be read.
  [[nodiscard]] bool open();

  /// Moves to the next event. False (and fatal()) on broken YAML or past the end of the stream.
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
    // Events without a place of their own (an empty value) take the place of the one before.
    if (const fy_mark* m = fy_event_start_mark(e)) {
      here_ = {static_cast<std::uint32_t>(m->line + 1), static_cast<std::uint32_t>(m->column + 1)};
    }
    tag_ = nullptr;
    if (e->type == FYET_SCALAR || e->type == FYET_MAPPING_START || e->type == FYET_SEQUENCE_START ||
        e->type == FYET_ALIAS) {
      properties();
    }
    return true;
  }

  [[nodiscard]] fy_event_type type() const noexcept { return event_ ? event_->type : FYET_NONE; }
  [[nodiscard]] Location here() const noexcept { return here_; }
  [[nodiscard]] bool fatal() const noexcept { return fatal_; }
  /// The current scalar's text (valid until the next event).
  [[nodiscard]] std::string_view text() const noexcept {
    std::size_t len = 0;
    const char* t = fy_token_get_text(event_->scalar.value, &len);
    return t ? std::string_view(t, len) : std::string_view{};
  }
  /// Whether the current scalar is plain (unquoted): it may be a number, a bool or null.
  [[nodiscard]] bool plain() const noexcept { return fy_token_scalar_style(event_->scalar.value) == FYSS_PLAIN; }

  /// The current node's tag as written ("!param", "!!str"), or nullptr when it has none.
  [[nodiscard]] fy_token* tag() const noexcept { return tag_; }
  [[nodiscard]] static std::string tag_text(fy_token* tag);
  [[nodiscard]] Location token_location(fy_token* token) const noexcept;
  [[nodiscard]] Location location_of_offset(std::size_t offset) const noexcept;

  void error(std::string code, std::string message, Location where) {
    out_.push_back({Severity::error, std::move(code), std::move(message), {}, file_, where});
  }
  /// A problem the reader cannot go on after.
  bool fail(std::string code, std::string message, Location where) {
    error(std::move(code), std::move(message), where);
    fatal_ = true;
    return false;
  }

private:
  void syntax_error();
  void properties();

  struct ParserDeleter {
    void operator()(fy_parser* p) const noexcept { fy_parser_destroy(p); }
  };
  struct DiagDeleter {
    void operator()(fy_diag* d) const noexcept { fy_diag_destroy(d); }
  };
  struct EventDeleter {
    fy_parser* parser;
    void operator()(fy_event* e) const noexcept { fy_parser_event_free(parser, e); }
  };
  using EventPtr = std::unique_ptr<fy_event, EventDeleter>;

  std::string_view text_;
  std::string file_;
  std::string_view kind_;
  std::vector<Diagnostic>& out_;
  std::unique_ptr<fy_diag, DiagDeleter> diag_;
  std::unique_ptr<fy_parser, ParserDeleter> parser_;
  EventPtr event_{nullptr, EventDeleter{nullptr}};
  Location here_{1, 1};
  fy_token* tag_ = nullptr;
  bool fatal_ = false;
};

}  // namespace tandem::model::detail
