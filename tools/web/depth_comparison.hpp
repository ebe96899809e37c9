#pragma once
/// \file depth_comparison.hpp
/// The page's picture of the measurement model: a frame's depth decimated to the likelihood's
/// W×H exactly as the filter decimates it, beside the W×H image ray-cast from the estimate
/// (core's DecimatedCamera and RayCaster, at the config's intrinsics and T_body_cam).
#include <cstdint>
#include <optional>
#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/map.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/ray_caster.hpp"
#include "raymcl/service/depth_image.hpp"
#include "refusal.hpp"

namespace raymcl::web {

/// One measured / simulated pair, row-major W×H optical depths in metres.
struct DepthPair {
  std::int64_t utime = 0;          ///< The frame's time (µs).
  int width = 0;                   ///< W.
  int height = 0;                  ///< H.
  std::vector<float> measured_m;   ///< NaN: no valid return in the pixel's window.
  std::vector<float> simulated_m;  ///< +inf: no hit within d_max; empty: no estimate yet.
};

class DepthComparison {
 public:
  /// `map` must outlive this object. d_min, d_max: the likelihood's valid depth range (m).
  DepthComparison(const Map& map, const Intrinsics& intrinsics, const DecimationOptions& decimation,
                  double d_min, double d_max, const Pose3d& T_body_cam);

  /// The decimated measured image of a full-resolution frame; nothing (reason "wrong_size") when
  /// the frame is not the configured intrinsics' size.
  std::optional<std::vector<float>> measure(const service::DepthImage& frame, Refusal& why) const;
  /// The W×H image ray-cast from the camera of body pose T_map_body.
  std::vector<float> simulate(const Pose3d& T_map_body) const;

  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }
  double d_min() const { return d_min_; }
  double d_max() const { return d_max_; }

 private:
  DecimatedCamera camera_;
  RayCaster caster_;
  double d_min_, d_max_;
  Pose3d T_body_cam_;
};

}  // namespace raymcl::web
