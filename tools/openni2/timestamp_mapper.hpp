#pragma once
/// \file timestamp_mapper.hpp
/// Device timestamps (OpenNI2: microseconds since the stream or recording started) → bus utimes
/// (docs/frames.md: int64 microseconds): the first frame gets a base time (the wall clock when it
/// arrived), later frames that base plus the device time elapsed, so frame spacing is the
/// device's own. A device clock that steps back or jumps (a recording looping, a device reset)
/// advances by one nominal period instead, so utimes always increase.
#include <cstdint>
#include <optional>

namespace raymcl::openni2 {

class TimestampMapper {
 public:
  /// `nominal_period_us` (> 0): spacing used across a discontinuity. `max_jump_us`: a forward
  /// step larger than this is a discontinuity too.
  explicit TimestampMapper(std::int64_t nominal_period_us, std::int64_t max_jump_us = 5'000'000);

  /// The utime of a frame stamped `device_us`; `base_utime` is used for the first frame only.
  std::int64_t map(std::uint64_t device_us, std::int64_t base_utime);

  /// Number of discontinuities bridged so far.
  int discontinuities() const { return discontinuities_; }

 private:
  std::int64_t nominal_period_us_;
  std::int64_t max_jump_us_;
  std::optional<std::uint64_t> last_device_us_;
  std::int64_t last_utime_ = 0;
  int discontinuities_ = 0;
};

}  // namespace raymcl::openni2
