#include "raymcl/estimate.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace raymcl {
namespace {

/// Σ w after checking the weights are finite, non-negative and not all zero.
double checked_weight_sum(const std::vector<double>& weights, std::size_t expected_size,
                          const char* who) {
  if (weights.size() != expected_size || weights.empty()) {
    throw std::invalid_argument(std::string(who) + ": need as many weights as items, non-empty");
  }
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) {
      throw std::invalid_argument(std::string(who) + ": weights must be finite and >= 0");
    }
    sum += w;
  }
  if (!(sum > 0.0)) throw std::invalid_argument(std::string(who) + ": weights sum to 0");
  return sum;
}

/// Rotation vector φ of R (R = exp([φ]×)), |φ| ≤ π, via the unit quaternion: robust near 0 and π.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec();  // sin(θ/2) ≈ θ/2
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

// Cluster grid keys: x, y in 27-bit two's-complement fields, yaw in the low 10 bits.
constexpr int kYawBits = 10;
constexpr int kXyBits = 27;
constexpr std::uint64_t kXyMask = (std::uint64_t{1} << kXyBits) - 1;

std::uint64_t pack_cell(std::int64_t ix, std::int64_t iy, std::int64_t iyaw) {
  return ((static_cast<std::uint64_t>(ix) & kXyMask) << (kYawBits + kXyBits)) |
         ((static_cast<std::uint64_t>(iy) & kXyMask) << kYawBits) | static_cast<std::uint64_t>(iyaw);
}

std::int64_t cell_index(double v, double cell) {
  return static_cast<std::int64_t>(std::clamp(std::floor(v / cell), -0x1p40, 0x1p40));
}

}  // namespace

Eigen::Quaterniond average_quaternions(const std::vector<Eigen::Quaterniond>& quaternions,
                                       const std::vector<double>& weights) {
  checked_weight_sum(weights, quaternions.size(), "average_quaternions");
  // Markley, Cheng, Crassidis, Oshman 2007: the average maximises Σ w (qᵀq̄)², i.e. it is the
  // eigenvector of the largest eigenvalue of M = Σ w q qᵀ; q and −q contribute alike.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < quaternions.size(); ++i) {
    const double norm = quaternions[i].norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      throw std::invalid_argument("average_quaternions: zero or non-finite quaternion");
    }
    const Eigen::Vector4d q = quaternions[i].coeffs() / norm;  // (x, y, z, w)
    M.noalias() += weights[i] * (q * q.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(M);
  Eigen::Vector4d q = solver.eigenvectors().col(3);  // eigenvalues ascend
  if (q(3) < 0.0) q = -q;                            // canonical sign: w ≥ 0
  Eigen::Quaterniond mean;
  mean.coeffs() = q.normalized();
  return mean;
}

PoseEstimate weighted_mean(const std::vector<Pose3d>& poses, const std::vector<double>& weights) {
  const double total = checked_weight_sum(weights, poses.size(), "weighted_mean");
  const std::size_t n = poses.size();

  Eigen::Vector3d mean_position = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations(n);
  for (std::size_t i = 0; i < n; ++i) {
    mean_position += weights[i] * poses[i].translation();
    rotations[i] = Eigen::Quaterniond(poses[i].linear());
  }
  mean_position /= total;
  const Eigen::Matrix3d R_mean = average_quaternions(rotations, weights).toRotationMatrix();

  // Tangent-space spread at the mean: δ = (p − p̄, log(R R̄ᵀ)), the rotation part a map-frame
  // rotation vector (small-angle roll, pitch, yaw about map x, y, z).
  Matrix6d covariance = Matrix6d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (weights[i] == 0.0) continue;
    Vector6d delta;
    delta.head<3>() = poses[i].translation() - mean_position;
    delta.tail<3>() = rotation_log(poses[i].linear() * R_mean.transpose());
    covariance.noalias() += weights[i] * (delta * delta.transpose());
  }

  PoseEstimate estimate;
  estimate.T_map_cam = Pose3d::Identity();
  estimate.T_map_cam.linear() = R_mean;
  estimate.T_map_cam.translation() = mean_position;
  estimate.covariance = covariance / total;
  estimate.weight = total;
  return estimate;
}

