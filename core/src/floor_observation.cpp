#include "raymcl/floor_observation.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "raymcl/random.hpp"

namespace raymcl {

std::optional<FloorObservation> observe_floor(const std::vector<float>& depth_m,
                                              const DecimatedCamera& camera,
                                              const Pose3d& T_body_cam,
                                              const FloorObservationParams& params) {
  // Valid pixels as points in the body frame; the candidates lie below the camera.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> tolerance;   // per point: the depth noise grows with depth²
  std::vector<std::size_t> pixel;  // per point: its index in the image
  int valid = 0;
  const Eigen::Vector3d camera_centre = T_body_cam.translation();
  for (std::size_t i = 0; i < depth_m.size() && i < camera.rays().size(); ++i) {
    const float d = depth_m[i];
    if (!std::isfinite(d) || d <= 0.0f) continue;
    ++valid;
    const Eigen::Vector3d p = T_body_cam * (camera.rays()[i].cast<double>() * d);
    if (p.z() <= camera_centre.z() - params.min_below_m) {
      points.push_back(p);
      pixel.push_back(i);
      tolerance.push_back(params.inlier_m + params.inlier_per_m2 * static_cast<double>(d) * d);
    }
  }
  const int n = static_cast<int>(points.size());
  if (n < std::max(3, params.min_points)) return std::nullopt;
  const double cos_max_tilt = std::cos(params.max_tilt_deg * M_PI / 180.0);

  // RANSAC over point triples drawn from a fixed stream: the same frame gives the same floor.
  RandomStream rng(0x666c6f6f72ULL);
  int best_support = 0;
  Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
  double best_offset = 0.0;
  for (int trial = 0; trial < params.trials; ++trial) {
    const int a = static_cast<int>(rng.uniform() * n), b = static_cast<int>(rng.uniform() * n),
              c = static_cast<int>(rng.uniform() * n);
    if (a == b || b == c || a == c) continue;
    Eigen::Vector3d normal = (points[b] - points[a]).cross(points[c] - points[a]);
    const double length = normal.norm();
    if (!(length > 1e-9)) continue;
    normal /= length;
    if (normal.z() < 0.0) normal = -normal;
    if (normal.z() < cos_max_tilt) continue;
    const double offset = normal.dot(points[a]);  // plane: normal · p = offset
    int support = 0;
    for (int i = 0; i < n; ++i) support += std::abs(normal.dot(points[i]) - offset) <= tolerance[i];
    // Most support wins; on a tie the lower plane (a floor, not a table top).
    if (support > best_support || (support == best_support && offset < best_offset)) {
      best_support = support;
      best_normal = normal;
      best_offset = offset;
    }
  }
  if (best_support < params.min_points || best_support < params.min_support * valid)
    return std::nullopt;

  // Weighted least squares over the inliers (weights 1/tolerance², the depth noise): the plane
  // through their weighted centroid along the smallest principal direction.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double total = 0.0;
  int inliers = 0;
  std::vector<double> weight(points.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    if (std::abs(best_normal.dot(points[i]) - best_offset) > tolerance[i]) continue;
    weight[i] = 1.0 / (tolerance[i] * tolerance[i]);
    centroid += weight[i] * points[i];
    total += weight[i];
    ++inliers;
  }
  centroid /= total;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i)
    if (weight[i] > 0.0)
      scatter += weight[i] * (points[i] - centroid) * (points[i] - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (normal.z() < 0.0) normal = -normal;
  if (normal.z() < cos_max_tilt) normal = best_normal;

  FloorObservation floor;
  floor.support = inliers;
  floor.on_floor.assign(depth_m.size(), 0);
  for (int i = 0; i < n; ++i)
    if (weight[i] > 0.0) floor.on_floor[pixel[i]] = 1;
  // The rotation taking the observed normal (body frame) onto +Z, about the axis between them.
  floor.R_level_body =
      Eigen::Quaterniond::FromTwoVectors(normal, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  floor.camera_height = normal.dot(camera_centre - centroid);
  if (!(floor.camera_height > 0.0)) return std::nullopt;
  return floor;
}

}  // namespace raymcl
