#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace raymcl::view {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(30, 30, 30);

/// The turbo colour map as a 256-entry lookup table (OpenCV's COLORMAP_TURBO).
const cv::Mat& turbo_lut() {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(i) = static_cast<std::uint8_t>(i);
    cv::Mat colored;
    cv::applyColorMap(ramp, colored, cv::COLORMAP_TURBO);
    return colored;
  }();
  return lut;
}

}  // namespace

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& color, int thickness, double align_x, double align_y) {
  const cv::Size size = text_size(text, scale, thickness);
  at.x -= static_cast<int>(align_x * size.width);
  at.y += static_cast<int>(align_y * size.height);
  cv::putText(image, text, at, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

cv::Rect draw_legend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point corner,
                     double scale, bool right_aligned) {
  if (entries.empty()) return {};
  const double font = 0.5 * scale;
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  int width = 0;
  for (const LegendEntry& e : entries)
    width = std::max(width, text_size(e.label, font, thin).width);
  const int row = static_cast<int>(22 * scale), swatch = static_cast<int>(28 * scale),
            pad = static_cast<int>(8 * scale);
  const cv::Size size(pad * 3 + swatch + width, pad + row * static_cast<int>(entries.size()));
  const cv::Rect box(right_aligned ? corner.x - size.width : corner.x, corner.y, size.width,
                     size.height);
  cv::Mat roi = image(box & cv::Rect(0, 0, image.cols, image.rows));
  cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
  cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);
  cv::rectangle(image, box, cv::Scalar(150, 150, 150), 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int y = box.y + pad + row * static_cast<int>(i) + row / 2;
    const int x0 = box.x + pad, x1 = x0 + swatch;
    switch (e.swatch) {
      case Swatch::kLine:
        cv::line(image, {x0, y}, {x1, y}, e.color, std::max(2, static_cast<int>(3 * scale)),
                 cv::LINE_AA);
        break;
      case Swatch::kDot:
        for (int k = 0; k < 4; ++k)
          cv::circle(image, {x0 + swatch * (2 * k + 1) / 8, y + ((k % 2) ? -3 : 3) * thin},
                     std::max(2, thin + 1), e.color, cv::FILLED, cv::LINE_AA);
        break;
      case Swatch::kBox:
        cv::rectangle(image, cv::Rect(x0, y - row / 3, swatch, 2 * row / 3), e.color, cv::FILLED);
        cv::rectangle(image, cv::Rect(x0, y - row / 3, swatch, 2 * row / 3),
                      cv::Scalar(120, 120, 120), 1);
        break;
    }
    put_text(image, e.label, {x1 + pad, y}, font, kInk, thin, 0.0, 0.5);
  }
  return box;
}

cv::Vec3b DepthColors::color(float depth_m) const {
  if (!std::isfinite(depth_m) || depth_m < d_min || depth_m > d_max)
    return cv::Vec3b(static_cast<std::uint8_t>(none[0]), static_cast<std::uint8_t>(none[1]),
                     static_cast<std::uint8_t>(none[2]));
  const double t = (depth_m - d_min) / (d_max - d_min);
  const int index =
      255 - std::clamp(static_cast<int>(std::lround(t * 255.0)), 0, 255);  // near = red
  return turbo_lut().at<cv::Vec3b>(index);
}

cv::Mat DepthColors::image(const float* depth_m, int width, int height) const {
  cv::Mat out(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      out.at<cv::Vec3b>(v, u) = color(depth_m[static_cast<std::size_t>(v) * width + u]);
  return out;
}

void draw_color_bar(cv::Mat& image, const cv::Rect& area, const DepthColors& colors, double scale) {
  const double font = 0.45 * scale;
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  const int bar_w = std::max(8, area.width / 4);
  const int label_h = text_size("0", font, thin).height;
  const int swatch_h = 2 * label_h + 6;
  const int top = area.y + 2 * label_h + 8, bottom = area.y + area.height - swatch_h - 3 * label_h;
  if (bottom <= top) return;
  put_text(image, "depth (m)", {area.x + area.width / 2, area.y + label_h + 2}, font, kInk, thin,
           0.5);
  for (int y = top; y <= bottom; ++y) {
    const double d =
        colors.d_min + (colors.d_max - colors.d_min) * (y - top) / std::max(1, bottom - top);
    const cv::Vec3b c = colors.color(static_cast<float>(d));
    cv::line(image, {area.x, y}, {area.x + bar_w, y}, cv::Scalar(c[0], c[1], c[2]), 1);
  }
  cv::rectangle(image, cv::Rect(area.x, top, bar_w, bottom - top + 1), cv::Scalar(100, 100, 100),
                1);
  // Ticks every 0.5, 1 or 2 m, whichever gives about six.
  const double span = colors.d_max - colors.d_min;
  const double step = span <= 3 ? 0.5 : span <= 8 ? 1.0 : span <= 16 ? 2.0 : 5.0;
  for (double d = std::ceil(colors.d_min / step) * step; d <= colors.d_max + 1e-9; d += step) {
    const int y = top + static_cast<int>(std::lround((d - colors.d_min) / span * (bottom - top)));
    cv::line(image, {area.x + bar_w, y}, {area.x + bar_w + 4 * thin, y}, kInk, thin);
    char text[32];
    std::snprintf(text, sizeof text, step < 1 ? "%.1f" : "%.0f", d);
    put_text(image, text, {area.x + bar_w + 6 * thin, y}, font, kInk, thin, 0.0, 0.5);
  }
  const cv::Rect none(area.x, bottom + label_h + 4, bar_w, swatch_h);
  cv::rectangle(image, none, colors.none, cv::FILLED);
  cv::rectangle(image, none, cv::Scalar(100, 100, 100), 1);
  put_text(image, "no", {area.x + bar_w + 6 * thin, none.y + none.height / 2 - 2}, font, kInk, thin,
           0.0, 0.0);
  put_text(image, "return", {area.x + bar_w + 6 * thin, none.y + none.height / 2 + label_h + 2},
           font, kInk, thin);
}

}  // namespace raymcl::view
