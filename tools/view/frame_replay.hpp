#pragma once
/// \file frame_replay.hpp
/// Replays an LCM log through the pipeline (service::replay_log, as raymcl-replay does)
/// and stops after a given frame, keeping that frame's depth image and the filter's state.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/localizer.hpp"

namespace raymcl::view {

struct ReplayedFrame {
  std::int64_t frame_index = 0;     ///< 0-based processed frame.
  std::int64_t frames_in_log = 0;   ///< Frames processed before stopping (frame_index + 1).
  service::DepthImage image;        ///< The full-resolution measured depth of that frame.
  service::LocalizerOutput output;  ///< Its estimate and timings.
};

/// Replays `log_path` with `localizer` up to processed frame `frame` (-1 = the last) and returns
/// it; the localizer is left in the state right after that frame's update. Throws
/// std::runtime_error naming the file when it cannot be read, or when the log has fewer frames
/// (the message says how many it has).
ReplayedFrame replay_to_frame(service::Localizer& localizer, const std::string& log_path,
                              std::int64_t frame);

}  // namespace raymcl::view