int cluster_particles(const std::vector<Pose3d>& poses, const ClusterParams& params,
                      std::vector<int>& cluster_of) {
  if (!(params.cell_xy > 0.0) || !std::isfinite(params.cell_xy)) {
    throw std::invalid_argument("cluster_particles: cell_xy must be finite and > 0");
  }
  if (!(params.cell_yaw_deg >= 360.0 / 1024.0 && params.cell_yaw_deg <= 360.0)) {
    throw std::invalid_argument("cluster_particles: cell_yaw_deg must be in [360/1024, 360]");
  }
  const std::int64_t yaw_cells = static_cast<std::int64_t>(std::ceil(360.0 / params.cell_yaw_deg));

  // Cell coordinates of every particle, and a dense id per occupied cell.
  struct Cell {
    std::int64_t ix, iy, iyaw;
  };
  std::vector<Cell> cells;
  std::vector<int> cell_of(poses.size());
  std::unordered_map<std::uint64_t, int> cell_id;
  cell_id.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d p = poses[i].translation();
    if (!p.allFinite()) throw std::invalid_argument("cluster_particles: non-finite pose");
    double yaw_deg = camera_yaw(poses[i]) * (180.0 / M_PI);
    if (yaw_deg < 0.0) yaw_deg += 360.0;
    if (yaw_deg >= 360.0) yaw_deg -= 360.0;
    const Cell c{cell_index(p.x(), params.cell_xy), cell_index(p.y(), params.cell_xy),
                 std::min<std::int64_t>(static_cast<std::int64_t>(yaw_deg / params.cell_yaw_deg),
                                        yaw_cells - 1)};
    const auto [it, inserted] = cell_id.try_emplace(pack_cell(c.ix, c.iy, c.iyaw),
                                                    static_cast<int>(cells.size()));
    if (inserted) cells.push_back(c);
    cell_of[i] = it->second;
  }

  // Connected components by breadth-first search, seeded in particle order so that the
  // cluster numbers depend on the poses only (never on hash-table iteration order).
  std::vector<int> cluster_of_cell(cells.size(), -1);
  std::vector<int> queue;
  int clusters = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const int seed = cell_of[i];
    if (cluster_of_cell[seed] >= 0) continue;
    const int label = clusters++;
    cluster_of_cell[seed] = label;
    queue.assign(1, seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cell c = cells[queue[head]];
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dyaw = -1; dyaw <= 1; ++dyaw) {
            const std::int64_t iyaw = (c.iyaw + dyaw + yaw_cells) % yaw_cells;  // yaw wraps
            const auto it = cell_id.find(pack_cell(c.ix + dx, c.iy + dy, iyaw));
            if (it == cell_id.end() || cluster_of_cell[it->second] >= 0) continue;
            cluster_of_cell[it->second] = label;
            queue.push_back(it->second);
          }
        }
      }
    }
  }

  cluster_of.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) cluster_of[i] = cluster_of_cell[cell_of[i]];
  return clusters;
}

PoseEstimate heaviest_cluster_estimate(const std::vector<Pose3d>& poses,
                                       const std::vector<double>& weights,
                                       const ClusterParams& params, double* mass,
                                       int* cluster_count) {
  const double total = checked_weight_sum(weights, poses.size(), "heaviest_cluster_estimate");
  std::vector<int> cluster_of;
  const int clusters = cluster_particles(poses, params, cluster_of);

  std::vector<double> cluster_weight(static_cast<std::size_t>(clusters), 0.0);
  for (std::size_t i = 0; i < poses.size(); ++i) cluster_weight[cluster_of[i]] += weights[i];
  const int heaviest = static_cast<int>(
      std::max_element(cluster_weight.begin(), cluster_weight.end()) - cluster_weight.begin());

  if (mass != nullptr) *mass = cluster_weight[heaviest] / total;
  if (cluster_count != nullptr) *cluster_count = clusters;
  if (clusters == 1) return weighted_mean(poses, weights);

  std::vector<Pose3d> members;
  std::vector<double> member_weights;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (cluster_of[i] != heaviest) continue;
    members.push_back(poses[i]);
    member_weights.push_back(weights[i]);
  }
  return weighted_mean(members, member_weights);
}

}  // namespace raymcl
