#include "raymcl/service/trajectory_metrics.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raymcl::service {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Closed-form χ² CDF for 1, 2 and 3 degrees of freedom.
double chi2_cdf(int dof, double x) {
  if (x <= 0.0) return 0.0;
  switch (dof) {
    case 1:
      return std::erf(std::sqrt(x / 2.0));
    case 2:
      return 1.0 - std::exp(-x / 2.0);
    case 3:
      return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / M_PI) * std::exp(-x / 2.0);
    default:
      throw std::invalid_argument("sigma_bound_chi2: dof must be 1, 2 or 3");
  }
}

}  // namespace

double sigma_bound_chi2(int dof, double k) {
  if (dof < 1 || dof > 3) throw std::invalid_argument("sigma_bound_chi2: dof must be 1, 2 or 3");
  if (!(k > 0.0)) throw std::invalid_argument("sigma_bound_chi2: k must be positive");
  const double p = std::erf(k / std::sqrt(2.0));
  // The CDF is monotone: bisect. The quantile lies below k² + 20 for every dof ≤ 3 we allow
  // (k up to ~8, beyond which p rounds to 1 anyway).
  double lo = 0.0, hi = k * k + 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2_cdf(dof, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double mahalanobis_squared(const Eigen::Vector3d& error, const Eigen::Matrix3d& covariance,
                           double min_variance) {
  const Eigen::Matrix3d P =
      0.5 * (covariance + covariance.transpose()) + min_variance * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success || !P.allFinite())
    return std::numeric_limits<double>::infinity();
  const double d2 = error.dot(llt.solve(error));
  return std::isfinite(d2) ? std::max(0.0, d2) : std::numeric_limits<double>::infinity();
}

std::vector<FrameError> frame_errors(const std::vector<StampedEstimate>& estimates,
                                     const std::vector<StampedPose>& truth,
                                     const MetricsOptions& options) {
  const double threshold = sigma_bound_chi2(3, options.sigma_bound);
  std::vector<FrameError> errors;
  errors.reserve(estimates.size());
  for (const StampedEstimate& e : estimates) {
    Pose3d T_true;
    if (!interpolate_pose(truth, e.utime, options.max_gap_us, T_true)) continue;
    FrameError f;
    f.utime = e.utime;
    const Eigen::Vector3d dp = T_true.translation() - e.T_map_cam.translation();
    f.translation_m = dp.norm();
    const Eigen::AngleAxisd dr(T_true.linear() * e.T_map_cam.linear().transpose());
    f.rotation_deg = std::abs(dr.angle()) * 180.0 / M_PI;
    f.mahalanobis2 =
        mahalanobis_squared(dp, e.covariance.topLeftCorner<3, 3>(), options.min_variance_m2);
    f.within_bound = f.mahalanobis2 <= threshold;
    errors.push_back(f);
  }
  return errors;
}

double longest_stretch_above(const std::vector<FrameError>& errors, double threshold_m) {
  double longest = 0.0;
  std::size_t start = 0;
  bool in_stretch = false;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (errors[i].translation_m > threshold_m) {
      if (!in_stretch) start = i;
      in_stretch = true;
      longest = std::max(longest, (errors[i].utime - errors[start].utime) * 1e-6);
    } else {
      in_stretch = false;
    }
  }
  return longest;
}

double median_of(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

RunMetrics evaluate_run(const std::vector<StampedEstimate>& estimates,
                        const std::vector<StampedPose>& truth, const MetricsOptions& options) {
  RunMetrics m;
  m.estimates = static_cast<int>(estimates.size());
  if (!estimates.empty()) {
    double total_ms = 0.0;
    for (const auto& e : estimates) total_ms += e.step_ms;
    m.ms_per_frame = total_ms / static_cast<double>(estimates.size());
  }
  const std::vector<FrameError> errors = frame_errors(estimates, truth, options);
  m.matched = static_cast<int>(errors.size());
  if (errors.empty()) {
    m.median_error_m = m.rms_error_m = m.median_rot_deg = kNaN;
    m.lost = true;
    return m;
  }
  std::vector<double> trans, rot;
  double sum_sq = 0.0;
  int within = 0;
  for (const FrameError& f : errors) {
    trans.push_back(f.translation_m);
    rot.push_back(f.rotation_deg);
    sum_sq += f.translation_m * f.translation_m;
    within += f.within_bound ? 1 : 0;
  }
  m.median_error_m = median_of(trans);
  m.rms_error_m = std::sqrt(sum_sq / static_cast<double>(errors.size()));
  m.median_rot_deg = median_of(rot);
  m.within_3sigma = static_cast<double>(within) / static_cast<double>(errors.size());
  m.longest_off_s = longest_stretch_above(errors, options.lost_error_m);
  m.lost = m.longest_off_s > options.lost_duration_s;
  return m;
}

}  // namespace raymcl::service
