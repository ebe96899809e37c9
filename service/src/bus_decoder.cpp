#include "raymcl/service/bus_decoder.hpp"

#include <type_traits>

#include "bot_core/images_t.hpp"
#include "kinect/frame_msg_t.hpp"

namespace raymcl::service {

InputKind input_kind(const ChannelConfig& channels, const std::string& channel) {
  if (channel == channels.kinect_frame || channel == channels.openni_frame)
    return InputKind::kFrame;
  if (channel == channels.odometry) return InputKind::kOdometry;
  if (channel == channels.init) return InputKind::kInit;
  return InputKind::kOther;
}

BusDecoder::BusDecoder(const ChannelConfig& channels, const DecodeLimits& decode_limits,
                       const FrameSizeRule& frame_size, const WireLimits& wire_limits)
    : channels_(channels),
      odometry_inputs_(effective_odometry_inputs({}, channels.odometry)),
      decode_limits_(decode_limits),
      frame_size_(frame_size),
      wire_limits_(wire_limits) {}

BusDecoder::BusDecoder(const LocalizerConfig& config)
    : BusDecoder(config.channels, config.decode,
                 FrameSizeRule::of(config.intrinsics, config.decimation)) {
  odometry_inputs_ = effective_odometry_inputs(config.odometry_inputs, config.channels.odometry);
}

bool BusDecoder::subscribed(const std::string& channel) const {
  for (const OdometryInputConfig& in : odometry_inputs_)
    if (in.channel == channel) return true;
  // lcm.channels.odometry is read only as an odometry input (by default the only one).
  const InputKind kind = input_kind(channels_, channel);
  return kind != InputKind::kOther && kind != InputKind::kOdometry;
}

namespace {
Rejection named(const std::string& channel, Rejection why) {
  why.message = channel + ": " + why.text();
  return why;
}

/// Wire check and LCM decode of a T; frames are then decoded to a DepthImage.
template <class T>
BusInput decode_as(const std::string& channel, const void* data, std::size_t size,
                   const WireLimits& wire_limits, const DecodeLimits& decode_limits,
                   const FrameSizeRule& frame_size) {
  Rejection why;
  T msg;
  if (!safe_decode(data, size, msg, why, wire_limits)) return named(channel, why);
  if constexpr (std::is_same_v<T, kinect::frame_msg_t> || std::is_same_v<T, bot_core::images_t>) {
    DepthImage image;
    if (!decode_depth(msg, image, why, decode_limits, channel, frame_size)) return why;
    return image;
  } else {
    return msg;
  }
}
}  // namespace

BusInput BusDecoder::decode(const std::string& channel, const void* data,
                            std::size_t size) const noexcept {
  try {
    for (const OdometryInputConfig& in : odometry_inputs_) {
      if (in.channel != channel) continue;
      OdometryType type = in.type;
      if (type == OdometryType::kAuto) {
        const std::optional<OdometryType> found = odometry_message_type(data, size);
        if (!found && size >= 8)
          return Rejection{Reason::kBadHash, channel +
                                                 ": fingerprint is neither fovis.update_t's nor "
                                                 "bot_core.pose_t's (an odometry input)"};
        type = found.value_or(OdometryType::kFovis);  // too short: reported as truncated
      }
      if (type == OdometryType::kPose)
        return decode_as<bot_core::pose_t>(channel, data, size, wire_limits_, decode_limits_,
                                           frame_size_);
      return decode_as<fovis::update_t>(channel, data, size, wire_limits_, decode_limits_,
                                        frame_size_);
    }
    if (channel == channels_.kinect_frame)
      return decode_as<kinect::frame_msg_t>(channel, data, size, wire_limits_, decode_limits_,
                                            frame_size_);
    if (channel == channels_.openni_frame)
      return decode_as<bot_core::images_t>(channel, data, size, wire_limits_, decode_limits_,
                                           frame_size_);
    if (channel == channels_.init)
      return decode_as<raymcl::init_t>(channel, data, size, wire_limits_, decode_limits_,
                                       frame_size_);
    return Ignored{};
  } catch (...) {
    return Rejection{Reason::kInternal, channel + ": unexpected failure while decoding"};
  }
}

}  // namespace raymcl::service
