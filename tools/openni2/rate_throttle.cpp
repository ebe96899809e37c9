#include "rate_throttle.hpp"

#include <cmath>

namespace raymcl::openni2 {

RateThrottle::RateThrottle(double rate_hz) {
  if (rate_hz > 0.0) period_us_ = static_cast<std::int64_t>(std::llround(1e6 / rate_hz));
}

bool RateThrottle::accept(std::int64_t utime) {
  if (period_us_ <= 0) return true;
  const std::int64_t slack = period_us_ / 10;
  if (next_due_ && utime < *next_due_ - slack) return false;
  // Catch up after a gap rather than bursting to repay it.
  next_due_ =
      (next_due_ && utime - *next_due_ < period_us_) ? *next_due_ + period_us_ : utime + period_us_;
  return true;
}

}  // namespace raymcl::openni2
