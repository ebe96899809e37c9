#pragma once
/// \file vo_simulator.hpp
/// Simulated visual odometry (fovis.update_t, SPEC §4): the true motion between consecutive
/// frames, T_prev_curr in the optical frame, with per-step Gaussian noise, a slow systematic
/// bias (scale error and heading drift, as VO typically drifts) and random dropouts.
#include <cstdint>
#include <optional>

#include "fovis/update_t.hpp"
#include "raymcl/pose.hpp"

namespace raymcl::sim {

/// What a dropped-out VO update looks like on the bus.
enum class DropoutStyle {
  kMissing,  ///< Not published at all.
  kInvalid,  ///< Published with an identity delta and a status other than ESTIMATE_VALID.
};

struct VoNoiseOptions {
  double sigma_trans_m = 0.005;     ///< Per-step σ of each translation axis (m), current camera frame.
  double sigma_rot_rad = 0.0035;    ///< Per-step σ of each rotation axis (rad), current camera frame.
  double drift_scale = 0.0;         ///< Translation scale bias: every step reads (1 + s) times too long.
  double drift_yaw_rad_per_m = 0.0;  ///< Heading bias: a turn about the camera's up axis (optical −Y)
                                     ///< of this much per metre travelled (rad/m).
  double dropout = 0.0;             ///< Probability that an update drops out.
  DropoutStyle dropout_style = DropoutStyle::kInvalid;  ///< Missing, or published as invalid.
  std::int8_t dropout_status = fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES;  ///< Status of an
                                                                                ///< invalid update.
  std::uint64_t seed = 1;           ///< Keys the per-frame streams.
};

class VoSimulator {
 public:
  /// Throws std::invalid_argument for negative σ or a dropout outside [0, 1].
  explicit VoSimulator(const VoNoiseOptions& options);

  /// The update published after frame `frame` (≥ 1): T_prev_curr = T_map_prev⁻¹·T_map_curr,
  /// perturbed on the right, T_prev_curr·exp(ξ) with ξ = bias + N(0, diag(σ_t² I, σ_r² I)) in
  /// the current camera frame — the convention the localizer's OdometryAccumulator composes.
  /// The covariance is that diagonal (the bias is systematic, so not in it). Nothing when the
  /// update is missing; a dropped-out invalid update carries an identity delta. Draws come from
  /// RandomStream(seed, frame, kVoStream, kSimulator): independent of everything else.
  std::optional<fovis::update_t> update(std::uint64_t frame, std::int64_t prev_utime, std::int64_t utime,
                                        const Pose3d& T_map_prev, const Pose3d& T_map_curr) const;

  /// The noisy delta alone (what update() publishes when the update is valid).
  Pose3d noisy_delta(std::uint64_t frame, const Pose3d& T_prev_curr) const;

 private:
  VoNoiseOptions options_;
};

}  // namespace raymcl::sim
