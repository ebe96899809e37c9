#pragma once
/// \file bus_messages.hpp
/// Raw LCM messages in, decoded inputs out; pipeline results in, LCM messages out. The same
/// code serves the daemon (live bus), replay and eval (log files) and the fuzz targets.
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/wire_guard.hpp"
#include "raymcl/status_t.hpp"

namespace raymcl::service {

/// A message on a channel the pipeline does not listen to.
struct Ignored {};

/// What a raw message on a channel is, after validation and decoding.
using BusInput = std::variant<Ignored, DepthImage, fovis::update_t, raymcl::init_t, Rejection>;

/// Validates (wire_guard) and decodes a raw message by channel: frames to a DepthImage,
/// VO and init to their types; anything malformed to a Rejection naming channel and field.
/// Never throws, never allocates more than the caps allow.
class BusDecoder {
 public:
  BusDecoder(const ChannelConfig& channels, const DecodeLimits& decode_limits,
             const WireLimits& wire_limits = {});
  BusInput decode(const std::string& channel, const void* data, std::size_t size) const noexcept;
  /// True for the channels decode() accepts.
  bool subscribed(const std::string& channel) const;

 private:
  ChannelConfig channels_;
  DecodeLimits decode_limits_;
  WireLimits wire_limits_;
};

/// Feeds one decoded input into the localizer and counts it: a Rejection is counted as
/// undecodable/rejected, a VO update and an init are applied. Returns the depth frame, if the
/// input was one (processing it is the caller's: daemon and replay schedule it differently).
std::optional<DepthImage> route_input(BusInput&& input, const std::string& channel,
                                      const ChannelConfig& channels, Localizer& localizer);

/// Output messages of one processed frame.
raymcl::estimate_t make_estimate_msg(const LocalizerOutput& out, double latency_ms);
bot_core::pose_t make_pose_msg(const LocalizerOutput& out);
/// At most max_particles particles, an even subsample (every k-th), weights as in the filter.
raymcl::particles_t make_particles_msg(std::int64_t utime, const ParticleFilter& filter,
                                       int max_particles);
raymcl::status_t make_status_msg(const ServiceStats& stats, std::int64_t utime, double uptime_s,
                                 const ParticleFilter& filter);

}  // namespace raymcl::service
