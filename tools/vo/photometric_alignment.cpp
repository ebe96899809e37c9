#include "photometric_alignment.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace raymcl::vo {
namespace {

/// Bilinear sample of a CV_32FC1 image at (u, v), which must be inside [0, cols−1) × [0, rows−1).
inline float bilinear(const cv::Mat& m, double u, double v) {
  const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
  const float fu = static_cast<float>(u - u0), fv = static_cast<float>(v - v0);
  const float* r0 = m.ptr<float>(v0) + u0;
  const float* r1 = m.ptr<float>(v0 + 1) + u0;
  return (1.f - fv) * ((1.f - fu) * r0[0] + fu * r0[1]) + fv * ((1.f - fu) * r1[0] + fu * r1[1]);
}

}  // namespace

GreyImage prepare_grey(const cv::Mat& grey, const PhotometricParams& params) {
  GreyImage out;
  grey.convertTo(out.intensity, CV_32FC1);
  const double sigma = params.blur_sigma_px * grey.cols / 320.0;
  if (sigma > 0.0)
    cv::GaussianBlur(out.intensity, out.intensity, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  // Central differences (Scharr would weigh the diagonal; plain is what the Jacobian assumes).
  cv::Sobel(out.intensity, out.grad_u, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::Sobel(out.intensity, out.grad_v, CV_32F, 0, 1, 1, 0.5, 0, cv::BORDER_REPLICATE);
  return out;
}

AlignmentTerms measure_photometric(const GreyImage& key, const cv::Mat& key_depth_m,
                                   const GreyImage& curr, const cv::Mat& curr_depth_m,
                                   const Intrinsics& K, const Pose3d& T_key_curr,
                                   const AlignmentParams& depth_range,
                                   const PhotometricParams& params) {
  AlignmentTerms q;
  const Eigen::Matrix3d R = T_key_curr.linear();
  const Eigen::Vector3d t = T_key_curr.translation();
  const int step = params.step < 1 ? 1 : params.step;
  const double gate = params.max_residual, min_grad2 = params.min_gradient * params.min_gradient;
  const auto usable = [&](double z) {
    return z > depth_range.min_depth_m && z < depth_range.max_depth_m;
  };
  const int cols = curr_depth_m.cols, rows = curr_depth_m.rows;
  for (int v = step / 2; v < rows; v += step) {
    const float* depth_row = curr_depth_m.ptr<float>(v);
    const float* intensity_row = curr.intensity.ptr<float>(v);
    for (int u = step / 2; u < cols; u += step) {
      const double z = depth_row[u];
      if (!usable(z)) continue;
      ++q.samples;
      const Eigen::Vector3d p((u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z);
      const Eigen::Vector3d x = R * p + t;  // in the keyframe
      if (!(x.z() > 0.0)) continue;
      const double iz = 1.0 / x.z();
      const double pu = K.fx * x.x() * iz + K.cx, pv = K.fy * x.y() * iz + K.cy;
      if (!(pu >= 0.0 && pv >= 0.0 && pu < cols - 1 && pv < rows - 1)) continue;
      const double key_z = key_depth_m.at<float>(static_cast<int>(std::lround(pv)),
                                                 static_cast<int>(std::lround(pu)));
      if (!usable(key_z) || std::abs(key_z - x.z()) > params.max_depth_diff_m)
        continue;  // occluded or a hole
      const double gu = bilinear(key.grad_u, pu, pv), gv = bilinear(key.grad_v, pu, pv);
      if (gu * gu + gv * gv < min_grad2) continue;
      const double r = bilinear(key.intensity, pu, pv) - intensity_row[u];
      if (std::abs(r) > gate) continue;
      // (∂π/∂x)ᵀ∇I, then into the current frame's axes.
      const Eigen::Vector3d g_x(gu * K.fx * iz, gv * K.fy * iz,
                                -(gu * K.fx * x.x() + gv * K.fy * x.y()) * iz * iz);
      const Eigen::Vector3d a = R.transpose() * g_x;
      Vector6d J;
      J << a, p.cross(a);
      q.add(J, r, 1.0, p.z());
    }
  }
  q.finish();
  return q;
}

}  // namespace raymcl::vo
