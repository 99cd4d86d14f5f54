#include "tandem/core/clock.hpp"

#include <thread>

namespace tandem {

Time SteadyClock::now() const {
  return std::chrono::duration_cast<Time>(std::chrono::steady_clock::now() - origin_);
}

void SteadyClock::sleep_until(Time t) {
  if (t == Time::max()) t = now() + std::chrono::hours(1);
  std::this_thread::sleep_until(origin_ + t);
}

}  // namespace tandem
