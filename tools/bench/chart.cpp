// The --png chart: one stacked bar per configuration (seed fig. 1.9 style), drawn with OpenCV.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bench.hpp"

namespace raymcl::bench {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Stage colours (BGR), bottom to top of each bar.
const cv::Scalar kStageColors[5] = {
    {180, 119, 31},   // predict: blue
    {14, 127, 255},   // raycast (+ fused scoring): orange
    {44, 160, 44},    // score (normalisation): green
    {40, 39, 214},    // resample: red
    {189, 103, 148},  // estimate: purple
};
const char* const kStageNames[5] = {"predict", "raycast", "score", "resample", "estimate"};

std::string format(const char* fmt, auto... args) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

double stage_ms(const ConfigResult& r, int stage) {
  switch (stage) {
    case 0: return r.ms.predict.median;
    case 1: return r.ms.raycast.median;
    case 2: return r.ms.score.median;
    case 3: return r.ms.resample.median;
    default: return r.ms.estimate.median;
  }
}

// A round tick step (1, 2 or 5 × 10^k) giving about `ticks` intervals up to `range`.
double nice_step(double range, int ticks) {
  const double raw = range / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

// Vertical text reading bottom to top. anchor is the middle of its bottom end (top_anchored =
// false) or of its top end (true). Clipped to the canvas.
void put_vertical_text(cv::Mat& canvas, const std::string& text, cv::Point anchor, bool top_anchored,
                       double scale, const cv::Scalar& color) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat mask(size.height + baseline + 2, size.width + 2, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, text, {1, size.height + 1}, kFont, scale, cv::Scalar(255), 1, cv::LINE_AA);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Point origin(anchor.x - mask.cols / 2, top_anchored ? anchor.y : anchor.y - mask.rows);
  const cv::Rect target = cv::Rect(origin, mask.size()) & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (target.empty()) return;
  const cv::Rect source(target.tl() - origin, target.size());
  canvas(target).setTo(color, mask(source));
}

std::string bar_label(const ConfigResult& r) {
  return format("%s %d %dx%d %dt %s", r.map_name.c_str(), r.particles, r.size.width, r.size.height,
                r.threads, r.spread == Spread::kTracking ? "trk" : "glb");
}

}  // namespace

void write_chart(const std::vector<ConfigResult>& results, const std::string& path, int width,
                 int height, double y_max_ms) {
  if (width < 200 || height < 200) throw std::runtime_error(path + ": chart must be at least 200x200");
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 60, bottom = 150;
  const cv::Rect plot(left, top, width - left - right, height - top - bottom);
  const cv::Scalar black(0, 0, 0), grey(210, 210, 210), dark(90, 90, 90);

  double stacked_max = 0.0;
  for (const auto& r : results) {
    double sum = 0.0;
    for (int s = 0; s < 5; ++s) sum += stage_ms(r, s);
    stacked_max = std::max({stacked_max, sum, r.ms.total.median});
  }
  const double y_max = y_max_ms > 0.0 ? y_max_ms : std::max(stacked_max * 1.08, 1e-3);
  const auto y_of = [&](double ms) {
    return plot.y + plot.height - static_cast<int>(std::lround(std::min(ms, y_max) / y_max * plot.height));
  };

  cv::putText(canvas, "raymcl-bench: median ms per filter step, stacked by stage", {left, 24}, kFont,
              0.6, black, 1, cv::LINE_AA);
  // Legend, top right.
  int x = width - right;
  for (int s = 4; s >= 0; --s) {
    int baseline = 0;
    const int tw = cv::getTextSize(kStageNames[s], kFont, 0.45, 1, &baseline).width;
    x -= tw + 22;
    cv::rectangle(canvas, cv::Rect(x, 36, 12, 12), kStageColors[s], cv::FILLED);
    cv::putText(canvas, kStageNames[s], {x + 16, 47}, kFont, 0.45, black, 1, cv::LINE_AA);
  }

  // Grid and y axis.
  const double step = nice_step(y_max, 6);
  for (double v = 0.0; v <= y_max + 1e-9 * y_max; v += step) {
    const int y = y_of(v);
    cv::line(canvas, {plot.x, y}, {plot.x + plot.width, y}, grey, 1);
    const std::string label = step < 1.0 ? format("%.2g", v) : format("%g", v);
    int baseline = 0;
    const int tw = cv::getTextSize(label, kFont, 0.4, 1, &baseline).width;
    cv::putText(canvas, label, {plot.x - 6 - tw, y + 4}, kFont, 0.4, black, 1, cv::LINE_AA);
  }
  put_vertical_text(canvas, "ms", {16, plot.y + plot.height / 2}, false, 0.5, black);
  // The 10 Hz budget of the seed's fig 1.9: a step under this line keeps up with the camera.
  if (y_max > 100.0) {
    const int y = y_of(100.0);
    for (int xd = plot.x; xd < plot.x + plot.width; xd += 12)
      cv::line(canvas, {xd, y}, {std::min(xd + 6, plot.x + plot.width), y}, cv::Scalar(0, 0, 200), 1);
    cv::putText(canvas, "10 Hz", {plot.x + 4, y - 4}, kFont, 0.4, cv::Scalar(0, 0, 200), 1,
                cv::LINE_AA);
  }

  const int n = static_cast<int>(results.size());
  if (n > 0) {
    const double slot = static_cast<double>(plot.width) / n;
    const int bar_w = std::max(1, static_cast<int>(slot * 0.7));
    // Labels are ~12 px tall once turned; thin them out when the bars are narrower.
    const int label_every = std::max(1, static_cast<int>(std::ceil(12.0 / slot)));
    for (int i = 0; i < n; ++i) {
      const ConfigResult& r = results[static_cast<std::size_t>(i)];
      const int cx = plot.x + static_cast<int>((i + 0.5) * slot);
      double base = 0.0;
      for (int s = 0; s < 5; ++s) {
        const double ms = stage_ms(r, s);
        const int y0 = y_of(base), y1 = y_of(base + ms);
        if (y0 > y1) cv::rectangle(canvas, cv::Rect(cx - bar_w / 2, y1, bar_w, y0 - y1), kStageColors[s], cv::FILLED);
        base += ms;
      }
      const bool clipped = base > y_max;
      const std::string total = format(r.ms.total.median < 10.0 ? "%.2f" : "%.0f", r.ms.total.median) +
                                (clipped ? " ^" : "");
      put_vertical_text(canvas, total, {cx, y_of(base) - 3}, false, 0.35, clipped ? cv::Scalar(0, 0, 200) : dark);
      if (i % label_every == 0)
        put_vertical_text(canvas, bar_label(r), {cx, plot.y + plot.height + 4}, true, 0.35, black);
    }
  }
  cv::rectangle(canvas, plot, black, 1);

  bool written = false;
  try {
    written = cv::imwrite(path, canvas);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG (" + e.msg + ")");
  }
  if (!written) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace raymcl::bench
