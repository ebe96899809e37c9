#include "log_frame_reader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <lcm/lcm-cpp.hpp>
#include <sstream>
#include <stdexcept>

#include "colour_image_file.hpp"
#include "kinect/frame_msg_t.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace raymcl::recording {

namespace {

std::unique_ptr<lcm::LogFile> open_log(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  auto log = std::make_unique<lcm::LogFile>(path, "r");
  if (!log->good()) throw std::runtime_error(path + ": cannot open the LCM log");
  return log;
}

}  // namespace

LogFrameReader::LogFrameReader(const std::string& log_path, const std::string& poses_path,
                               const RecordingOptions& options)
    : FrameReader(log_path), log_path_(log_path), options_(options), jpeg_(opencv_jpeg_decoder()) {
  intrinsics_ = options.intrinsics.value_or(Intrinsics{});
  std::vector<service::StampedPose> poses = service::read_tum(poses_path);
  std::stable_sort(poses.begin(), poses.end(),
                   [](const auto& a, const auto& b) { return a.utime < b.utime; });
  auto log = open_log(log_path);
  int index = 0, frames = 0;
  service::DepthImage depth;
  while (read_frame(*log, index, depth, nullptr)) {
    ++frames;
    if (!options.selection.selects(index)) continue;
    if (depth.width != intrinsics_.width || depth.height != intrinsics_.height)
      throw std::runtime_error(log_path + ": frame " + std::to_string(index) + " on " +
                               options.channel + " is " + std::to_string(depth.width) + "x" +
                               std::to_string(depth.height) + ", the intrinsics say " +
                               std::to_string(intrinsics_.width) + "x" +
                               std::to_string(intrinsics_.height) + " (--intrinsics)");
    Pose3d T = Pose3d::Identity();
    if (!service::interpolate_pose(poses, depth.utime, options.max_pose_gap_us, T))
      throw std::runtime_error(no_pose_message(
          poses_path, "frame " + std::to_string(index) + " of " + log_path, depth.utime, poses));
    poses_.push_back({depth.utime, T});
  }
  if (frames == 0)
    throw std::runtime_error(log_path + ": no kinect.frame_msg_t depth frames on " +
                             options.channel);
  if (poses_.empty())
    throw std::runtime_error(log_path + ": no frames selected (" + std::to_string(frames) +
                             " frames; see --first, --last)");
  size_ = poses_.size();
}

LogFrameReader::~LogFrameReader() = default;

bool LogFrameReader::read_frame(lcm::LogFile& log, int& index, service::DepthImage& depth,
                                std::optional<service::RgbImage>* colour) {
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel != options_.channel) continue;
    index = next_index_++;
    kinect::frame_msg_t msg;
    service::Rejection why;
    if (!service::safe_decode(event->data, static_cast<std::size_t>(event->datalen), msg, why) ||
        !service::decode_depth(msg, depth, why, {}, options_.channel))
      throw std::runtime_error(log_path_ + ": frame " + std::to_string(index) + " on " +
                               options_.channel + ": " + why.message);
    if (colour) {
      service::RgbImage rgb;
      if (service::decode_rgb(msg, rgb, why, jpeg_, {}, options_.channel))
        *colour = std::move(rgb);
      else
        colour->reset();
    }
    return true;
  }
  return false;
}

std::optional<PosedDepthFrame> LogFrameReader::next() {
  if (returned_ == size_) return std::nullopt;
  if (!log_) {
    log_ = open_log(log_path_);
    next_index_ = 0;
  }
  PosedDepthFrame frame;
  std::optional<service::RgbImage> colour;
  while (read_frame(*log_, frame.index, frame.depth, options_.colour ? &colour : nullptr)) {
    if (!options_.selection.selects(frame.index)) continue;
    frame.name = log_path_ + " frame " + std::to_string(frame.index);
    frame.T_world_cam = poses_[returned_++].T_map_cam;
    frame.colour = std::move(colour);
    return frame;
  }
  throw std::runtime_error(log_path_ + ": changed while it was read");
}

}  // namespace raymcl::recording
