#pragma once
/// \file tum_trajectory.hpp
/// TUM trajectory files (docs/frames.md): one line per pose, `t tx ty tz qx qy qz qw`, t in
/// seconds, the camera optical frame in the map frame; '#' starts a comment.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "raymcl/pose.hpp"

namespace raymcl::service {

struct StampedPose {
  std::int64_t utime = 0;  ///< Microseconds.
  Pose3d T_map_cam = Pose3d::Identity();
};

/// Reads a whole TUM file; throws std::runtime_error("<path>:<line>: <what>") on a bad line and
/// for a missing or empty file.
std::vector<StampedPose> read_tum(const std::string& path);

/// One TUM line (no newline), seconds with microsecond precision.
std::string format_tum_line(std::int64_t utime, const Pose3d& T_map_cam);

/// Writes poses to a TUM file; throws std::runtime_error naming the path on failure.
void write_tum(const std::string& path, const std::vector<StampedPose>& poses);

/// The pose a fraction s of the way from a (s = 0) to b (s = 1): position linear, orientation
/// slerp (shortest arc), as between two samples of a trajectory or of a pose stream.
Pose3d interpolate_pose(const Pose3d& a, const Pose3d& b, double s);

/// The pose of a trajectory at time `utime`, linearly interpolated (slerp for rotation) between
/// the two surrounding samples; false when utime is outside the trajectory by more than
/// max_gap_us. Precondition: poses sorted by time.
bool interpolate_pose(const std::vector<StampedPose>& poses, std::int64_t utime,
                      std::int64_t max_gap_us, Pose3d& T_map_cam);

}  // namespace raymcl::service
