#pragma once
/// \file canvas.hpp
/// Drawing helpers shared by raymcl-view's pictures: text, a legend box, a depth colour map with
/// its colour bar, and PNG output.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace raymcl::view {

/// Text with its anchor at fractions of its size: align_x 0 left, 0.5 centre, 1 right;
/// align_y 0 baseline at `at`, 0.5 vertically centred, 1 top at `at`.
void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& color, int thickness = 1, double align_x = 0.0,
              double align_y = 0.0);

/// Size of text drawn by put_text.
cv::Size text_size(const std::string& text, double scale, int thickness = 1);

enum class Swatch {
  kLine,  ///< A horizontal line.
  kDot,   ///< A few dots.
  kBox,   ///< A filled box with an outline.
};

struct LegendEntry {
  Swatch swatch = Swatch::kLine;
  cv::Scalar color{0, 0, 0};
  std::string label;
};

/// Draws a legend box with its top-right (right_aligned) or top-left corner at `corner`.
/// Returns the box.
cv::Rect draw_legend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point corner,
                     double scale, bool right_aligned = true);

/// Maps depth (m) to a colour (turbo: near red … far blue, reversed so near looks hot);
/// non-finite or out-of-range depths (no return) get `none`.
struct DepthColors {
  double d_min = 0.5;           ///< Metres at the red end.
  double d_max = 8.0;           ///< Metres at the blue end.
  cv::Scalar none{48, 48, 48};  ///< No return / no hit.
  cv::Vec3b color(float depth_m) const;
  /// Colour-mapped image of a row-major width × height depth buffer.
  cv::Mat image(const float* depth_m, int width, int height) const;
};

/// A vertical colour bar with ticks in metres and a "no return" swatch, into `area`.
void draw_color_bar(cv::Mat& image, const cv::Rect& area, const DepthColors& colors, double scale);

}  // namespace raymcl::view
