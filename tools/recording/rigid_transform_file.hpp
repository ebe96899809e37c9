#pragma once
/// \file rigid_transform_file.hpp
/// Rigid transforms as text: a 4×4 homogeneous matrix, row-major, whitespace-separated, '#'
/// starting a comment line. This is the 7-Scenes `frame-NNNNNN.pose.txt` layout (camera to
/// world) and the `MAP.transform.txt` that `raymcl-map fuse --gravity/--up` writes beside a map
/// (T_out_in: the recording's world frame into the output map frame).
#include <string>
#include <vector>

#include "raymcl/pose.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::recording {

/// Reads a 4×4 rigid transform. The rotation block must be orthonormal to within 1e-3 (a file
/// printed with a few digits is re-orthonormalised; anything further off is not a rotation),
/// the last row (0, 0, 0, 1). Throws std::runtime_error("<path>: <what>") for a missing file,
/// fewer or more than 16 numbers, non-finite values or a matrix that is not rigid.
Pose3d read_rigid_transform(const std::string& path);

/// Writes T as a 4×4 matrix after the comment lines in `comment` (each prefixed with "# "),
/// 17 significant digits (reads back bit for bit). Throws std::runtime_error naming the path.
void write_rigid_transform(const std::string& path, const Pose3d& T, const std::string& comment);

/// Moves every pose of a trajectory into another frame: T_out_cam = T_out_in · T_in_cam.
std::vector<service::StampedPose> transform_poses(const std::vector<service::StampedPose>& poses,
                                                  const Pose3d& T_out_in);

}  // namespace raymcl::recording
