#include "tum_folder_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "colour_image_file.hpp"

namespace raymcl::recording {

namespace fs = std::filesystem;

namespace {

/// Colour frames are matched to depth frames within this (TUM's associate.py uses 20 ms).
constexpr std::int64_t kColourMatchUs = 20'000;

}  // namespace

std::vector<std::pair<std::int64_t, std::string>> read_tum_list(const std::string& path,
                                                                const std::string& dir) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing (TUM RGB-D layout)");
  std::vector<std::pair<std::int64_t, std::string>> list;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double t;
    std::string file;
    if (!(fields >> t >> file) || !std::isfinite(t))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 't filename'");
    list.emplace_back(std::llround(t * 1e6), (fs::path(dir) / file).string());
  }
  return list;
}

TumFolderReader::TumFolderReader(const std::string& dir, const RecordingOptions& options)
    : FrameReader(dir), options_(options) {
  format_.units_per_metre = options.depth_units_per_metre.value_or(5000.0);
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw std::runtime_error(dir + ": no such folder");
  const std::string depth_list = (fs::path(dir) / "depth.txt").string();
  const auto depths = read_tum_list(depth_list, dir);
  if (depths.empty()) throw std::runtime_error(depth_list + ": no depth frames");
  std::vector<std::pair<std::int64_t, std::string>> colours;
  const std::string rgb_list = (fs::path(dir) / "rgb.txt").string();
  if (options.colour && fs::is_regular_file(rgb_list, error))
    colours = read_tum_list(rgb_list, dir);
  const std::string truth_path = (fs::path(dir) / "groundtruth.txt").string();
  if (!fs::is_regular_file(truth_path, error))
    throw std::runtime_error(truth_path + ": missing (the camera poses of the frames)");
  std::vector<service::StampedPose> truth = service::read_tum(truth_path);
  std::stable_sort(truth.begin(), truth.end(),
                   [](const auto& a, const auto& b) { return a.utime < b.utime; });

  for (std::size_t i = 0; i < depths.size(); ++i) {
    const int index = static_cast<int>(i);
    if (!options.selection.selects(index)) continue;
    Entry e{index, depths[i].first, depths[i].second, "", Pose3d::Identity()};
    if (!service::interpolate_pose(truth, e.utime, options.max_pose_gap_us, e.T_world_cam))
      throw std::runtime_error(
          no_pose_message(truth_path, "depth frame " + std::to_string(index), e.utime, truth));
    if (!fs::is_regular_file(e.depth, error)) throw std::runtime_error(e.depth + ": missing");
    if (!colours.empty()) {
      const auto nearest = std::min_element(colours.begin(), colours.end(), [&](auto& a, auto& b) {
        return std::llabs(a.first - e.utime) < std::llabs(b.first - e.utime);
      });
      if (std::llabs(nearest->first - e.utime) <= kColourMatchUs) e.colour = nearest->second;
    }
    poses_.push_back({e.utime, e.T_world_cam});
    entries_.push_back(std::move(e));
  }
  if (entries_.empty())
    throw std::runtime_error(depth_list + ": no frames selected (" + std::to_string(depths.size()) +
                             " frames; see --first, --last)");
  size_ = entries_.size();

  const service::DepthImage first = read_depth_png(entries_.front().depth, format_);
  if (options.intrinsics) {
    intrinsics_ = *options.intrinsics;
  } else {
    const std::string camera = (fs::path(dir) / "camera.txt").string();
    std::ifstream in(camera);
    if (!in)
      throw std::runtime_error(
          camera + ": missing; give the camera as --intrinsics " +
          "W,H,FX,FY,CX,CY (TUM's own default: " + std::to_string(first.width) + "," +
          std::to_string(first.height) + ",525,525,319.5,239.5)");
    std::string line;
    bool read = false;
    while (!read && std::getline(in, line)) {
      const auto begin = line.find_first_not_of(" \t\r");
      if (begin == std::string::npos || line[begin] == '#') continue;
      std::istringstream fields(line);
      Intrinsics& K = intrinsics_;
      read = static_cast<bool>(fields >> K.width >> K.height >> K.fx >> K.fy >> K.cx >> K.cy) &&
             K.fx > 0 && K.fy > 0 && std::isfinite(K.cx) && std::isfinite(K.cy);
      if (!read) throw std::runtime_error(camera + ": expected 'W H FX FY CX CY'");
    }
    if (!read) throw std::runtime_error(camera + ": expected 'W H FX FY CX CY'");
  }
  if (first.width != intrinsics_.width || first.height != intrinsics_.height)
    throw std::runtime_error(entries_.front().depth + ": " + std::to_string(first.width) + "x" +
                             std::to_string(first.height) + " pixels, the intrinsics say " +
                             std::to_string(intrinsics_.width) + "x" +
                             std::to_string(intrinsics_.height));
}

std::optional<PosedDepthFrame> TumFolderReader::next() {
  if (at_ == entries_.size()) return std::nullopt;
  const Entry& e = entries_[at_++];
  PosedDepthFrame frame;
  frame.index = e.index;
  frame.name = e.depth;
  frame.depth = read_depth_png(e.depth, format_, intrinsics_.width, intrinsics_.height);
  frame.depth.utime = e.utime;
  frame.T_world_cam = e.T_world_cam;
  frame.colour_path = e.colour;
  if (options_.colour && !e.colour.empty()) frame.colour = read_colour_image(e.colour);
  return frame;
}

}  // namespace raymcl::recording
