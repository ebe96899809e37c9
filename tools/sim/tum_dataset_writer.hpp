#pragma once
/// \file tum_dataset_writer.hpp
/// A TUM RGB-D benchmark folder (Sturm et al. 2012, vision.in.tum.de/data/datasets/rgbd-dataset/
/// file_formats), as KinFu and most RGB-D SLAM tools read it: rgb/<t>.png (8-bit colour),
/// depth/<t>.png (16-bit, 5000 per metre, 0 = no return), rgb.txt, depth.txt and groundtruth.txt
/// (`t tx ty tz qx qy qz qw`, camera optical frame), t in seconds. Also camera.txt with the
/// intrinsics, which the TUM layout otherwise leaves to the reader.
#include <cstdint>
#include <fstream>
#include <string>

#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

class TumDatasetWriter {
 public:
  /// Creates `dir` (and rgb/, depth/); `with_rgb` false leaves out rgb/ and rgb.txt. Throws
  /// std::runtime_error naming the path when it cannot.
  TumDatasetWriter(const std::string& dir, const Intrinsics& intrinsics, bool with_rgb);

  /// One frame: depth in mm (scaled to 5000/m; beyond 13.1 m becomes 0), rgb 3·w·h bytes or null.
  void write(std::int64_t utime, const std::uint16_t* depth_mm, const std::uint8_t* rgb,
             const Pose3d& T_map_cam);

  /// TUM file-name stamp of a time: seconds with six decimals.
  static std::string stamp(std::int64_t utime);

 private:
  std::string dir_;
  Intrinsics intrinsics_;
  bool with_rgb_;
  std::ofstream rgb_list_, depth_list_, groundtruth_;
};

}  // namespace raymcl::sim
