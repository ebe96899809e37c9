// raymcl::chart (tools/chart): tick values and labels, and what the two charts put where.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "bar_chart.hpp"
#include "line_chart.hpp"

using namespace raymcl::chart;

namespace {

/// Pixels of `image` (inside `area`) exactly of colour `bgr`.
int count_colour(const cv::Mat& image, const cv::Scalar& bgr, cv::Rect area = {}) {
  if (area.empty()) area = cv::Rect(0, 0, image.cols, image.rows);
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) ++n;
    }
  return n;
}

/// Rows of `image` from `y_from` down holding colour `bgr` in column x: [first, last], or
/// {-1, -1}. (From below the legend, whose swatches have the bars' colours.)
std::pair<int, int> rows_of_colour(const cv::Mat& image, int x, const cv::Scalar& bgr,
                                   int y_from = 55) {
  int first = -1, last = -1;
  for (int y = y_from; y < image.rows; ++y) {
    const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
    if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) {
      if (first < 0) first = y;
      last = y;
    }
  }
  return {first, last};
}

}  // namespace

TEST(ChartPrimitives, NiceTicksUseRoundSteps) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(0.0, 1.0, 4), (std::vector<double>{0, 0.25, 0.5, 0.75, 1.0}));
  const std::vector<double> t = nice_ticks(0.13, 0.91, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_GE(t.front(), 0.13 - 1e-12);
  EXPECT_LE(t.back(), 0.91 + 1e-12);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);  // 0.78 / 6 = 0.13 → the next round step
  EXPECT_EQ(nice_ticks(3.0, 3.0), std::vector<double>{3.0});  // empty range: one tick
}

TEST(ChartPrimitives, TickTextIsShort) {
  EXPECT_EQ(tick_text(0.0), "0");
  EXPECT_EQ(tick_text(100.0), "100");
  EXPECT_EQ(tick_text(2.5), "2.5");
  EXPECT_EQ(tick_text(0.25), "0.25");
  EXPECT_EQ(tick_text(2e6), "2e+06");
}

TEST(BarChart, StacksSegmentsInOrderAndScalesToTheTallestBar) {
  const cv::Scalar blue(200, 0, 0), green(0, 200, 0);
  BarChart c;
  c.title = "t";
  c.segments = {{"a", blue}, {"b", green}};
  c.bars = {{"one", {10.0, 30.0}, ""}, {"two", {20.0, 0.0}, ""}};
  const cv::Mat image = draw_bar_chart(c, 400, 300);
  ASSERT_EQ(image.size(), cv::Size(400, 300));
  // Bar one's centre column: blue at the bottom, green above it, 3× as tall.
  const int slot = (400 - 70 - 20) / 2;
  const int x_one = 70 + slot / 2;
  const auto [blue_top, blue_bottom] = rows_of_colour(image, x_one, blue);
  const auto [green_top, green_bottom] = rows_of_colour(image, x_one, green);
  ASSERT_GE(blue_top, 0);
  ASSERT_GE(green_top, 0);
  EXPECT_LT(green_bottom, blue_top + 1);  // green above blue
  const double ratio = double(green_bottom - green_top + 1) / double(blue_bottom - blue_top + 1);
  EXPECT_NEAR(ratio, 3.0, 0.2);
  // Bar two (20) is half as tall as bar one (40).
  const auto [two_top, two_bottom] = rows_of_colour(image, 70 + slot + slot / 2, blue);
  EXPECT_NEAR(double(two_bottom - two_top + 1), 0.5 * (blue_bottom - green_top + 1), 2.0);
}

TEST(BarChart, ClipsAtYMaxAndDrawsTheReferenceLine) {
  const cv::Scalar blue(200, 0, 0);
  BarChart c;
  c.segments = {{"a", blue}};
  c.bars = {{"tall", {500.0}, ""}};
  c.y_max = 200.0;
  c.reference_y = 100.0;
  c.reference_label = "budget";
  const cv::Mat image = draw_bar_chart(c, 300, 300);
  const int plot_top = 60;
  const auto [top, bottom] = rows_of_colour(image, 70 + (300 - 90) / 2, blue);
  EXPECT_LE(std::abs(top - plot_top), 1);  // cut at the top of the plot
  EXPECT_GE(bottom, 300 - 60);             // down to the axis, above the turned label
  // The dashed (antialiased) reference line at half height, left of the bar.
  const int y_ref = (plot_top + bottom) / 2;
  int reddish = 0;
  for (int y = y_ref - 2; y <= y_ref + 2; ++y)
    for (int x = 71; x < 131; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p[2] > 150 && p[1] < 120 && p[0] < 120) ++reddish;
    }
  EXPECT_GT(reddish, 15);
  EXPECT_THROW(draw_bar_chart(c, 100, 300), std::invalid_argument);
}

TEST(LineChart, DrawsSeriesInsideTheAreaOnly) {
  cv::Mat image(300, 600, CV_8UC3, cv::Scalar(7, 7, 7));
  ChartSeries s;
  s.color = cv::Scalar(0, 180, 0);
  s.x = {1, 2, 3, 4};
  s.y = {1, 4, 9, 16};
  s.label = "squares";
  ChartAxes axes;
  axes.title = "t";
  draw_line_chart(image, cv::Rect(300, 0, 300, 300), axes, {s});
  EXPECT_EQ(count_colour(image, cv::Scalar(7, 7, 7), cv::Rect(0, 0, 300, 300)), 300 * 300);
  EXPECT_GT(count_colour(image, s.color, cv::Rect(300, 0, 300, 300)), 50);
}
