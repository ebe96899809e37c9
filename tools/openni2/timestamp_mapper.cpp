#include "timestamp_mapper.hpp"

#include <stdexcept>

namespace raymcl::openni2 {

TimestampMapper::TimestampMapper(std::int64_t nominal_period_us, std::int64_t max_jump_us)
    : nominal_period_us_(nominal_period_us), max_jump_us_(max_jump_us) {
  if (nominal_period_us <= 0 || max_jump_us <= 0)
    throw std::invalid_argument("TimestampMapper: periods must be positive");
}

std::int64_t TimestampMapper::map(std::uint64_t device_us, std::int64_t base_utime) {
  if (!last_device_us_) {
    last_device_us_ = device_us;
    last_utime_ = base_utime;
    return last_utime_;
  }
  const std::uint64_t last = *last_device_us_;
  last_device_us_ = device_us;
  if (device_us > last && device_us - last <= static_cast<std::uint64_t>(max_jump_us_)) {
    last_utime_ += static_cast<std::int64_t>(device_us - last);
  } else {
    ++discontinuities_;
    last_utime_ += nominal_period_us_;
  }
  return last_utime_;
}

}  // namespace raymcl::openni2
