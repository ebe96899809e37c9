#pragma once
/// \file state_file.hpp
/// The daemon's state file (docs/lcm_interface.md "Restarts"): its last TRACKING estimate (body
/// pose, covariance, times), so that a daemon restarted without an init resumes where it was
/// instead of waiting for RAYMCL_INIT. A small versioned text file, one `key value...` line per
/// field, ending in `end` (so that a truncated file is recognised), written atomically: a
/// temporary file in the same directory, fsync, rename over the old one, fsync of the directory.
/// A crash at any point leaves the previous file or the new one, never a mix; the temporary file
/// (`<file>.tmp`) is never read.
#include <cstdint>
#include <optional>
#include <string>

#include "raymcl/pose.hpp"

namespace raymcl::service {

/// Version written on the file's first line (`raymcl-state 1`); another version is refused.
inline constexpr int kStateFileVersion = 1;

/// One saved estimate.
struct SavedState {
  Pose3d T_map_body = Pose3d::Identity();  ///< The estimated body pose.
  Matrix6d covariance = Matrix6d::Zero();  ///< Of T_map_body, as raymcl::PoseEstimate's: over
                                           ///< (x, y, z, roll, pitch, yaw), map frame (m², rad²).
  std::int64_t estimate_utime = 0;         ///< The estimate's time (its depth frame's, µs).
  std::int64_t written_utime = 0;          ///< Wall clock when it was written (µs since 1970).
};

/// The file's text for `state` (what write_state_file writes).
std::string state_file_text(const SavedState& state);

/// Parses and checks a state file's text as read_state_file does; `origin` (the file's name)
/// starts every error message.
SavedState parse_state_text(const std::string& text, const std::string& origin);

/// Writes `state` to `path` atomically (see the file comment). Throws std::runtime_error
/// "<path>: <what>" when it cannot (the previous file is then intact). Blocks for the fsyncs:
/// call it off the filter thread (StateSaver).
void write_state_file(const std::string& path, const SavedState& state);

/// Reads and checks a state file: the version line, every field once, no unknown key, finite
/// values within the bounds RAYMCL_INIT accepts, a unit quaternion, a symmetric positive
/// semi-definite covariance with a positive diagonal, the `end` line. Throws std::runtime_error
/// "<path>: <what>" naming the line or field at fault ("no such file" when it is missing).
SavedState read_state_file(const std::string& path);

/// Why a state read at wall-clock `now_utime` is too old (or from the future, a clock that went
/// back) to resume from: |now − written_utime| > max_age_s. Nothing when it is recent enough.
std::optional<std::string> state_age_problem(const SavedState& state, std::int64_t now_utime,
                                             double max_age_s);

/// The per-axis spread of a Gaussian cloud resumed from `covariance`: the square roots of its
/// diagonal, each at least `floor` (the configured init.sigma), so that a cloud that had
/// converged to centimetres is not degenerate and covers the motion while the daemon was down.
/// The correlations are dropped (the filter's Gaussian initialisation is per axis).
Vector6d resume_sigma(const Matrix6d& covariance, const Vector6d& floor);

}  // namespace raymcl::service
