#pragma once
/// \file chart_primitives.hpp
/// What every chart of the tools draws with: the font, aligned and turned text, dashed lines,
/// tick values and their labels. One copy for the line chart (line_chart.hpp) and the bar
/// chart (bar_chart.hpp).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace raymcl::chart {

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;  ///< Every chart's font.

/// "Nice" tick values (1, 2, 2.5, 5 × 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// A tick label: "0", integers without decimals, one decimal in [1, 10), two significant
/// digits below 1, exponent notation beyond 1e5 or below 1e-3.
std::string tick_text(double v);

/// Draws `text` at `at` (its baseline's left end), moved left by align_x × its width and down
/// by align_y × its height (0.5, 0.5 centres it on `at`).
void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& color, int thickness, double align_x = 0.0, double align_y = 0.0);

/// Text turned to read bottom to top, centred on anchor.x: its bottom end at anchor.y
/// (top_anchored = false) or its top end there (true). Clipped to the image.
void put_vertical_text(cv::Mat& image, const std::string& text, cv::Point anchor, bool top_anchored,
                       double scale, const cv::Scalar& color, int thickness = 1);

/// A dashed line from a to b, dashes and gaps `dash` pixels long.
void dashed_line(cv::Mat& image, cv::Point a, cv::Point b, const cv::Scalar& color, int thickness,
                 int dash);

}  // namespace raymcl::chart
