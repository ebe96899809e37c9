#pragma once
/// \file service_stats.hpp
/// The service's counters, reported on RAYMCL_STATUS (raymcl.status_t, docs/lcm_interface.md).
/// Kept by the Localizer only, which counts every input through the reason table (reason.hpp),
/// so that frames_received = frames_processed + frames_dropped + frames_rejected always holds.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "raymcl/service/reason_counter.hpp"
#include "raymcl/service/step_statistics.hpp"

namespace raymcl::service {

struct ServiceStats {
  std::int64_t frames_received = 0;   ///< Depth frames decoded from the input.
  std::int64_t frames_processed = 0;  ///< Frames that went through the filter.
  std::int64_t frames_dropped = 0;    ///< Good frames not processed (superseded, shutdown, ...).
  std::int64_t frames_rejected = 0;   ///< Frames refused (sizes, formats, time order, ...).
  std::int64_t odometry_received = 0;
  std::int64_t odometry_rejected = 0;
  std::int64_t init_received = 0;
  std::int64_t init_rejected = 0;
  std::int64_t messages_undecodable = 0;  ///< Messages refused on the wire (wire_guard, LCM).
  ReasonCounter reasons;                  ///< Every refusal and drop, by reason.
  std::string last_error;                 ///< Message of the most recent fault.
  std::array<std::string, kReasonCount> last_message;  ///< Latest message of each reason.
  RecentSamples step_ms;                               ///< Latest filter step times (ms).
  RecentSamples frame_period_ms;  ///< Latest intervals between input frames (ms).
};

/// "N frames processed (R received, J rejected, D dropped)".
std::string frames_summary(const ServiceStats& stats);

/// When frames came but none was processed: the one line that says why, e.g. "0 frames
/// processed: 300 received, 300 rejected: wrong_size: KINECT_FRAME: depth frame is 640x480,
/// intrinsics say 320x180 (another aspect ratio)" (the most frequent frame reason and its latest
/// message). Nothing when a frame was processed or none came.
std::optional<std::string> nothing_processed(const ServiceStats& stats);

}  // namespace raymcl::service
