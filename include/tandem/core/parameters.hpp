#pragma once
// Parameter values of one state instantiation, already checked against its declaration and
// completed with defaults: a state reads them without further checks.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/error.hpp"
#include "tandem/core/spec.hpp"
#include "tandem/core/value.hpp"

namespace tandem {

class Parameters {
public:
  Parameters() = default;
  Parameters(std::initializer_list<std::pair<const std::string, Value>> values);

  /// Checks `given` against `spec`, fills in defaults; throws LogicError naming `where` and the
  /// parameter for unknown names, wrong types, values outside limits and missing values.
  [[nodiscard]] static Parameters resolve(const std::string& where, const StateSpec& spec, const Parameters& given);

  void set(std::string name, Value value);
  [[nodiscard]] const Value* find(std::string_view name) const noexcept;
  [[nodiscard]] const Value& at(std::string_view name) const;  ///< throws LogicError when absent
  [[nodiscard]] bool empty() const noexcept { return values_.empty(); }
  [[nodiscard]] const std::vector<std::pair<std::string, Value>>& items() const noexcept { return values_; }

  template <typename T>
  [[nodiscard]] T get(std::string_view name) const {
    const Value& v = at(name);
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      throw LogicError("parameter '" + std::string(name) + "' holds " + type_name(v) + " " + v.dump() +
                       ", which does not convert to the type the state reads");
    }
  }

private:
  std::vector<std::pair<std::string, Value>> values_;
};

}  // namespace tandem
