#pragma once
/// \file trajectory_metrics.hpp
/// Accuracy of an estimated trajectory against ground truth, as in Fallon et al.'s Monte Carlo
/// evaluation (§1.4, fig. 1.5): median and RMS position error, median rotation error, the share
/// of estimates whose published covariance covers the true position ("within 3σ"), whether the
/// run got lost, and the filter's time per frame (fig. 1.6). I/O-free; raymcl-eval prints it.
///
/// "Within 3σ", precisely: the 3-D position error e = p_true − p_est and the position block P
/// (x, y, z rows/columns) of the estimate's 6×6 covariance give the squared Mahalanobis distance
/// d² = eᵀ P⁻¹ e. An estimate is within kσ when d² ≤ χ²₃⁻¹(erf(k/√2)): the ellipsoid holding the
/// same probability, 99.73 %, as ±3σ in one dimension (threshold 14.16 for k = 3). So a correct
/// covariance scores ≈ 99.7 % on Gaussian errors and an overconfident one scores low. The seed
/// counts "within 3σ of the true location", i.e. position; rotation is reported separately (its
/// error is the angle of R_true·R_estᵀ). A singular P (all particles on one pose) is regularised
/// by MetricsOptions::min_variance_m2 so that d² stays finite.
#include <cstdint>
#include <vector>

#include "raymcl/pose.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::service {

/// One published estimate (the fields of raymcl.estimate_t the metrics need).
struct StampedEstimate {
  std::int64_t utime = 0;                  ///< Frame time (µs).
  Pose3d T_map_cam = Pose3d::Identity();   ///< Estimated camera optical-frame pose.
  Matrix6d covariance = Matrix6d::Zero();  ///< (x, y, z, roll, pitch, yaw): position in the map
                                           ///< frame (m²), rotation as map-frame rotation vector.
  double step_ms = 0.0;                    ///< Filter step time for this frame (ms).
};

struct MetricsOptions {
  std::int64_t max_gap_us = 200'000;  ///< Ground truth is interpolated between samples at most
                                      ///< 2× this apart, and extrapolated by at most this.
  double sigma_bound = 3.0;           ///< k of "within kσ" (see the file comment).
  double lost_error_m = 1.0;          ///< Position error above which an estimate is "off".
  double lost_duration_s = 5.0;       ///< A run is lost when it stays off for longer than this.
  double min_variance_m2 = 1e-12;     ///< Added to P's diagonal so a collapsed cloud stays finite.
};

/// The error of one estimate against the interpolated ground truth.
struct FrameError {
  std::int64_t utime = 0;
  double translation_m = 0.0;  ///< |p_true − p_est|.
  double rotation_deg = 0.0;   ///< Angle of R_true·R_estᵀ.
  double mahalanobis2 = 0.0;   ///< eᵀ P⁻¹ e over the position block.
  bool within_bound = false;   ///< mahalanobis2 ≤ the χ² threshold of sigma_bound.
};

struct RunMetrics {
  int estimates = 0;  ///< Estimates given.
  int matched = 0;    ///< Estimates with ground truth at their time (the rest are ignored).
  double median_error_m = 0.0;  ///< Median position error (NaN when nothing matched).
  double rms_error_m = 0.0;     ///< Root mean square position error (NaN when nothing matched).
  double median_rot_deg = 0.0;  ///< Median rotation error (NaN when nothing matched).
  double within_3sigma = 0.0;   ///< Share (0–1) of matched estimates within sigma_bound·σ.
  bool lost = false;            ///< Off by more than lost_error_m for over lost_duration_s, or
                                ///< nothing matched.
  double longest_off_s = 0.0;   ///< Longest such stretch (s): first to last off estimate.
  double ms_per_frame = 0.0;    ///< Mean step_ms over all estimates (0 when none).
};

/// χ² quantile with `dof` degrees of freedom (1, 2 or 3) at the probability mass of ±k σ in one
/// dimension, erf(k/√2). E.g. dof 3, k 3 → 14.16. Throws std::invalid_argument for other dof.
double sigma_bound_chi2(int dof, double k);

/// Squared Mahalanobis distance of a 3-vector under a symmetric covariance, with `min_variance`
/// added to the diagonal; +infinity when the (regularised) matrix is still not positive definite.
double mahalanobis_squared(const Eigen::Vector3d& error, const Eigen::Matrix3d& covariance,
                           double min_variance);

/// Errors of every estimate that has ground truth (interpolate_pose with max_gap_us), in order.
/// Precondition: truth sorted by time.
std::vector<FrameError> frame_errors(const std::vector<StampedEstimate>& estimates,
                                     const std::vector<StampedPose>& truth,
                                     const MetricsOptions& options = {});

/// Longest stretch (seconds, last minus first utime) of consecutive errors above threshold_m.
double longest_stretch_above(const std::vector<FrameError>& errors, double threshold_m);

/// All metrics of one run.
RunMetrics evaluate_run(const std::vector<StampedEstimate>& estimates,
                        const std::vector<StampedPose>& truth, const MetricsOptions& options = {});

/// Median of values (mean of the two middle ones for an even count); NaN when empty.
double median_of(std::vector<double> values);

}  // namespace raymcl::service
