#pragma once
/// \file kinect_noise.hpp
/// Depth noise of a structured-light (Kinect v1 / Xtion / PrimeSense) camera, applied to exact
/// rendered depth. The sensor measures disparity d = f·b / z between its IR projector and camera
/// (Khoshelham & Elberink 2012, "Accuracy and resolution of Kinect depth data for indoor
/// mapping applications", Sensors 12(2):1437, eqs. 1–7):
///  - Gaussian noise in disparity: σ_z = z²/(f·b) · σ_d grows with the square of the depth (their
///    eq. 7); they measure a random error from a few mm up to about 4 cm at the 5 m maximum range.
///  - Disparity quantised to 1/8 pixel (the raw 11-bit disparity counts eighths of a pixel, as in
///    docs/lcm_interface.md's z = 8·f·b / (offset − d)); the depth step z²/(8·f·b) is ~7 cm at 5 m,
///    matching their "point spacing in depth reaches 7 cm at 5 m".
///  - No return outside [min_range, max_range] (the projected pattern is lost beyond a few metres
///    and the IR camera cannot resolve it closer than ~0.5 m), none at grazing incidence (the
///    speckle smears along the surface), and a fraction of random holes (specular or dark spots).
/// Not modelled: the projector's shadow next to occluding edges, and lateral smoothing.
#include <cstdint>
#include <string>

#include "raymcl/random.hpp"

namespace raymcl {

enum class DepthNoiseMode {
  kNone,    ///< Exact depth of every hit (rounded to mm by apply()): no noise, ranges or holes.
  kKinect,  ///< The structured-light model above.
};

/// Parses "none" or "kinect"; throws std::invalid_argument otherwise.
DepthNoiseMode parse_depth_noise_mode(const std::string& text);

/// Indices [0, kKinectNoiseRowStreams) of the (seed, frame, index, kSimulator) random streams are
/// the image rows of KinectNoise::apply; other simulator streams use indices above.
inline constexpr std::uint64_t kKinectNoiseRowStreams = std::uint64_t{1} << 32;

struct KinectNoiseParams {
  DepthNoiseMode mode = DepthNoiseMode::kKinect;  ///< kNone turns every other parameter off.
  double focal_px = 576.0976;  ///< IR camera focal length f (pixels) in d = f·b/z
                               ///< (docs/lcm_interface.md default).
  double baseline_m =
      0.07214;  ///< Projector–camera baseline b (m) (docs/lcm_interface.md default).
  double disparity_sigma_px = 0.055;  ///< σ_d of the Gaussian disparity noise (pixels): with the
                                      ///< quantisation below, σ_z = 4.0 cm at 5 m (K&E 2012).
  double disparity_step_px = 0.125;   ///< Disparity quantum (pixels), 1/8 as in the raw 11-bit
                                      ///< disparity; 0 = no quantisation.
  double min_range_m = 0.5;           ///< Nearer surfaces give no return (Kinect v1 near limit).
  double max_range_m =
      8.0;  ///< Farther surfaces give no return; docs/measurement_model.md's d_max.
  double max_incidence_deg = 80.0;  ///< No return where the angle between the ray and the surface
                                    ///< normal exceeds this (degrees; 90 = never drop).
  double hole_fraction =
      0.01;                ///< Probability that a pixel gives no return regardless of geometry.
  std::uint64_t seed = 0;  ///< Keys the random streams (with the frame and the row).
};

/// The model, validated once. Thread-safe; deterministic: the noise of pixel (u, v) in frame f
/// depends only on (seed, f, v, u) and the exact depth, never on threads or other pixels.
class KinectNoise {
 public:
  /// Throws std::invalid_argument naming the bad parameter (f, b > 0; σ_d, step ≥ 0;
  /// 0 ≤ min_range < max_range; 0 ≤ max_incidence ≤ 90; 0 ≤ hole_fraction ≤ 1).
  explicit KinectNoise(const KinectNoiseParams& params = {});

  /// One measurement of a surface at exact optical depth `depth_m` (+inf/NaN = miss) seen with
  /// incidence cosine `incidence_cos`, drawing one uniform and then one standard normal (by the
  /// ziggurat method) from `rng` whatever the outcome (kinect mode; none draws nothing). Returns
  /// the measured depth (m), or 0 for no return.
  double sample_depth_m(double depth_m, double incidence_cos, RandomStream& rng) const;

  /// A whole image: exact depths (m) and incidence cosines, row-major width × height, into
  /// uint16 millimetres (0 = no return, also for depths beyond 65.535 m). Row v draws from
  /// RandomStream(seed, frame, v, kSimulator); rows run in parallel.
  void apply(const float* depth_m, const float* incidence_cos, int width, int height,
             std::uint64_t frame, std::uint16_t* depth_mm) const;

  /// Disparity (pixels) of a surface at depth z: f·b/z.
  double disparity_px(double depth_m) const { return fb_ / depth_m; }
  /// Depth between neighbouring disparity quanta at depth z (m): z²·step/(f·b), first order.
  double depth_step_m(double depth_m) const;
  /// First-order σ of the measured depth at z (m): z²/(f·b)·sqrt(σ_d² + step²/12), the Gaussian
  /// noise plus the uniform quantisation error it dithers.
  double depth_sigma_m(double depth_m) const;

  const KinectNoiseParams& params() const { return params_; }

 private:
  KinectNoiseParams params_;
  double fb_ = 0.0;                 ///< f·b (pixel·m).
  double min_incidence_cos_ = 0.0;  ///< cos(max_incidence).
};

}  // namespace raymcl
