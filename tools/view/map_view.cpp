#include "map_view.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "map_slice.hpp"

namespace raymcl::view {

namespace {

const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kOutside(222, 222, 222), kFree(255, 255, 255), kGridLine(236, 236, 236);
const cv::Scalar kWall(20, 20, 20);
const cv::Scalar kEstimate(200, 90, 20);    // blue
const cv::Scalar kTruth(40, 160, 40);       // green
const cv::Scalar kParticles(20, 120, 245);  // orange

std::string format(const char* fmt, double a, double b = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

/// 1, 2 or 5 × 10^k metres, close to `target`.
double nice_length(double target) {
  const double mag = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-6))));
  double best = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag <= target * 1.5) best = m * mag;
  return best;
}

/// World (x, y) to pixels: y up in the map, down in the image.
struct Projection {
  double x_min = 0, y_max = 0, ppm = 1;  ///< Pixels per metre.
  cv::Point origin;                      ///< Pixel of (x_min, y_max).
  cv::Point2d operator()(double x, double y) const {
    return {origin.x + (x - x_min) * ppm, origin.y + (y_max - y) * ppm};
  }
};

constexpr int kShift = 4;  // sub-pixel bits for cv::line/circle
cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

void draw_path(cv::Mat& img, const Projection& proj, const std::vector<service::StampedPose>& poses,
               const cv::Scalar& color, int thickness) {
  if (poses.size() < 2) return;
  std::vector<cv::Point> points;
  for (const auto& p : poses)
    points.push_back(fixed(proj(p.T_map_cam.translation().x(), p.T_map_cam.translation().y())));
  cv::polylines(img, points, false, color, thickness, cv::LINE_AA, kShift);
  // Start: a hollow circle.
  cv::circle(img, points.front(), (thickness + 3) << kShift, color, std::max(1, thickness / 2),
             cv::LINE_AA, kShift);
}

/// A pose marker: filled circle with a heading stroke.
void draw_pose(cv::Mat& img, const Projection& proj, const Pose3d& T, const cv::Scalar& color,
               double radius_px) {
  const Eigen::Vector3d p = T.translation();
  const double yaw = camera_yaw(T);
  const cv::Point2d c = proj(p.x(), p.y());
  const cv::Point2d tip = c + cv::Point2d(std::cos(yaw), -std::sin(yaw)) * (radius_px * 3.0);
  cv::line(img, fixed(c), fixed(tip), color, std::max(2, static_cast<int>(radius_px / 2)),
           cv::LINE_AA, kShift);
  cv::circle(img, fixed(c), static_cast<int>(radius_px * (1 << kShift)), color, cv::FILLED,
             cv::LINE_AA, kShift);
  cv::circle(img, fixed(c), static_cast<int>(radius_px * (1 << kShift)), cv::Scalar(255, 255, 255),
             1, cv::LINE_AA, kShift);
}

