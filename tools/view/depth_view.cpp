#include "depth_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "raymcl/ray_caster.hpp"

namespace raymcl::view {

namespace {

const cv::Scalar kInk(30, 30, 30);

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

/// Places a colour-mapped depth image scaled into `area` of the canvas, with a label under it.
void place(cv::Mat& canvas, const cv::Mat& colored, const cv::Rect& area, int interpolation,
           const std::string& label, double font, int thickness) {
  cv::Mat scaled;
  cv::resize(colored, scaled, area.size(), 0, 0, interpolation);
  scaled.copyTo(canvas(area));
  cv::rectangle(canvas, area, cv::Scalar(120, 120, 120), 1);
  put_text(canvas, label,
           {area.x + area.width / 2, area.y + area.height + static_cast<int>(font * 40)}, font,
           kInk, thickness, 0.5, 0.0);
}

}  // namespace

cv::Mat render_depth_view(const service::Localizer& localizer, const ReplayedFrame& frame,
                          const DepthViewOptions& options) {
  const ParticleFilter& filter = localizer.filter();
  const Intrinsics& full = localizer.config().intrinsics;
  const DecimatedCamera& decimated = filter.sensor(0).camera();
  const LikelihoodParams& lp = localizer.config().filter.likelihood;
  const DepthColors colors{lp.d_min, lp.d_max};

  // Measured: full resolution (mm → m, 0 = no return) and decimated exactly as the filter does.
  std::vector<float> measured_full(frame.image.depth_mm.size());
  for (std::size_t i = 0; i < measured_full.size(); ++i)
    measured_full[i] = frame.image.depth_mm[i] == 0 ? std::numeric_limits<float>::quiet_NaN()
                                                    : frame.image.depth_mm[i] * 0.001f;
  std::vector<float> measured_small;
  decimated.decimate(frame.image.depth_mm.data(), lp.d_min, lp.d_max, measured_small);

  // The pose to simulate from, and how well the estimate and the best particle explain the frame.
  std::vector<Pose3d> poses;
  for (const Particle& p : filter.particles()) poses.push_back(p.T_map_body);
  std::vector<double> scores;
  filter.score_poses(poses, measured_small, scores);
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(scores.begin(), scores.end()) - scores.begin());
  const Pose3d estimate = frame.output.estimate.pose.T_map_body;
  std::vector<double> estimate_score;
  filter.score_poses({estimate}, measured_small, estimate_score);
  const Pose3d body =
      options.pose == SimulatedPose::kBestParticle && !poses.empty() ? poses[best] : estimate;
  const Pose3d pose = filter.sensor(0).T_map_cam(body);  // The camera optical frame.

  // Simulated: the same rays at full resolution (window 1 = one ray per pixel) and at W×H.
  const DecimatedCamera full_rays(full, DecimationOptions{full.width, full.height, 1});
  RayCasterOptions cast;
  cast.max_range = static_cast<float>(lp.d_max);
  std::vector<float> simulated_full(static_cast<std::size_t>(full.width) * full.height);
  // One render of 640×480-ish rays: kAuto's sample views would cost about as much as the render.
  RayCasterOptions cast_full = cast;
  cast_full.mode = RayCastMode::kPackets;
  RayCaster(localizer.map(), full_rays.rays(), cast_full).render(pose, simulated_full.data());
  std::vector<float> simulated_small(static_cast<std::size_t>(decimated.pixel_count()));
  RayCaster(localizer.map(), decimated.rays(), cast).render(pose, simulated_small.data());

  // Layout for a landscape picture `size` wide; anything else is scaled to fit at the end.
  const int S = std::max(200, options.size);
  const double scale = S / 1000.0;
  const double font = 0.5 * scale * 1.1;
  const int thin = std::max(1, static_cast<int>(std::lround(scale)));
  const int margin = static_cast<int>(15 * scale), bar_w = static_cast<int>(95 * scale);
  const int header = static_cast<int>(62 * scale), label_h = static_cast<int>(34 * scale);
  const int pw = (S - 3 * margin - bar_w) / 2;
  const int ph = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(pw) * full.height / full.width)));
  const int height = header + 2 * (ph + label_h) + margin;
  cv::Mat canvas(height, S, CV_8UC3, cv::Scalar(255, 255, 255));

  const Eigen::Vector3d p = pose.translation();
  const std::string which =
      options.pose == SimulatedPose::kBestParticle ? "best particle" : "estimate";
  put_text(canvas,
           "frame " + std::to_string(frame.frame_index) +
               format(", t = %.3f s", frame.output.utime * 1e-6) + "; simulated from the " + which +
               format(" at (%.2f, %.2f, %.2f) m", p.x(), p.y(), p.z()) +
               format(", heading %.0f deg", camera_yaw(pose) * 180.0 / M_PI),
           {margin, static_cast<int>(24 * scale)}, font * 1.05, kInk, thin);
  put_text(canvas,
           std::string("status ") + to_string(frame.output.estimate.status) + ", " +
               std::to_string(filter.particles().size()) +
               " particles; log-likelihood of the estimate " +
               format("%.1f, of the best particle %.1f",
                      estimate_score.empty() ? NAN : estimate_score[0],
                      scores.empty() ? NAN : scores[best]) +
               " (" + std::to_string(frame.output.estimate.valid_pixels) + " valid pixels)",
           {margin, static_cast<int>(50 * scale)}, font * 0.95, cv::Scalar(80, 80, 80), thin);

  const int x0 = margin, x1 = 2 * margin + pw, y0 = header, y1 = header + ph + label_h;
  const std::string full_size = std::to_string(full.width) + "x" + std::to_string(full.height);
  const std::string small_size =
      std::to_string(decimated.width()) + "x" + std::to_string(decimated.height());
  place(canvas, colors.image(measured_full.data(), full.width, full.height), {x0, y0, pw, ph},
        cv::INTER_AREA, "measured " + full_size, font, thin);
  place(canvas, colors.image(simulated_full.data(), full.width, full.height), {x1, y0, pw, ph},
        cv::INTER_AREA, "simulated " + full_size + " from the " + which, font, thin);
  place(canvas, colors.image(measured_small.data(), decimated.width(), decimated.height()),
        {x0, y1, pw, ph}, cv::INTER_NEAREST,
        "measured, decimated " + small_size + " (median of " +
            std::to_string(localizer.config().decimation.window) + "x" +
            std::to_string(localizer.config().decimation.window) + ")",
        font, thin);
  place(canvas, colors.image(simulated_small.data(), decimated.width(), decimated.height()),
        {x1, y1, pw, ph}, cv::INTER_NEAREST,
        "simulated " + small_size + " (what the likelihood compares)", font, thin);
  draw_color_bar(canvas, {x1 + pw + margin, y0, bar_w, 2 * ph + label_h}, colors, scale * 1.1);

  if (std::max(canvas.cols, canvas.rows) != S) {
    const double f = static_cast<double>(S) / std::max(canvas.cols, canvas.rows);
    cv::Mat resized;
    cv::resize(canvas, resized,
               cv::Size(std::max(1, static_cast<int>(std::lround(canvas.cols * f))),
                        std::max(1, static_cast<int>(std::lround(canvas.rows * f)))),
               0, 0, cv::INTER_AREA);
    return resized;
  }
  return canvas;
}

}  // namespace raymcl::view
