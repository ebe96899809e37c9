#pragma once
/// \file floor_observation.hpp
/// The floor in a measured frame (docs/filter.md §2): where a camera sees the floor, its height
/// above it and its tilt are measured, not guessed. Global samples drawn with them search three
/// unknowns (x, y, heading) instead of six.
#include <cstdint>
#include <optional>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/pose.hpp"

namespace raymcl {

struct FloorObservationParams {
  double max_tilt_deg = 20.0;    ///< The floor's normal lies within this of the level body's up.
  double min_below_m = 0.2;      ///< Floor points lie at least this far below the camera (m).
  double inlier_m = 0.02;        ///< A point within inlier_m + inlier_per_m2 · depth² of the
  double inlier_per_m2 = 0.005;  ///< plane supports it (m, 1/m): depth noise grows with depth².
  double min_support = 0.08;     ///< Share of the frame's valid pixels the floor must hold.
  int min_points = 12;           ///< ... and at least this many pixels.
  int trials = 200;              ///< Deterministic RANSAC trials (point triples).
};

/// A plane found below the camera.
struct FloorObservation {
  double camera_height = 0.0;  ///< The camera's optical centre above the floor (m).
  /// Rotation of the body that levels the observed floor: for a body at T_map_body with this
  /// rotation (before its heading), the floor's normal is the map's +Z.
  Eigen::Matrix3d R_level_body = Eigen::Matrix3d::Identity();
  int support = 0;  ///< Pixels on the plane.
  /// Per pixel of the image observed (its index): 1 where the pixel lies on the plane. The
  /// recovery monitor judges the fit without them: a flat floor fits at any place.
  std::vector<std::uint8_t> on_floor;
};

/// Looks for the floor in a decimated image (camera.pixel_count() optical depths in metres, NaN
/// = no return) seen by a camera mounted at T_body_cam on a body assumed nearly level: the plane
/// with the most inliers among planes below the camera whose normal is within max_tilt of the
/// body's up axis. Deterministic (fixed triple order). Nothing when no plane has the support.
std::optional<FloorObservation> observe_floor(const std::vector<float>& depth_m,
                                              const DecimatedCamera& camera,
                                              const Pose3d& T_body_cam,
                                              const FloorObservationParams& params = {});

}  // namespace raymcl
