#include "raymcl/service/bus_decoder.hpp"

#include <cmath>
#include <cstdint>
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

InputKind input_kind(const LocalizerConfig& config, const std::string& channel) {
  if (frame_camera(config, channel)) return InputKind::kFrame;
  const InputKind kind = input_kind(config.channels, channel);
  return kind == InputKind::kFrame ? InputKind::kOther : kind;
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
  for (const CameraConfig& camera : config.cameras)
    rig_.push_back({camera.channel, FrameSizeRule::of(camera.intrinsics, camera.decimation),
                    static_cast<std::int64_t>(std::llround(camera.time_offset_s * 1e6))});
  odometry_inputs_ = effective_odometry_inputs(config.odometry_inputs, config.channels.odometry);
}

bool BusDecoder::subscribed(const std::string& channel) const {
  for (const OdometryInputConfig& in : odometry_inputs_)
    if (in.channel == channel) return true;
  // lcm.channels.odometry is read only as an odometry input (by default the only one).
  const InputKind kind = input_kind(channels_, channel);
  if (!rig_.empty()) {
    // A rig's frames come on its cameras' channels only.
    for (const RigChannel& rig : rig_)
      if (rig.channel == channel) return true;
    return kind == InputKind::kInit;
  }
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

/// A frame of a rig camera: a kinect.frame_msg_t or a bot_core.images_t by its fingerprint (the
/// first 8 bytes of an LCM message), stamped with the camera and its clock offset.
BusInput decode_rig_frame(const std::string& channel, const void* data, std::size_t size,
                          int camera, std::int64_t time_offset_us, const WireLimits& wire_limits,
                          const DecodeLimits& decode_limits, const FrameSizeRule& frame_size) {
  // Anything but images_t's fingerprint (or too short for one) is decoded, and reported, as a
  // kinect.frame_msg_t.
  BusInput input =
      message_fingerprint(data, size) == static_cast<std::uint64_t>(bot_core::images_t::getHash())
          ? decode_as<bot_core::images_t>(channel, data, size, wire_limits, decode_limits,
                                          frame_size)
          : decode_as<kinect::frame_msg_t>(channel, data, size, wire_limits, decode_limits,
                                           frame_size);
  if (auto* image = std::get_if<DepthImage>(&input)) {
    image->camera = camera;
    image->utime += time_offset_us;
  }
  return input;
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
    if (!rig_.empty()) {
      for (std::size_t i = 0; i < rig_.size(); ++i)
        if (rig_[i].channel == channel)
          return decode_rig_frame(channel, data, size, static_cast<int>(i), rig_[i].time_offset_us,
                                  wire_limits_, decode_limits_, rig_[i].frame_size);
      if (channel == channels_.kinect_frame || channel == channels_.openni_frame) return Ignored{};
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
