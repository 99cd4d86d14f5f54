#pragma once
// Userdata of one container (paper, Section IV): named slots. A slot may be undefined: nothing has
// written it and it has no default. States reach slots through bindings resolved when the behavior
// is built, so reading or writing a key on the tick path costs no map lookup.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/value.hpp"

namespace tandem {

class Userdata {
public:
  struct Slot {
    Value value;
    bool defined = false;
  };

  /// The slot for `key`, created undefined when it does not exist yet.
  std::uint32_t slot_of(std::string_view key);
  [[nodiscard]] std::optional<std::uint32_t> find(std::string_view key) const noexcept;

  [[nodiscard]] Slot& slot(std::uint32_t index) noexcept { return slots_[index]; }
  [[nodiscard]] const Slot& slot(std::uint32_t index) const noexcept { return slots_[index]; }
  [[nodiscard]] const std::string& key(std::uint32_t index) const noexcept { return keys_[index]; }
  [[nodiscard]] std::size_t size() const noexcept { return slots_.size(); }

  void set(std::string_view key, Value value);
  /// The value of `key`, or nullptr when the key does not exist or is undefined.
  [[nodiscard]] const Value* get(std::string_view key) const noexcept;

private:
  std::vector<std::string> keys_;
  std::vector<Slot> slots_;
};

}  // namespace tandem
