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
      decode_limits_(decode_limits),
      frame_size_(frame_size),
      wire_limits_(wire_limits) {}

BusDecoder::BusDecoder(const LocalizerConfig& config)
    : BusDecoder(config.channels, config.decode,
                 FrameSizeRule::of(config.intrinsics, config.decimation)) {}

bool BusDecoder::subscribed(const std::string& channel) const {
  return input_kind(channels_, channel) != InputKind::kOther;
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
    if (channel == channels_.kinect_frame)
      return decode_as<kinect::frame_msg_t>(channel, data, size, wire_limits_, decode_limits_,
                                            frame_size_);
    if (channel == channels_.openni_frame)
      return decode_as<bot_core::images_t>(channel, data, size, wire_limits_, decode_limits_,
                                           frame_size_);
    if (channel == channels_.odometry)
      return decode_as<fovis::update_t>(channel, data, size, wire_limits_, decode_limits_,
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
