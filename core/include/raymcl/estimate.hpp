#pragma once
/// \file estimate.hpp
/// Pose estimate of a weighted particle cloud: mean, 6×6 covariance, heaviest cluster.
#include <vector>

#include "raymcl/pose.hpp"

namespace raymcl {

/// Weighted quaternion average: the eigenvector of the largest eigenvalue of Σ w q qᵀ
/// (Markley et al. 2007); sign-invariant. Precondition: same sizes, weights ≥ 0, sum > 0
/// (std::invalid_argument). Inputs need not be unit; the result is unit with w ≥ 0.
Eigen::Quaterniond average_quaternions(const std::vector<Eigen::Quaterniond>& quaternions,
                                       const std::vector<double>& weights);

struct PoseEstimate {
  Pose3d T_map_body = Pose3d::Identity();  ///< Mean body pose.
  Matrix6d covariance = Matrix6d::Zero();  ///< Over (x, y, z, roll, pitch, yaw) of the tangent
                                           ///< space at the mean: position in the map frame,
                                           ///< rotation as map-frame rotation vector (rad²).
  double weight = 0.0;                     ///< Total weight of the particles it summarises.
};

/// The estimate of a frame rigidly attached to the estimated one: mean T_map_body · T_body_x and
/// the covariance carried over to first order. With δ = (δp, δr) in the map frame (as
/// PoseEstimate's), the attached frame's position moves by δp − [R̄ t]× δr (t its offset), its
/// rotation by δr, so Σ_x = J Σ Jᵀ with J = [I, −[R̄ t]×; 0, I] (docs/frames.md).
PoseEstimate attached_estimate(const PoseEstimate& body, const Pose3d& T_body_x);

/// Weighted mean (positions arithmetic, rotations by quaternion averaging) and covariance
/// Σ w (δ)(δ)ᵀ / Σ w with δ = (p − p̄, log(R R̄ᵀ)). Precondition: non-empty, Σ w > 0.
PoseEstimate weighted_mean(const std::vector<Pose3d>& poses, const std::vector<double>& weights);

struct ClusterParams {
  double cell_xy = 0.5;        ///< Cluster grid cell (m) in x, y.
  double cell_yaw_deg = 30.0;  ///< Cluster grid cell (deg) in yaw.
};

/// Clusters particles by connected occupied cells of an (x, y, yaw) grid (yaw wraps); returns
/// the cluster index of each particle and the number of clusters. Cells are floor(x/cell_xy),
/// floor(y/cell_xy), floor(body_heading in [0, 360°) / cell_yaw_deg); two occupied cells are
/// connected when they touch (26-neighbourhood, yaw modulo the number of yaw cells). Clusters
/// are numbered 0, 1, … in the order of their first particle, so the numbering is deterministic.
/// Preconditions (std::invalid_argument): cell_xy > 0, 360/1024 ≤ cell_yaw_deg ≤ 360, finite
/// positions.
int cluster_particles(const std::vector<Pose3d>& poses, const ClusterParams& params,
                      std::vector<int>& cluster_of);

/// The estimate of docs/filter.md: mean and covariance of the heaviest cluster (the whole cloud
/// when it is one cluster). Also returns that cluster's share of the total weight via `mass`. Ties
/// go to the lower cluster number. Preconditions as weighted_mean.
PoseEstimate heaviest_cluster_estimate(const std::vector<Pose3d>& poses,
                                       const std::vector<double>& weights,
                                       const ClusterParams& params, double* mass = nullptr,
                                       int* cluster_count = nullptr);

}  // namespace raymcl
