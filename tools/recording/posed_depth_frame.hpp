#pragma once
/// \file posed_depth_frame.hpp
/// One frame of an RGB-D recording as the map and import tools use it: depth in the project's
/// canonical form (uint16 millimetres, 0 = no return), the camera pose in the recording's world
/// frame, and optionally the colour image.
#include <optional>
#include <string>

#include "raymcl/pose.hpp"
#include "raymcl/service/depth_image.hpp"
#include "raymcl/service/rgb_image.hpp"

namespace raymcl::recording {

struct PosedDepthFrame {
  int index = 0;     ///< Frame number in the recording: NNNNNN of a 7-Scenes file, the line of
                     ///< depth.txt (0-based) in a TUM folder, the depth message (0-based) in a log.
  std::string name;  ///< Where it came from, for messages (a path).
  service::DepthImage depth;                ///< Depth (mm) and the frame's time (utime).
  Pose3d T_world_cam = Pose3d::Identity();  ///< Camera optical frame in the world frame.
  std::optional<service::RgbImage> colour;  ///< Decoded colour, when asked for and present.
  std::string colour_path;  ///< The colour file of a folder frame ("" when none or a log): lets
                            ///< raymcl-import pass a JPEG through without decoding it.
};

}  // namespace raymcl::recording
