#include "seven_scenes_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "colour_image_file.hpp"
#include "rigid_transform_file.hpp"

namespace raymcl::recording {

namespace fs = std::filesystem;

namespace {

/// "NNNNNN" of "frame-NNNNNN.depth.png" (1 to 9 digits), or "" for any other name.
std::string frame_number_of(const std::string& name) {
  const std::string prefix = "frame-", suffix = ".depth.png";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return "";
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return "";
  return digits;
}

}  // namespace

Intrinsics read_intrinsics_matrix(const std::string& path, int width, int height) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  double k[9];
  for (double& v : k)
    if (!(in >> v)) throw std::runtime_error(path + ": expected a 3x3 camera matrix (9 numbers)");
  const bool pinhole = k[1] == 0.0 && k[3] == 0.0 && k[6] == 0.0 && k[7] == 0.0 && k[8] == 1.0;
  if (!pinhole || !(k[0] > 0.0) || !(k[4] > 0.0) || !std::isfinite(k[2]) || !std::isfinite(k[5]))
    throw std::runtime_error(path + ": not a pinhole camera matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = k[0];
  K.fy = k[4];
  K.cx = k[2];
  K.cy = k[5];
  return K;
}

SevenScenesReader::SevenScenesReader(const std::string& dir, const RecordingOptions& options)
    : FrameReader(dir), dir_(dir), options_(options) {
  format_.units_per_metre = options.depth_units_per_metre.value_or(1000.0);
  format_.max_is_no_return = true;
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw std::runtime_error(dir + ": no such folder");
  std::set<int> all;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const std::string digits = frame_number_of(name);
    if (digits.empty()) continue;
    const int index = std::stoi(digits);
    all.insert(index);
    if (options.selection.selects(index))
      stems_[index] = (fs::path(dir) / ("frame-" + digits)).string();
  }
  if (error) throw std::runtime_error(dir + ": cannot list: " + error.message());
  if (all.empty())
    throw std::runtime_error(dir + ": no frame-NNNNNN.depth.png files (7-Scenes layout)");
  if (stems_.empty())
    throw std::runtime_error(dir + ": no frames selected (frames " + std::to_string(*all.begin()) +
                             ".." + std::to_string(*all.rbegin()) + "; see --first, --last)");
  // Gaps in the numbering inside the selection are missing depth images.
  const int lo = stems_.begin()->first, hi = stems_.rbegin()->first;
  for (int i = lo; i <= hi; ++i)
    if (options.selection.selects(i) && !stems_.count(i)) {
      char name[32];
      std::snprintf(name, sizeof name, "frame-%06d.depth.png", i);
      throw std::runtime_error((fs::path(dir) / name).string() + ": missing");
    }
  for (const auto& [index, stem] : stems_) {
    if (!fs::is_regular_file(stem + ".pose.txt", error))
      throw std::runtime_error(stem + ".pose.txt: missing (frame " + std::to_string(index) +
                               " has a depth image but no pose)");
    const std::int64_t utime =
        options.start_utime +
        static_cast<std::int64_t>(std::llround(index * 1e6 / options.rate_hz));
    poses_.push_back({utime, read_rigid_transform(stem + ".pose.txt")});
  }
  size_ = stems_.size();

  const service::DepthImage first = read_depth_png(stems_.begin()->second + ".depth.png", format_);
  if (options.intrinsics) {
    intrinsics_ = *options.intrinsics;
  } else {
    const std::string path = (fs::path(dir) / "camera-intrinsics.txt").string();
    if (!fs::is_regular_file(path, error))
      throw std::runtime_error(path + ": missing; give the camera as --intrinsics " +
                               "W,H,FX,FY,CX,CY (7-Scenes: " + std::to_string(first.width) + "," +
                               std::to_string(first.height) + ",585,585,320,240)");
    intrinsics_ = read_intrinsics_matrix(path, first.width, first.height);
  }
  if (first.width != intrinsics_.width || first.height != intrinsics_.height)
    throw std::runtime_error(stems_.begin()->second + ".depth.png: " + std::to_string(first.width) +
                             "x" + std::to_string(first.height) + " pixels, the intrinsics say " +
                             std::to_string(intrinsics_.width) + "x" +
                             std::to_string(intrinsics_.height));
  at_ = stems_.begin();
}

std::optional<PosedDepthFrame> SevenScenesReader::next() {
  if (at_ == stems_.end()) return std::nullopt;
  const service::StampedPose& pose = poses_[returned_++];
  const auto& [index, stem] = *at_++;
  PosedDepthFrame frame;
  frame.index = index;
  frame.name = stem + ".depth.png";
  frame.depth = read_depth_png(frame.name, format_, intrinsics_.width, intrinsics_.height);
  frame.depth.utime = pose.utime;
  frame.T_world_cam = pose.T_map_cam;
  std::error_code error;
  for (const char* extension : {".color.png", ".color.jpg"})
    if (fs::is_regular_file(stem + extension, error)) frame.colour_path = stem + extension;
  if (options_.colour && !frame.colour_path.empty())
    frame.colour = read_colour_image(frame.colour_path);
  return frame;
}

}  // namespace raymcl::recording
