#include "raymcl/kinect_noise.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "raymcl/parallel.hpp"
#include "ziggurat_normal.hpp"

namespace raymcl {

namespace {

/// Nearest integer of a positive number below 2^62, inline (std::round is a library call on
/// baseline x86-64, and this runs twice per pixel).
inline double round_positive(double x) {
  return static_cast<double>(static_cast<std::int64_t>(x + 0.5));
}

}  // namespace

DepthNoiseMode parse_depth_noise_mode(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (lower == "none") return DepthNoiseMode::kNone;
  if (lower == "kinect") return DepthNoiseMode::kKinect;
  throw std::invalid_argument("unknown depth noise mode '" + text + "' (expected kinect or none)");
}

KinectNoise::KinectNoise(const KinectNoiseParams& params) : params_(params) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("KinectNoise: ") + what);
  };
  require(params.focal_px > 0.0 && std::isfinite(params.focal_px), "focal_px must be positive");
  require(params.baseline_m > 0.0 && std::isfinite(params.baseline_m),
          "baseline_m must be positive");
  require(params.disparity_sigma_px >= 0.0 && std::isfinite(params.disparity_sigma_px),
          "disparity_sigma_px must be >= 0");
  require(params.disparity_step_px >= 0.0 && std::isfinite(params.disparity_step_px),
          "disparity_step_px must be >= 0");
  require(params.min_range_m >= 0.0 && params.max_range_m > params.min_range_m &&
              std::isfinite(params.max_range_m),
          "need 0 <= min_range_m < max_range_m < infinity");
  require(params.max_incidence_deg >= 0.0 && params.max_incidence_deg <= 90.0,
          "max_incidence_deg must be in [0, 90]");
  require(params.hole_fraction >= 0.0 && params.hole_fraction <= 1.0,
          "hole_fraction must be in [0, 1]");
  fb_ = params.focal_px * params.baseline_m;
  min_incidence_cos_ =
      params.max_incidence_deg >= 90.0 ? -1.0 : std::cos(params.max_incidence_deg * M_PI / 180.0);
}

double KinectNoise::sample_depth_m(double depth_m, double incidence_cos, RandomStream& rng) const {
  if (params_.mode == DepthNoiseMode::kNone)
    return std::isfinite(depth_m) && depth_m > 0.0 ? depth_m : 0.0;
  // Draw first, unconditionally: each pixel consumes the same numbers whatever it sees.
  const double hole_draw = rng.uniform();
  const double noise = detail::ZigguratNormal::instance()(rng);
  if (!std::isfinite(depth_m) || depth_m < params_.min_range_m || depth_m > params_.max_range_m)
    return 0.0;
  if (incidence_cos < min_incidence_cos_) return 0.0;
  if (hole_draw < params_.hole_fraction) return 0.0;
  double disparity = fb_ / depth_m + params_.disparity_sigma_px * noise;
  if (!(disparity > 0.0)) return 0.0;
  if (params_.disparity_step_px > 0.0)
    disparity = round_positive(disparity / params_.disparity_step_px) * params_.disparity_step_px;
  if (!(disparity > 0.0)) return 0.0;
  const double measured = fb_ / disparity;
  // The sensor reports nothing it could not have measured.
  if (measured < params_.min_range_m || measured > params_.max_range_m) return 0.0;
  return measured;
}

void KinectNoise::apply(const float* depth_m, const float* incidence_cos, int width, int height,
                        std::uint64_t frame, std::uint16_t* depth_mm) const {
  if (width <= 0 || height <= 0) return;
  if (static_cast<std::uint64_t>(height) > kKinectNoiseRowStreams)
    throw std::invalid_argument("KinectNoise::apply: too many rows");
  const auto to_mm = [](double metres) -> std::uint16_t {
    const double mm = metres * 1000.0;
    return mm >= 0.5 && mm < 65535.5 ? static_cast<std::uint16_t>(round_positive(mm)) : 0;
  };
  parallel_for(static_cast<std::size_t>(height), 8, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const std::size_t row = v * static_cast<std::size_t>(width);
      if (params_.mode == DepthNoiseMode::kNone) {
        for (int u = 0; u < width; ++u) {
          const float z = depth_m[row + u];
          depth_mm[row + u] = std::isfinite(z) && z > 0.f ? to_mm(z) : 0;
        }
        continue;
      }
      RandomStream rng(params_.seed, frame, v, StreamPurpose::kSimulator);
      for (int u = 0; u < width; ++u)
        depth_mm[row + u] = to_mm(sample_depth_m(depth_m[row + u], incidence_cos[row + u], rng));
    }
  });
}

double KinectNoise::depth_step_m(double depth_m) const {
  return depth_m * depth_m * params_.disparity_step_px / fb_;
}

double KinectNoise::depth_sigma_m(double depth_m) const {
  const double step = params_.disparity_step_px;
  return depth_m * depth_m / fb_ *
         std::sqrt(params_.disparity_sigma_px * params_.disparity_sigma_px + step * step / 12.0);
}

}  // namespace raymcl
