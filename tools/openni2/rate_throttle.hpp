#pragma once
/// \file rate_throttle.hpp
/// --rate HZ: passes frames at (on average) that rate out of a faster stream. A frame passes when
/// it is due (within a tenth of a period early); the next one is then due a period later, so a
/// 30 Hz stream throttled to 20 Hz passes two frames of three, not every other one.
#include <cstdint>
#include <optional>

namespace raymcl::openni2 {

class RateThrottle {
 public:
  /// rate_hz ≤ 0: pass everything.
  explicit RateThrottle(double rate_hz);

  /// True when the frame at `utime` (increasing) should be published.
  bool accept(std::int64_t utime);

 private:
  std::int64_t period_us_ = 0;
  std::optional<std::int64_t> next_due_;
};

}  // namespace raymcl::openni2
