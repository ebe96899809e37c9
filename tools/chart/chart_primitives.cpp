#include "chart_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace raymcl::chart {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string tick_text(double v) {
  char buf[32];
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3)
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else if (a >= 10 || v == std::round(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else if (a >= 1)
    std::snprintf(buf, sizeof buf, "%.1f", v);
  else
    std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& color, int thickness, double align_x, double align_y) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  at.x -= static_cast<int>(align_x * size.width);
  at.y += static_cast<int>(align_y * size.height);
  cv::putText(image, text, at, kFont, scale, color, thickness, cv::LINE_AA);
}

void put_vertical_text(cv::Mat& image, const std::string& text, cv::Point anchor, bool top_anchored,
                       double scale, const cv::Scalar& color, int thickness) {
  // Drawn horizontally into a mask, turned, then painted through the mask: the background
  // (grid lines, bars) stays visible around the letters.
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::Mat mask(size.height + baseline + 2, size.width + 2, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, text, {1, size.height + 1}, kFont, scale, cv::Scalar(255), thickness,
              cv::LINE_AA);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Point origin(anchor.x - mask.cols / 2, top_anchored ? anchor.y : anchor.y - mask.rows);
  const cv::Rect target = cv::Rect(origin, mask.size()) & cv::Rect(0, 0, image.cols, image.rows);
  if (target.empty()) return;
  const cv::Rect source(target.tl() - origin, target.size());
  image(target).setTo(color, mask(source));
}

void dashed_line(cv::Mat& image, cv::Point a, cv::Point b, const cv::Scalar& color, int thickness,
                 int dash) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(length / std::max(1, dash)));
  for (int i = 0; i < n; i += 2) {
    const double s0 = static_cast<double>(i) / n;
    const double s1 = std::min(1.0, static_cast<double>(i + 1) / n);
    cv::line(image, a + (b - a) * s0, a + (b - a) * s1, color, thickness, cv::LINE_AA);
  }
}

}  // namespace raymcl::chart
