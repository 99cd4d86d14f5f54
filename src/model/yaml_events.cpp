#include "yaml_events.hpp"

#include <algorithm>

#include "scalar.hpp"

namespace tandem::model::detail {

bool YamlEvents::open() {
  if (const std::size_t bad = invalid_utf8(text_); bad != std::string_view::npos) {
    return fail("encoding-invalid",
                "the text is not valid UTF-8 (byte " + std::to_string(bad) + "): save the file as UTF-8",
                location_of_offset(bad));
  }
  fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = nullptr;
  dcfg.output_fn = [](fy_diag*, void*, const char*, size_t) {};
  diag_.reset(fy_diag_create(&dcfg));
  if (!diag_) return fail("yaml-syntax", "cannot create the YAML diagnostics", {});
  fy_diag_set_collect_errors(diag_.get(), true);
  fy_parse_cfg cfg{};
  cfg.flags = static_cast<fy_parse_cfg_flags>(FYPCF_QUIET | FYPCF_COLLECT_DIAG | FYPCF_DEFAULT_VERSION_1_2);
  cfg.diag = diag_.get();
  parser_.reset(fy_parser_create(&cfg));
  if (!parser_) return fail("yaml-syntax", "cannot create the YAML parser", {});
  if (fy_parser_set_string(parser_.get(), text_.data(), text_.size()) != 0) {
    return fail("yaml-syntax", "cannot hand the text to the YAML parser", {});
  }
  return true;
}

void YamlEvents::syntax_error() {
  // What was said before the YAML broke may follow from the break: the break alone is reported, and
  // of libfyaml's errors the first, which is the cause.
  out_.clear();
  void* it = nullptr;
  if (const fy_diag_error* de = fy_diag_errors_iterate(diag_.get(), &it)) {
    error("yaml-syntax", std::string("the YAML is malformed: ") + (de->msg ? de->msg : "malformed YAML"),
          {static_cast<std::uint32_t>(std::max(de->line, 1)), static_cast<std::uint32_t>(std::max(de->column, 1))});
  } else if (fy_parser_get_stream_error(parser_.get())) {
    error("yaml-syntax", "the YAML is malformed", location_of_offset(text_.size()));
  }
}

void YamlEvents::properties() {
  fy_token* anchor = nullptr;
  switch (event_->type) {
    case FYET_SCALAR:
      anchor = event_->scalar.anchor;
      tag_ = event_->scalar.tag;
      break;
    case FYET_MAPPING_START:
      anchor = event_->mapping_start.anchor;
      tag_ = event_->mapping_start.tag;
      break;
    case FYET_SEQUENCE_START:
      anchor = event_->sequence_start.anchor;
      tag_ = event_->sequence_start.tag;
      break;
    case FYET_ALIAS: {
      // libfyaml places an alias at its name: the '*' is one column before.
      Location at = here_;
      if (at.column > 1) --at.column;
      error("yaml-unsupported", "aliases (*name) are not supported in " + std::string(kind_) + ": write the value out",
            at);
      return;
    }
    default: return;
  }
  if (anchor) {
    Location at = token_location(anchor);  // at its name, as for aliases: the '&' is one column before
    if (at.column > 1) --at.column;
    error("yaml-unsupported", "anchors (&name) are not supported in " + std::string(kind_) + ": write the value out",
          at);
  }
}

std::string YamlEvents::tag_text(fy_token* tag) {
  std::size_t hl = 0, sl = 0;
  const char* h = fy_tag_token_handle(tag, &hl);
  const char* s = fy_tag_token_suffix(tag, &sl);
  return std::string(h ? h : "", h ? hl : 0) + std::string(s ? s : "", s ? sl : 0);
}

Location YamlEvents::token_location(fy_token* token) const noexcept {
  const fy_mark* m = fy_token_start_mark(token);
  if (!m) return here_;
  return {static_cast<std::uint32_t>(m->line + 1), static_cast<std::uint32_t>(m->column + 1)};
}

Location YamlEvents::location_of_offset(std::size_t offset) const noexcept {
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

}  // namespace tandem::model::detail
