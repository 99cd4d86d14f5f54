#include "tandem/core/userdata.hpp"

namespace tandem {

std::uint32_t Userdata::slot_of(std::string_view key) {
  if (auto i = find(key)) return *i;
  keys_.emplace_back(key);
  slots_.emplace_back();
  return static_cast<std::uint32_t>(slots_.size() - 1);
}

std::optional<std::uint32_t> Userdata::find(std::string_view key) const noexcept {
  for (std::uint32_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return i;
  }
  return std::nullopt;
}

void Userdata::set(std::string_view key, Value value) {
  Slot& s = slots_[slot_of(key)];
  s.value = std::move(value);
  s.defined = true;
}

const Value* Userdata::get(std::string_view key) const noexcept {
  const auto i = find(key);
  if (!i || !slots_[*i].defined) return nullptr;
  return &slots_[*i].value;
}

}  // namespace tandem
