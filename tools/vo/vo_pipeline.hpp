#pragma once
/// \file vo_pipeline.hpp
/// raymcl-vo's work for one incoming message, the same on the bus and over a log: wire-check and
/// decode the kinect.frame_msg_t (service::safe_decode, decode_depth, decode_rgb), run the
/// odometry, and encode the fovis.update_t to publish. A bad message is counted and skipped.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/service/reason_counter.hpp"
#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "visual_odometry.hpp"
#include "vo_options.hpp"

namespace raymcl::vo {

struct VoStats {
  std::int64_t frames = 0;  ///< Messages received on the frame channel.
  service::ReasonCounter
      rejected;                ///< Frames skipped, by reason ("truncated", "zlib", "no_image"…).
  std::string last_rejection;  ///< Message of the last skipped frame.
  std::int64_t updates = 0;    ///< fovis.update_t produced.
  std::int64_t valid = 0;      ///< Of those, ESTIMATE_VALID.
  std::map<std::string, std::int64_t> not_valid;  ///< The others by status name.
  double odometry_ms = 0.0;                       ///< Time in decoding and odometry, all frames.
};

class VoPipeline {
 public:
  explicit VoPipeline(const VoOptions& options);

  /// One message of the frame channel; returns the encoded fovis.update_t to publish, if any.
  std::optional<std::vector<std::uint8_t>> on_frame(const void* data, std::size_t size);

  const VoStats& stats() const { return stats_; }
  /// Camera poses composed from the valid deltas, the first frame at identity (for --tum-out);
  /// a frame after an invalid delta keeps the previous pose.
  const std::vector<service::StampedPose>& trajectory() const { return trajectory_; }

 private:
  VoOptions options_;
  VisualOdometry odometry_;
  service::JpegDecoder jpeg_;
  VoStats stats_;
  std::vector<service::StampedPose> trajectory_;
};

/// "VALID", "INSUFFICIENT_FEATURES", … for a fovis.update_t estimate_status.
const char* status_name(std::int8_t status);

}  // namespace raymcl::vo
