#include "synthetic_scene.hpp"

#include <cmath>

#include "raymcl/ray_caster.hpp"

namespace raymcl::test {

TriangleMesh corridor_and_rooms() {
  // 0.1 m cells; 200 × 120 cells = 20 × 12 m.
  OccupancyGrid grid = OccupancyGrid::filled(200, 120, 0.1, OccupancyGrid::kFree);
  const auto wall = [&](int x0, int y0, int x1, int y1) {
    grid.fill(x0, y0, x1, y1, OccupancyGrid::kOccupied);
  };
  const auto door = [&](int x0, int y0, int x1, int y1) {
    grid.fill(x0, y0, x1, y1, OccupancyGrid::kFree);
  };
  // Outer walls.
  wall(0, 0, 200, 2);
  wall(0, 118, 200, 120);
  wall(0, 0, 2, 120);
  wall(198, 0, 200, 120);
  // Corridor y ∈ [5, 7] m between two long walls.
  wall(0, 49, 200, 51);
  wall(0, 69, 200, 71);
  // Rooms below (y < 5): partitions at irregular x.
  wall(45, 0, 47, 50);
  wall(110, 0, 112, 50);
  wall(150, 0, 152, 50);
  // Rooms above (y > 7).
  wall(70, 70, 72, 120);
  wall(135, 70, 137, 120);
  // Doors (0.9 m) into rooms, at irregular places.
  door(20, 49, 29, 51);
  door(80, 49, 89, 51);
  door(125, 49, 134, 51);
  door(170, 49, 179, 51);
  door(40, 69, 49, 71);
  door(100, 69, 109, 71);
  door(160, 69, 169, 71);
  // Pillars and an alcove in the corridor make it non-repetitive.
  wall(60, 55, 63, 58);
  wall(140, 62, 143, 65);
  wall(95, 51, 102, 54);
  TriangleMesh mesh = extrude_occupancy_grid(grid, ExtrudeOptions{});
  // Furniture.
  add_box(mesh, Eigen::AlignedBox3f(Eigen::Vector3f(3, 1, 0), Eigen::Vector3f(4.6, 1.8, 0.75)));
  add_box(mesh, Eigen::AlignedBox3f(Eigen::Vector3f(12, 9, 0), Eigen::Vector3f(13, 11, 1.8)));
  add_box(mesh, Eigen::AlignedBox3f(Eigen::Vector3f(16, 2, 0), Eigen::Vector3f(18, 3, 0.9)));
  add_box(mesh, Eigen::AlignedBox3f(Eigen::Vector3f(8, 10.5, 0), Eigen::Vector3f(9.5, 11.6, 1.2)));
  return mesh;
}

Pose3d level_camera(double x, double y, double z, double yaw) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(0.0, 0.0, yaw) * R_body_optical();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Pose3d level_body(double x, double y, double z, double yaw) {
  Pose3d T = Pose3d::Identity();
  T.linear() = rpy_to_rotation(0.0, 0.0, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

std::vector<Pose3d> corridor_body_walk(int n, double rate_hz) {
  std::vector<Pose3d> poses;
  for (int k = 0; k < n; ++k) {
    const double t = k / rate_hz;
    const double x = 2.0 + 1.0 * t;
    const double y = 6.0 + 0.3 * std::sin(0.4 * t);
    const double yaw = 0.25 * std::sin(0.5 * t);
    poses.push_back(level_body(x, y, 1.4 + 0.03 * std::sin(1.3 * t), yaw));
  }
  return poses;
}

std::vector<Pose3d> corridor_walk(int n) {
  std::vector<Pose3d> poses = corridor_body_walk(n);
  for (Pose3d& T : poses) T = T * default_T_body_cam();
  return poses;
}

std::vector<std::uint16_t> render_depth_mm(const Map& map, const Intrinsics& intrinsics,
                                           const Pose3d& T_map_cam, double inverse_depth_sigma,
                                           double hole_fraction, RandomStream& rng) {
  std::vector<Eigen::Vector3f> rays;
  rays.reserve(static_cast<std::size_t>(intrinsics.width) * intrinsics.height);
  for (int v = 0; v < intrinsics.height; ++v)
    for (int u = 0; u < intrinsics.width; ++u) rays.push_back(intrinsics.ray(u, v));
  RayCaster caster(map, rays, RayCasterOptions{20.0f, 0.0f, 0});
  std::vector<float> depth(rays.size());
  caster.render(T_map_cam, depth.data());
  std::vector<std::uint16_t> depth_mm(rays.size(), 0);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (!std::isfinite(depth[i])) continue;
    if (rng.uniform() < hole_fraction) continue;
    const double inverse_depth = 1.0 / depth[i] + rng.normal(0.0, inverse_depth_sigma);
    if (inverse_depth <= 0.0) continue;
    const double mm = std::round(1000.0 / inverse_depth);
    if (mm >= 1.0 && mm < 65535.0) depth_mm[i] = static_cast<std::uint16_t>(mm);
  }
  return depth_mm;
}

Pose3d noisy_delta(const Pose3d& T_map_prev, const Pose3d& T_map_curr, double sigma_trans,
                   double sigma_rot, RandomStream& rng) {
  Vector6d noise;
  for (int i = 0; i < 3; ++i) noise[i] = rng.normal(0.0, sigma_trans);
  for (int i = 3; i < 6; ++i) noise[i] = rng.normal(0.0, sigma_rot);
  return T_map_prev.inverse() * T_map_curr * exp_twist(noise);
}

}  // namespace raymcl::test
