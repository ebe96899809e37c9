#include "frame_reader.hpp"

#include <cstdio>

namespace raymcl::recording {

std::string seconds_text(std::int64_t utime) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", 1e-6 * static_cast<double>(utime));
  return text;
}

std::string no_pose_message(const std::string& poses_path, const std::string& frame,
                            std::int64_t utime, const std::vector<service::StampedPose>& poses) {
  return poses_path + ": no pose for " + frame + " (t = " + seconds_text(utime) + ", poses cover " +
         seconds_text(poses.front().utime) + ".." + seconds_text(poses.back().utime) +
         "); see --first, --last";
}

}  // namespace raymcl::recording
