#pragma once
/// \file synthetic_scene.hpp
/// Small synthetic buildings and sensor data for filter tests: a non-symmetric floor of
/// corridors and rooms, a depth camera rendered with the real ray caster plus noise, noisy VO.
#include <memory>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_builder.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/random.hpp"

namespace raymcl::test {

/// A 20 × 12 m floor: a corridor with rooms on both sides, doors, pillars and furniture,
/// deliberately without symmetry. Walls 2.5 m with floor and ceiling.
TriangleMesh corridor_and_rooms();

/// Level camera pose (optical frame) at (x, y, z) looking along yaw (rad, about map Z).
Pose3d level_camera(double x, double y, double z, double yaw);

/// Level body pose (X forward, Z up) at (x, y, z) heading along yaw (rad, about map Z).
Pose3d level_body(double x, double y, double z, double yaw);

/// A straight-ish walk along the corridor of corridor_and_rooms(): n camera (optical frame)
/// poses at 10 Hz, 1 m/s, with a gentle yaw sway.
std::vector<Pose3d> corridor_walk(int n);

/// The same walk as body poses for the default mount (default_T_body_cam), at `rate_hz`.
std::vector<Pose3d> corridor_body_walk(int n, double rate_hz = 10.0);

/// Renders what a depth camera of `intrinsics` sees from T_map_cam: uint16 mm with Gaussian
/// noise in inverse depth (σ = inverse_depth_sigma, 1/m) and a fraction of random holes.
std::vector<std::uint16_t> render_depth_mm(const Map& map, const Intrinsics& intrinsics,
                                           const Pose3d& T_map_cam, double inverse_depth_sigma,
                                           double hole_fraction, RandomStream& rng);

/// T_prev_curr between two poses with Gaussian noise (σ metres, radians) in the current frame.
Pose3d noisy_delta(const Pose3d& T_map_prev, const Pose3d& T_map_curr, double sigma_trans,
                   double sigma_rot, RandomStream& rng);

}  // namespace raymcl::test
