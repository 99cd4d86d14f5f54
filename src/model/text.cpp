#include "text.hpp"

#include <algorithm>
#include <vector>

namespace tandem::model::detail {

std::string clip(std::string_view text, std::size_t n) {
  if (text.size() <= n) return std::string(text);
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return std::string(text.substr(0, n)) + "...";
}

}  // namespace tandem::model::detail
