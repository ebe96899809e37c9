#include "surface_normals.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace raymcl::vo {

cv::Mat surface_normals(const cv::Mat& depth_m, const Intrinsics& K, const NormalParams& p) {
  const int rows = depth_m.rows, cols = depth_m.cols;
  cv::Mat X(rows, cols, CV_32FC1), Y(rows, cols, CV_32FC1), Z(rows, cols, CV_32FC1),
      W(rows, cols, CV_32FC1);
  for (int v = 0; v < rows; ++v) {
    const float* d = depth_m.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const float z = d[u];
      const bool ok = z > p.min_depth_m && z < p.max_depth_m;  // false for NaN
      X.at<float>(v, u) = ok ? static_cast<float>((u - K.cx) / K.fx * z) : 0.f;
      Y.at<float>(v, u) = ok ? static_cast<float>((v - K.cy) / K.fy * z) : 0.f;
      Z.at<float>(v, u) = ok ? z : 0.f;
      W.at<float>(v, u) = ok ? 1.f : 0.f;
    }
  }
  const int r = p.radius < 1 ? 1 : p.radius;
  const cv::Size window(2 * r + 1, 2 * r + 1);
  for (cv::Mat* m : {&X, &Y, &Z, &W})
    cv::boxFilter(*m, *m, -1, window, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float min_weight = static_cast<float>(p.min_support * window.area());
  cv::Mat normals(rows, cols, CV_32FC3, cv::Scalar(nan, nan, nan));
  const auto mean = [&](int u, int v, cv::Vec3d& out) {
    const float w = W.at<float>(v, u);
    if (w < min_weight) return false;
    out = cv::Vec3d(X.at<float>(v, u), Y.at<float>(v, u), Z.at<float>(v, u)) / w;
    return true;
  };
  for (int v = r; v < rows - r; ++v) {
    for (int u = r; u < cols - r; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (!(z > p.min_depth_m && z < p.max_depth_m)) continue;
      cv::Vec3d c, left, right, up, down;
      if (!mean(u, v, c) || !mean(u - r, v, left) || !mean(u + r, v, right) ||
          !mean(u, v - r, up) || !mean(u, v + r, down))
        continue;
      const double limit = p.max_step * c[2] + 0.02;
      if (std::abs(left[2] - c[2]) > limit || std::abs(right[2] - c[2]) > limit ||
          std::abs(up[2] - c[2]) > limit || std::abs(down[2] - c[2]) > limit)
        continue;
      cv::Vec3d n = (right - left).cross(down - up);
      const double norm = cv::norm(n);
      if (!(norm > 0.0)) continue;
      n /= norm;
      if (n.dot(c) > 0.0) n = -n;
      normals.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    }
  }
  return normals;
}

}  // namespace raymcl::vo
