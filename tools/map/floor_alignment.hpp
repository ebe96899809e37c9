#pragma once
/// \file floor_alignment.hpp
/// The rigid transform that makes a fused map Z up with its floor at z = 0 (tools/map/README.md
/// "Gravity and the floor"). From a gravity vector in the recording's world frame, or with the
/// floor plane itself found in the mesh (`--up floor`). The map keeps its x and y: the rotation
/// is the smallest one taking "up" onto +Z, the translation only moves z.
#include <string>
#include <vector>

#include "raymcl/pose.hpp"
#include "raymcl/triangle_mesh.hpp"

namespace raymcl::map_tool {

struct FloorSettings {
  double min_area_m2 = 0.5;  ///< Least horizontal area (m²) a surface needs to be the floor
                             ///< (below: a step, a shelf or noise).
  double horizontal_tolerance_deg = 15.0;  ///< A triangle is horizontal when its normal is within
                                           ///< this of up (marching-cubes normals are noisy).
  double plane_tolerance_m = 0.02;         ///< Half-thickness of the floor slab (m).
  double prior_tolerance_deg = 45.0;  ///< --up floor: up lies within this of the cameras' mean up
                                      ///< (−Y of the optical frame; hand-held cameras are roughly
                                      ///< level in roll and pitched less than this).
  double camera_clearance_m = 0.05;   ///< The floor lies at least this far below every camera.
};

struct FloorAlignment {
  Pose3d T_out_in = Pose3d::Identity();  ///< Recording world frame → output map frame.
  Eigen::Vector3d up_in = Eigen::Vector3d::UnitZ();  ///< Up (unit) in the recording's world frame.
  bool floor_found = false;            ///< A floor of at least min_area_m2 was found (else z = 0 is
                                       ///< the lowest surface).
  double floor_area_m2 = 0.0;          ///< Horizontal area in the floor slab.
  double floor_below_cameras_m = 0.0;  ///< Mean camera height above the floor.
  std::string summary;                 ///< One line for the user: what was found.
};

/// Up = −gravity; the floor: the lowest horizontal surface of min_area_m2 below the cameras.
/// Without one, z = 0 is the lowest 1 % of the mesh's area (floor_found false). Throws
/// std::invalid_argument for a zero or non-finite gravity vector or an empty mesh.
FloorAlignment align_with_gravity(const TriangleMesh& mesh, const std::vector<Pose3d>& T_in_cams,
                                  const Eigen::Vector3d& gravity_in, const FloorSettings& settings);

/// Up from the mesh: the dominant direction of the roughly horizontal triangles (within
/// prior_tolerance_deg of the cameras' mean up), then the floor as with gravity, and up refined
/// to the floor slab's own normal (a plane fit). Throws std::runtime_error when no floor of
/// min_area_m2 is found below the cameras (with the largest candidate in the message).
FloorAlignment align_to_floor(const TriangleMesh& mesh, const std::vector<Pose3d>& T_in_cams,
                              const FloorSettings& settings);

/// Reads a gravity vector: three numbers (any white space), e.g. 7-Scenes'
/// gravity-direction.txt. Throws std::runtime_error naming the file.
Eigen::Vector3d read_gravity_file(const std::string& path);

}  // namespace raymcl::map_tool
