#include "tum_dataset_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::sim {

namespace fs = std::filesystem;

namespace {

std::ofstream open_list(const std::string& path, const char* what) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "# " << what << "\n# file: 'raymcl-sim'\n";
  return out;
}

}  // namespace

TumDatasetWriter::TumDatasetWriter(const std::string& dir, const Intrinsics& intrinsics,
                                   bool with_rgb)
    : dir_(dir), intrinsics_(intrinsics), with_rgb_(with_rgb) {
  std::error_code error;
  fs::create_directories(fs::path(dir) / "depth", error);
  if (!error && with_rgb) fs::create_directories(fs::path(dir) / "rgb", error);
  if (error) throw std::runtime_error(dir + ": cannot create the TUM folder: " + error.message());
  if (with_rgb) {
    rgb_list_ = open_list(dir + "/rgb.txt", "color images");
    rgb_list_ << "# timestamp filename\n";
  }
  depth_list_ = open_list(dir + "/depth.txt", "depth maps");
  depth_list_ << "# timestamp filename\n";
  groundtruth_ = open_list(dir + "/groundtruth.txt", "ground truth trajectory");
  groundtruth_ << "# timestamp tx ty tz qx qy qz qw\n";
  std::ofstream camera(dir + "/camera.txt");
  camera << "# pinhole intrinsics of rgb/ and depth/ (registered): width height fx fy cx cy\n"
         << intrinsics.width << " " << intrinsics.height << " " << intrinsics.fx << " "
         << intrinsics.fy << " " << intrinsics.cx << " " << intrinsics.cy << "\n";
  if (!camera) throw std::runtime_error(dir + "/camera.txt: cannot write");
}

std::string TumDatasetWriter::stamp(std::int64_t utime) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(utime / 1000000),
                static_cast<long long>(utime % 1000000));
  return buf;
}

void TumDatasetWriter::write(std::int64_t utime, const std::uint16_t* depth_mm,
                             const std::uint8_t* rgb, const Pose3d& T_map_cam) {
  const int w = intrinsics_.width, h = intrinsics_.height;
  const std::string t = stamp(utime);
  cv::Mat depth(h, w, CV_16UC1);
  for (int v = 0; v < h; ++v) {
    auto* row = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < w; ++u) {
      const unsigned value = 5u * depth_mm[static_cast<std::size_t>(v) * w + u];  // mm → 1/5000 m
      row[u] = value <= 65535u ? static_cast<std::uint16_t>(value) : 0;
    }
  }
  const std::string depth_name = "depth/" + t + ".png";
  if (!cv::imwrite(dir_ + "/" + depth_name, depth))
    throw std::runtime_error(dir_ + "/" + depth_name + ": cannot write");
  depth_list_ << t << " " << depth_name << "\n";
  if (with_rgb_ && rgb) {
    cv::Mat bgr(h, w, CV_8UC3);
    for (int v = 0; v < h; ++v) {
      auto* row = bgr.ptr<std::uint8_t>(v);
      const std::uint8_t* src = rgb + 3 * static_cast<std::size_t>(v) * w;
      for (int u = 0; u < w; ++u) {
        row[3 * u] = src[3 * u + 2];  // OpenCV stores BGR.
        row[3 * u + 1] = src[3 * u + 1];
        row[3 * u + 2] = src[3 * u];
      }
    }
    const std::string rgb_name = "rgb/" + t + ".png";
    if (!cv::imwrite(dir_ + "/" + rgb_name, bgr))
      throw std::runtime_error(dir_ + "/" + rgb_name + ": cannot write");
    rgb_list_ << t << " " << rgb_name << "\n";
  }
  groundtruth_ << service::format_tum_line(utime, T_map_cam) << "\n";
  if (!depth_list_ || !groundtruth_ || (with_rgb_ && !rgb_list_))
    throw std::runtime_error(dir_ + ": writing the TUM lists failed");
}

}  // namespace raymcl::sim