/// The pose of a trajectory at utime (interpolated; nearest end when outside).
std::optional<Pose3d> pose_at(const std::vector<service::StampedPose>& poses, std::int64_t utime) {
  if (poses.empty()) return std::nullopt;
  Pose3d T;
  if (service::interpolate_pose(poses, utime, 500'000, T)) return T;
  return std::nullopt;
}

/// Lays legend entries out in rows within `width`; draws them when `draw`; returns the height.
int flow_legend(cv::Mat* img, const std::vector<LegendEntry>& entries, cv::Point origin, int width,
                double scale) {
  const double font = 0.5 * scale;
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  const int row = static_cast<int>(24 * scale), swatch = static_cast<int>(26 * scale),
            gap = static_cast<int>(18 * scale);
  int x = 0, y = 0;
  for (const LegendEntry& e : entries) {
    const int w = swatch + static_cast<int>(6 * scale) + text_size(e.label, font, thin).width;
    if (x > 0 && x + w > width) x = 0, y += row;
    if (img) {
      const int cy = origin.y + y + row / 2, x0 = origin.x + x;
      switch (e.swatch) {
        case Swatch::kLine:
          cv::line(*img, {x0, cy}, {x0 + swatch, cy}, e.color,
                   std::max(2, static_cast<int>(3 * scale)), cv::LINE_AA);
          break;
        case Swatch::kDot:
          for (int k = 0; k < 4; ++k)
            cv::circle(*img, {x0 + swatch * (2 * k + 1) / 8, cy + ((k % 2) ? -3 : 3) * thin},
                       std::max(2, thin + 1), e.color, cv::FILLED, cv::LINE_AA);
          break;
        case Swatch::kBox:
          cv::rectangle(*img, cv::Rect(x0, cy - row / 3, swatch, 2 * row / 3), e.color, cv::FILLED);
          cv::rectangle(*img, cv::Rect(x0, cy - row / 3, swatch, 2 * row / 3),
                        cv::Scalar(120, 120, 120), 1);
          break;
      }
      put_text(*img, e.label, {x0 + swatch + static_cast<int>(6 * scale), cy}, font, kInk, thin,
               0.0, 0.5);
    }
    x += w + gap;
  }
  return y + row;
}

}  // namespace

double slice_height(const MapViewData& data, const MapViewOptions& options) {
  if (std::isfinite(options.height)) return options.height;
  std::vector<double> z;
  for (const auto* poses : {&data.truth, &data.estimate})
    for (const auto& p : *poses) z.push_back(p.T_map_cam.translation().z());
  if (!z.empty()) {
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    return z[z.size() / 2];
  }
  return data.mesh->bounds().min().z() + 1.4;
}

cv::Mat render_map_view(const MapViewData& data, const MapViewOptions& options) {
  const double height = slice_height(data, options);
  const Eigen::AlignedBox3f bounds = data.mesh->bounds();
  double x_min = bounds.min().x(), x_max = bounds.max().x(), y_min = bounds.min().y(),
         y_max = bounds.max().y();
  const auto include = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_min = std::min(y_min, y),
    y_max = std::max(y_max, y);
  };
  for (const auto* poses : {&data.truth, &data.estimate})
    for (const auto& p : *poses)
      include(p.T_map_cam.translation().x(), p.T_map_cam.translation().y());
  const double pad = 0.03 * std::max({x_max - x_min, y_max - y_min, 1.0});
  x_min -= pad, x_max += pad, y_min -= pad, y_max += pad;
  const double world_w = x_max - x_min, world_h = y_max - y_min;

  // Legend entries (they decide the footer height).
  std::vector<LegendEntry> legend;
  legend.push_back({Swatch::kLine, kWall, format("mesh cut at z = %.2f m", height)});
  if (data.free_space)
    legend.push_back(
        {Swatch::kBox, kFree,
         format("free space (camera %.1f-%.1f m above floor)",
                data.free_space->options().min_height, data.free_space->options().max_height)});
  if (!data.truth.empty()) legend.push_back({Swatch::kLine, kTruth, data.truth_label});
  if (!data.estimate.empty()) legend.push_back({Swatch::kLine, kEstimate, data.estimate_label});
  if (data.cloud) {
    const auto& p = data.cloud->particles;
    std::string text =
        "particles: " + std::to_string(p.n) + " of " + std::to_string(p.total_particles);
    if (data.cloud->frame_index >= 0) text += ", frame " + std::to_string(data.cloud->frame_index);
    legend.push_back({Swatch::kDot, kParticles, text});
  }

  // Layout for a landscape picture `size` wide (scaled to fit exactly at the end otherwise).
  const int S = std::max(200, options.size);
  const double scale = S / 1000.0;
  const int margin = static_cast<int>(16 * scale), header = static_cast<int>(44 * scale);
  const bool landscape = world_w >= world_h;
  const int width = landscape ? S : static_cast<int>(std::lround(S * 0.8));
  const int map_w = width - 2 * margin;
  Projection proj;
  proj.ppm = map_w / world_w;
  const int map_h = static_cast<int>(std::lround(world_h * proj.ppm));
  const int footer =
      flow_legend(nullptr, legend, {0, 0}, map_w, scale) + static_cast<int>(14 * scale);
  const int total_h = header + map_h + footer + margin;
  cv::Mat img(total_h, width, CV_8UC3, cv::Scalar(255, 255, 255));
  proj.x_min = x_min, proj.y_max = y_max, proj.origin = {margin, header};
  const cv::Rect map_area(margin, header, map_w, map_h);
  cv::rectangle(img, map_area, kOutside, cv::FILLED);

  // Free space, then a metric grid, then the cut.
  if (data.free_space) {
    const double c = data.free_space->options().cell_size;
    for (const FreeCell& cell : data.free_space->cells()) {
      const cv::Point2d a = proj(cell.x - c / 2, cell.y + c / 2),
                        b = proj(cell.x + c / 2, cell.y - c / 2);
      cv::rectangle(img,
                    cv::Point(static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))),
                    cv::Point(static_cast<int>(std::ceil(b.x)), static_cast<int>(std::ceil(b.y))),
                    kFree, cv::FILLED);
    }
  }
  const double bar_m = nice_length(world_w / 6.0);
  {
    cv::Mat area = img(map_area);
    cv::Mat grid = area.clone();
    for (double x = std::ceil(x_min / bar_m) * bar_m; x <= x_max; x += bar_m) {
      const int px = static_cast<int>(std::lround(proj(x, 0).x)) - margin;
      cv::line(grid, {px, 0}, {px, map_h}, kGridLine, 1);
    }
    for (double y = std::ceil(y_min / bar_m) * bar_m; y <= y_max; y += bar_m) {
      const int py = static_cast<int>(std::lround(proj(0, y).y)) - header;
      cv::line(grid, {0, py}, {map_w, py}, kGridLine, 1);
    }
    cv::addWeighted(area, 0.5, grid, 0.5, 0.0, area);
  }
  const int wall = std::max(2, static_cast<int>(std::lround(2.5 * scale)));
  for (const tools::Segment2& s : tools::slice_mesh(*data.mesh, height))
    cv::line(img, fixed(proj(s.a.x(), s.a.y())), fixed(proj(s.b.x(), s.b.y())), kWall, wall,
             cv::LINE_AA, kShift);

  // Trajectories, the cloud, and the marked frame.
  const int path_w = std::max(2, static_cast<int>(std::lround(2.5 * scale)));
  draw_path(img, proj, data.truth, kTruth, path_w);
  draw_path(img, proj, data.estimate, kEstimate, path_w);
  if (data.cloud) {
    const auto& p = data.cloud->particles;
    const double r = std::max(1.5, 2.2 * scale);
    const double tick = std::max(4.0, 0.15 * proj.ppm);
    for (int i = 0; i < p.n; ++i) {
      const cv::Point2d c = proj(p.x[i], p.y[i]);
      if (p.n <= 2000)
        cv::line(img, fixed(c),
                 fixed(c + cv::Point2d(std::cos(p.yaw[i]), -std::sin(p.yaw[i])) * tick), kParticles,
                 1, cv::LINE_AA, kShift);
      cv::circle(img, fixed(c), static_cast<int>(r * (1 << kShift)), kParticles, cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  }
  std::optional<std::int64_t> mark_utime;
  if (data.cloud)
    mark_utime = data.cloud->particles.utime;
  else if (data.frame >= 0 && data.frame < static_cast<std::int64_t>(data.estimate.size()))
    mark_utime = data.estimate[static_cast<std::size_t>(data.frame)].utime;
  else if (data.frame >= 0 && data.frame < static_cast<std::int64_t>(data.truth.size()))
    mark_utime = data.truth[static_cast<std::size_t>(data.frame)].utime;
  const double marker = std::max(4.0, 6.0 * scale);
  const auto mark = [&](const std::vector<service::StampedPose>& poses, const cv::Scalar& color) {
    if (poses.empty()) return;
    const std::optional<Pose3d> T =
        mark_utime ? pose_at(poses, *mark_utime) : poses.back().T_map_cam;
    if (T) draw_pose(img, proj, *T, color, marker);
  };
  mark(data.truth, kTruth);
  mark(data.estimate, kEstimate);

  // Header, scale bar, legend.
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  std::string title = options.title;
  if (mark_utime) title += format("   (t = %.2f s)", *mark_utime * 1e-6);
  put_text(img, title, {margin, header / 2}, 0.6 * scale, kInk, thin + (scale >= 1.5 ? 1 : 0), 0.0,
           0.5);
  {
    const int bar_px = static_cast<int>(std::lround(bar_m * proj.ppm));
    const int bx = map_area.x + static_cast<int>(12 * scale),
              by = map_area.y + map_h - static_cast<int>(14 * scale);
    const cv::Rect backing(bx - static_cast<int>(6 * scale), by - static_cast<int>(32 * scale),
                           bar_px + static_cast<int>(12 * scale), static_cast<int>(42 * scale));
    cv::Mat roi = img(backing & map_area);
    cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
    cv::addWeighted(roi, 0.3, white, 0.7, 0.0, roi);
    cv::rectangle(
        img, cv::Rect(bx, by - static_cast<int>(4 * scale), bar_px, static_cast<int>(6 * scale)),
        kInk, cv::FILLED);
    cv::rectangle(img,
                  cv::Rect(bx + bar_px / 2, by - static_cast<int>(4 * scale) + 1,
                           bar_px - bar_px / 2, std::max(1, static_cast<int>(6 * scale) - 2)),
                  cv::Scalar(255, 255, 255), cv::FILLED);
    put_text(img, bar_m >= 1 ? format("%.0f m", bar_m) : format("%.1f m", bar_m),
             {bx + bar_px / 2, by - static_cast<int>(12 * scale)}, 0.5 * scale, kInk, thin, 0.5,
             0.0);
  }
  flow_legend(&img, legend, {margin, header + map_h + static_cast<int>(8 * scale)}, map_w, scale);

  if (std::max(img.cols, img.rows) != S) {
    const double f = static_cast<double>(S) / std::max(img.cols, img.rows);
    cv::Mat resized;
    cv::resize(img, resized,
               cv::Size(std::max(1, static_cast<int>(std::lround(img.cols * f))),
                        std::max(1, static_cast<int>(std::lround(img.rows * f)))),
               0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    return resized;
  }
  return img;
}

}  // namespace raymcl::view
