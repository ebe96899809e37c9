#pragma once
/// \file seven_scenes_reader.hpp
/// A recording in the Microsoft 7-Scenes layout (Shotton et al., CVPR 2013):
/// `frame-NNNNNN.depth.png` (16-bit millimetres; 0 and 65535 = no return),
/// `frame-NNNNNN.pose.txt` (4×4 camera optical frame to world), optionally
/// `frame-NNNNNN.color.png|jpg` and `camera-intrinsics.txt` (the 3×3 matrix K; 7-Scenes itself
/// ships without it: fx = fy = 585, cx = 320, cy = 240). Frame i was taken at i / rate.
#include <map>
#include <string>

#include "depth_png.hpp"
#include "frame_reader.hpp"

namespace raymcl::recording {

class SevenScenesReader : public FrameReader {
 public:
  /// Lists the folder and checks that every selected frame has its depth image and pose file
  /// and that the intrinsics are known (camera-intrinsics.txt or options.intrinsics, the size
  /// from the first depth image). Throws std::runtime_error naming the folder or file.
  SevenScenesReader(const std::string& dir, const RecordingOptions& options);

  std::optional<PosedDepthFrame> next() override;

 private:
  std::string dir_;
  RecordingOptions options_;
  DepthPngFormat format_;
  std::map<int, std::string> stems_;  ///< Selected frame number → "DIR/frame-NNNNNN".
  std::map<int, std::string>::const_iterator at_;
  std::size_t returned_ = 0;
};

/// Reads camera-intrinsics.txt: the 3×3 matrix [fx 0 cx; 0 fy cy; 0 0 1]. Throws
/// std::runtime_error naming the file when it is not one.
Intrinsics read_intrinsics_matrix(const std::string& path, int width, int height);

}  // namespace raymcl::recording
