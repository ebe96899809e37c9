#include "alignment_quality.hpp"

#include <cmath>

namespace raymcl::vo {
namespace {

struct DepthView {
  const cv::Mat& depth;
  const Intrinsics& K;
  double min_m, max_m;

  bool valid(double z) const { return z > min_m && z < max_m; }  // false for NaN
  /// The point at pixel (u, v), or false.
  bool point(int u, int v, Eigen::Vector3d& p) const {
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return false;
    const double z = depth.at<float>(v, u);
    if (!valid(z)) return false;
    p = Eigen::Vector3d((u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z);
    return true;
  }
};

}  // namespace

void AlignmentTerms::add(const Vector6d& J, double r, double w, double depth_m) {
  JtJ.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
  Jtr += w * r * J;
  sum_r2 += w * r * r;
  sum_r2_unweighted += r * r;
  sum_depth += depth_m;
  ++inliers;
}

void AlignmentTerms::finish() { JtJ = JtJ.selfadjointView<Eigen::Lower>(); }

double AlignmentTerms::rms_m() const {
  return inliers > 0 ? std::sqrt(sum_r2_unweighted / inliers) : 0.0;
}
double AlignmentTerms::variance_m2() const { return inliers > 6 ? sum_r2 / (inliers - 6) : 0.0; }
double AlignmentTerms::mean_depth_m() const { return inliers > 0 ? sum_depth / inliers : 0.0; }

AlignmentTerms measure_alignment(const cv::Mat& prev_depth_m, const cv::Mat& prev_normals,
                                 const cv::Mat& curr_depth_m, const Intrinsics& intrinsics,
                                 const Pose3d& T_prev_curr, const AlignmentParams& params) {
  AlignmentTerms q;
  const DepthView prev{prev_depth_m, intrinsics, params.min_depth_m, params.max_depth_m};
  const DepthView curr{curr_depth_m, intrinsics, params.min_depth_m, params.max_depth_m};
  const Eigen::Matrix3d R = T_prev_curr.linear();
  const Eigen::Vector3d t = T_prev_curr.translation();
  const int step = params.step < 1 ? 1 : params.step;
  const double gate2 = params.max_distance_m * params.max_distance_m;
  for (int v = step / 2; v < curr_depth_m.rows; v += step) {
    for (int u = step / 2; u < curr_depth_m.cols; u += step) {
      Eigen::Vector3d p;
      if (!curr.point(u, v, p)) continue;
      ++q.samples;
      const Eigen::Vector3d x = R * p + t;  // in the previous frame
      if (!(x.z() > 0.0)) continue;
      const int pu = static_cast<int>(std::lround(intrinsics.fx * x.x() / x.z() + intrinsics.cx));
      const int pv = static_cast<int>(std::lround(intrinsics.fy * x.y() / x.z() + intrinsics.cy));
      Eigen::Vector3d target;
      if (!prev.point(pu, pv, target) || (x - target).squaredNorm() > gate2) continue;
      const cv::Vec3f nf = prev_normals.at<cv::Vec3f>(pv, pu);
      if (!std::isfinite(nf[0])) continue;
      const Eigen::Vector3d n(nf[0], nf[1], nf[2]);
      const double r = n.dot(x - target);
      const Eigen::Vector3d m = R.transpose() * n;
      Vector6d J;
      J << m, p.cross(m);
      const double w =
          params.weight_exponent > 0.0 ? std::pow(p.z(), -params.weight_exponent) : 1.0;
      q.add(J, r, w, p.z());
    }
  }
  q.finish();
  return q;
}

}  // namespace raymcl::vo
