#pragma once
/// \file bus_decoder.hpp
/// Raw LCM messages in, decoded inputs out: the one decoder of the daemon (live bus), replay,
/// eval and view (log files) and the fuzz targets.
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/frame_size_rule.hpp"
#include "raymcl/service/localizer_config.hpp"
#include "raymcl/service/rejection.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace raymcl::service {

/// A message on a channel the pipeline does not listen to.
struct Ignored {};

/// What a raw message on a channel is, after validation and decoding.
/// (bot_core::pose_t: a pose-stream odometry input, odometry_inputs.hpp.)
using BusInput =
    std::variant<Ignored, DepthImage, fovis::update_t, raymcl::init_t, Rejection, bot_core::pose_t>;

/// What a channel carries, for counting.
enum class InputKind { kFrame, kOdometry, kInit, kOther };
InputKind input_kind(const ChannelConfig& channels, const std::string& channel);
/// The same for a pipeline's config: its cameras' channels are frames (camera_rig.hpp).
InputKind input_kind(const LocalizerConfig& config, const std::string& channel);

/// Validates (wire_guard) and decodes a raw message by channel: frames to a DepthImage (their
/// size checked against the intrinsics before the payload is inflated), VO and init to their
/// types, an odometry input's messages to fovis::update_t or bot_core::pose_t by fingerprint;
/// anything malformed to a Rejection naming channel and field. Never throws, never
/// allocates more than the caps allow. Immutable after construction: safe from any thread.
class BusDecoder {
 public:
  BusDecoder(const ChannelConfig& channels, const DecodeLimits& decode_limits,
             const FrameSizeRule& frame_size = {}, const WireLimits& wire_limits = {});
  /// The decoder of a pipeline with this config (its channels, limits and intrinsics; with a
  /// `cameras:` list, each camera's channel, size rule and time offset: the frames it decodes
  /// carry their camera index and the offset added to their utime).
  explicit BusDecoder(const LocalizerConfig& config);
  BusInput decode(const std::string& channel, const void* data, std::size_t size) const noexcept;
  /// True for the channels decode() accepts.
  bool subscribed(const std::string& channel) const;

 private:
  ChannelConfig channels_;
  std::vector<OdometryInputConfig> odometry_inputs_;  ///< effective_odometry_inputs.
  DecodeLimits decode_limits_;
  FrameSizeRule frame_size_;
  WireLimits wire_limits_;
  /// A `cameras:` rig (empty without one): a frame channel, its camera's size rule and offset.
  struct RigChannel {
    std::string channel;
    FrameSizeRule frame_size;
    std::int64_t time_offset_us = 0;
  };
  std::vector<RigChannel> rig_;
};

}  // namespace raymcl::service
