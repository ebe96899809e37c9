#include "vo_pipeline.hpp"

#include <chrono>

#include "colour_image_file.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"
#include "vo_update_message.hpp"

namespace raymcl::vo {

const char* status_name(std::int8_t status) {
  switch (status) {
    case fovis::update_t::NO_DATA:
      return "NO_DATA";
    case fovis::update_t::ESTIMATE_VALID:
      return "VALID";
    case fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES:
      return "INSUFFICIENT_FEATURES";
    case fovis::update_t::ESTIMATE_DEGENERATE:
      return "DEGENERATE";
    case fovis::update_t::ESTIMATE_REPROJECTION_ERROR:
      return "REPROJECTION_ERROR";
  }
  return "UNKNOWN";
}

VoPipeline::VoPipeline(const VoOptions& options)
    : options_(options),
      odometry_(options.intrinsics, options.odometry),
      jpeg_(recording::opencv_jpeg_decoder()) {}

std::optional<std::vector<std::uint8_t>> VoPipeline::on_frame(const void* data, std::size_t size) {
  ++stats_.frames;
  const auto start = std::chrono::steady_clock::now();
  const auto reject = [&](const service::Rejection& why) {
    stats_.rejected.add(why.reason);
    stats_.last_rejection = why.text();
  };
  kinect::frame_msg_t msg{};
  service::Rejection why;
  if (!service::safe_decode(data, size, msg, why)) {
    if (why.message.empty()) why.message = options_.frame_channel + ": " + why.text();
    reject(why);
    return std::nullopt;
  }
  service::DepthImage depth;
  if (!service::decode_depth(msg, depth, why, {}, options_.frame_channel)) {
    reject(why);
    return std::nullopt;
  }
  service::RgbImage rgb;
  const bool colour = uses_colour(options_.odometry.method);
  if (colour) {
    if (!service::decode_rgb(msg, rgb, why, jpeg_, {}, options_.frame_channel)) {
      reject(why);
      return std::nullopt;
    }
    if (rgb.width != depth.width || rgb.height != depth.height) {
      reject({service::Reason::kColourSize,
              options_.frame_channel + ": colour " + std::to_string(rgb.width) + "×" +
                  std::to_string(rgb.height) + " is not the depth's " +
                  std::to_string(depth.width) + "×" + std::to_string(depth.height) +
                  " (--method needs registered RGB-D)"});
      return std::nullopt;
    }
  }

  std::optional<OdometryResult> result;
  try {
    result = odometry_.process(depth, colour ? &rgb : nullptr);
  } catch (const std::exception& e) {
    reject({service::Reason::kOdometryFailed, options_.frame_channel + ": " + e.what()});
    return std::nullopt;
  }
  stats_.odometry_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  if (!result) {  // the first frame, or one after a gap: the trajectory (re)starts here
    trajectory_.push_back(
        {depth.utime, trajectory_.empty() ? Pose3d::Identity() : trajectory_.back().T_map_cam});
    return std::nullopt;
  }
  ++stats_.updates;
  if (result->status == fovis::update_t::ESTIMATE_VALID) {
    ++stats_.valid;
  } else {
    ++stats_.not_valid[status_name(result->status)];
  }
  const Pose3d last = trajectory_.empty() ? Pose3d::Identity() : trajectory_.back().T_map_cam;
  trajectory_.push_back({depth.utime, last * result->T_prev_curr});
  const fovis::update_t update = to_update_message(*result);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(update.getEncodedSize()));
  update.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace raymcl::vo
