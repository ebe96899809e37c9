#pragma once
/// \file particles_log.hpp
/// The particle cloud of one frame from an --out-log of raymcl-replay (or a logged daemon run):
/// RAYMCL_PARTICLES is throttled, so "the cloud at frame K" is the last one published at or
/// before frame K, found through RAYMCL_ESTIMATE's frame_index.
#include <cstdint>
#include <optional>
#include <string>

#include "raymcl/particles_t.hpp"
#include "raymcl/service/localizer_config.hpp"

namespace raymcl::view {

struct LoggedCloud {
  raymcl::particles_t particles;  ///< The message.
  std::int64_t frame_index =
      -1;  ///< Frame of the estimate with the same utime (-1 if none logged).
  std::int64_t requested_frame = -1;  ///< The frame asked for (-1 = the last).
};

/// Reads the cloud at `frame` (-1 = the last cloud in the log). Throws std::runtime_error naming
/// the file and channel when the log is unreadable, has no particles, or no such frame.
LoggedCloud read_logged_cloud(const std::string& path, const service::ChannelConfig& channels,
                              std::int64_t frame);

}  // namespace raymcl::view
