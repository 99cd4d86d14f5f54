#include "tandem/states/userdata.hpp"

namespace tandem::states {

SetUserdata::SetUserdata(const Parameters& parameters) : value_(parameters.at("value")) {}

StateSpec SetUserdata::spec() {
  return {.description =
              "Writes a fixed value to a userdata key, then finishes with 'done'. Remap 'data' to the "
              "key to set.",
          .outcomes = {"done"},
          .output_keys = {{"data", "receives the value"}},
          .parameters = {{.name = "value",
                          .type = ParamType::any,
                          .doc = "the value to write: any JSON value (number, text, true/false, list, object)"}}};
}

Outcome SetUserdata::execute(Context& ctx) {
  ctx.set("data", value_);
  return ctx.outcome("done");
}

}  // namespace tandem::states
