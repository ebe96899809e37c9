#include "raymcl/estimate.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "raymcl/parallel.hpp"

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
         ((static_cast<std::uint64_t>(iy) & kXyMask) << kYawBits) |
         static_cast<std::uint64_t>(iyaw);
}

/// Particles per parallel task in the estimate's per-particle conversions.
constexpr std::size_t kEstimateGrain = 1024;

/// A cluster grid cell.
struct Cell {
  std::int64_t ix, iy, iyaw;
};

/// Open-addressing hash map from packed cell keys to dense ids, sized for `capacity` keys
/// (linear probing, load ≤ 1/2, Fibonacci hashing).
class CellTable {
 public:
  explicit CellTable(std::size_t capacity) {
    std::size_t size = 16;
    while (size < 2 * capacity) size *= 2;
    mask_ = size - 1;
    keys_.resize(size);
    ids_.assign(size, -1);
  }
  /// The id of `key`, inserting it with `id` if absent.
  int insert(std::uint64_t key, int id) {
    for (std::size_t slot = home(key);; slot = (slot + 1) & mask_) {
      if (ids_[slot] < 0) {
        keys_[slot] = key;
        ids_[slot] = id;
        return id;
      }
      if (keys_[slot] == key) return ids_[slot];
    }
  }
  /// The id of `key`, or -1.
  int find(std::uint64_t key) const {
    for (std::size_t slot = home(key);; slot = (slot + 1) & mask_) {
      if (ids_[slot] < 0) return -1;
      if (keys_[slot] == key) return ids_[slot];
    }
  }

 private:
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  std::size_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<int> ids_;
};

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

  // The per-particle conversions run in parallel; every sum stays a sequential loop in index
  // order, so the result is the same bits for any thread count.
  Eigen::Vector3d mean_position = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations(n);
  parallel_for(n, kEstimateGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) rotations[i] = Eigen::Quaterniond(poses[i].linear());
  });
  for (std::size_t i = 0; i < n; ++i) mean_position += weights[i] * poses[i].translation();
  mean_position /= total;
  const Eigen::Matrix3d R_mean = average_quaternions(rotations, weights).toRotationMatrix();

  // Tangent-space spread at the mean: δ = (p − p̄, log(R R̄ᵀ)), the rotation part a map-frame
  // rotation vector (small-angle roll, pitch, yaw about map x, y, z).
  std::vector<Eigen::Vector3d> rotation_deltas(n);
  parallel_for(n, kEstimateGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      if (weights[i] != 0.0)
        rotation_deltas[i] = rotation_log(poses[i].linear() * R_mean.transpose());
  });
  Matrix6d covariance = Matrix6d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (weights[i] == 0.0) continue;
    Vector6d delta;
    delta.head<3>() = poses[i].translation() - mean_position;
    delta.tail<3>() = rotation_deltas[i];
    covariance.noalias() += weights[i] * (delta * delta.transpose());
  }

  PoseEstimate estimate;
  estimate.T_map_body = Pose3d::Identity();
  estimate.T_map_body.linear() = R_mean;
  estimate.T_map_body.translation() = mean_position;
  estimate.covariance = covariance / total;
  estimate.weight = total;
  return estimate;
}

PoseEstimate attached_estimate(const PoseEstimate& body, const Pose3d& T_body_x) {
  PoseEstimate out;
  out.T_map_body = body.T_map_body * T_body_x;
  out.weight = body.weight;
  const Eigen::Vector3d offset = body.T_map_body.linear() * T_body_x.translation();
  Eigen::Matrix3d offset_cross;
  offset_cross << 0, -offset.z(), offset.y(),  //
      offset.z(), 0, -offset.x(),              //
      -offset.y(), offset.x(), 0;
  Matrix6d J = Matrix6d::Identity();
  J.topRightCorner<3, 3>() = -offset_cross;
  out.covariance = J * body.covariance * J.transpose();
  return out;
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

  // Cell coordinates of every particle, and a dense id per occupied cell (first-appearance
  // order) from a flat open-addressing table: no allocation per cell, one probe per lookup.
  const std::size_t n = poses.size();
  for (const Pose3d& pose : poses)
    if (!pose.translation().allFinite())
      throw std::invalid_argument("cluster_particles: non-finite pose");
  std::vector<Cell> cell_of_particle(n);  // in parallel: the headings' atan2 dominates
  parallel_for(n, kEstimateGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d p = poses[i].translation();
      double yaw_deg = body_heading(poses[i]) * (180.0 / M_PI);
      if (yaw_deg < 0.0) yaw_deg += 360.0;
      if (yaw_deg >= 360.0) yaw_deg -= 360.0;
      cell_of_particle[i] = {
          cell_index(p.x(), params.cell_xy), cell_index(p.y(), params.cell_xy),
          std::min<std::int64_t>(static_cast<std::int64_t>(yaw_deg / params.cell_yaw_deg),
                                 yaw_cells - 1)};
    }
  });
  std::vector<Cell> cells;
  std::vector<int> cell_of(n);
  CellTable table(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Cell c = cell_of_particle[i];
    const int id = table.insert(pack_cell(c.ix, c.iy, c.iyaw), static_cast<int>(cells.size()));
    if (id == static_cast<int>(cells.size())) cells.push_back(c);
    cell_of[i] = id;
  }

  // Connected components by union-find over touching cells. Each touching pair is one cell plus
  // one of the 13 "forward" offsets from the other (the other 13 are their negatives), so only
  // those are probed. The components, hence the labels, do not depend on the union order.
  std::vector<int> parent(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) parent[c] = static_cast<int>(c);
  const auto find = [&parent](int c) {
    while (parent[c] != c) {
      parent[c] = parent[parent[c]];  // path halving
      c = parent[c];
    }
    return c;
  };
  for (std::size_t id = 0; id < cells.size(); ++id) {
    const Cell c = cells[id];
    for (int dx = 0; dx <= 1; ++dx) {
      for (int dy = -dx; dy <= 1; ++dy) {
        for (int dyaw = (dx == 0 && dy == 0) ? 1 : -1; dyaw <= 1; ++dyaw) {
          const std::int64_t iyaw = (c.iyaw + dyaw + yaw_cells) % yaw_cells;  // yaw wraps
          const int other = table.find(pack_cell(c.ix + dx, c.iy + dy, iyaw));
          if (other < 0) continue;
          const int a = find(static_cast<int>(id)), b = find(other);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }

  // Clusters numbered in the order of their first particle, as documented.
  std::vector<int> label(cells.size(), -1);
  int clusters = 0;
  cluster_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int root = find(cell_of[i]);
    if (label[root] < 0) label[root] = clusters++;
    cluster_of[i] = label[root];
  }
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
