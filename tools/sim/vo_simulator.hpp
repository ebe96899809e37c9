#pragma once
/// \file vo_simulator.hpp
/// Simulated visual odometry (fovis.update_t, docs/lcm_interface.md): the camera motion between
/// consecutive frames, T_prev_curr in the optical frame, with random-walk noise, a slow systematic
/// bias (scale error and heading drift, as VO typically drifts), random dropouts and dropout
/// bursts.
///
/// The noise is rate-independent: each axis gets N(0, σ²·dt) for a step of dt seconds, so over
/// one second of motion its error has σ whatever the frame rate (a 30 Hz VO is not three times
/// noisier per second than a 10 Hz one); the drift is per metre travelled. The defaults equal the
/// former per-step values at 10 Hz (5 mm and 0.2° per 0.1 s step).
#include <cstdint>
#include <optional>
#include <vector>

#include "fovis/update_t.hpp"
#include "raymcl/pose.hpp"
#include "vo_dropout_bursts.hpp"

namespace raymcl::sim {

/// What a dropped-out VO update looks like on the bus.
enum class DropoutStyle {
  kMissing,  ///< Not published at all.
  kInvalid,  ///< Published with an identity delta and a status other than ESTIMATE_VALID.
};

struct VoNoiseOptions {
  bool enabled = true;           ///< false with --no-vo: no VO message at all (a camera alone).
  double sigma_trans_m = 0.016;  ///< --vo-noise-trans: σ of each translation axis over one
                                 ///< second (m/√s; 0.016 ≈ 5 mm per 0.1 s step), current
                                 ///< camera frame.
  double sigma_rot_rad = 0.63 * M_PI / 180.0;  ///< --vo-noise-rot: σ of each rotation axis over
                                               ///< one second (rad/√s; 0.63 deg/√s ≈ 0.2° per
                                               ///< 0.1 s step).
  double drift_scale = 0.0;  ///< --vo-drift S: translation scale bias, every step reads (1 + S)
                             ///< times too long (0).
  double drift_yaw_rad_per_m = 0.0;  ///< --vo-drift S,Y: heading bias, a turn about the camera's
                                     ///< up axis (optical −Y) per metre travelled (rad/m; 0).
  double dropout = 0.0;              ///< --vo-dropout: probability that an update drops out (0).
  VoBurstOptions bursts;             ///< --vo-dropout-burst S[,E]: bursts of dropout (none).
  DropoutStyle dropout_style = DropoutStyle::kInvalid;  ///< --vo-dropout-status: a dropped
                                                        ///< update is missing or invalid.
  std::int8_t dropout_status =
      fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES;  ///< Status of
                                                        ///< an invalid one.
  std::uint64_t seed = 1;                               ///< Keys the per-frame streams (--seed).
};

class VoSimulator {
 public:
  /// `bursts` (schedule_vo_bursts) are the dropout bursts of the run. Throws
  /// std::invalid_argument for negative σ or a dropout outside [0, 1].
  explicit VoSimulator(const VoNoiseOptions& options, std::vector<VoBurst> bursts = {});

  /// The update published after frame `frame` (≥ 1) at `utime` for the camera motion
  /// T_prev_curr since `prev_utime` (the true T_map_prev⁻¹·T_map_curr, or what the VO is to
  /// believe it was), perturbed on the right, T_prev_curr·exp(ξ) with ξ = bias + N(0, dt·
  /// diag(σ_t² I, σ_r² I)) in the current camera frame — the convention the localizer's
  /// OdometryAccumulator composes. The covariance is that diagonal (the bias is systematic, so
  /// not in it). Nothing when VO is disabled or the update is missing; a dropped-out invalid
  /// update carries an identity delta and no covariance. Draws come from
  /// RandomStream(seed, frame, kVoStream, kSimulator): independent of everything else.
  std::optional<fovis::update_t> update(std::uint64_t frame, std::int64_t prev_utime,
                                        std::int64_t utime, const Pose3d& T_prev_curr) const;

  /// The noisy delta alone (what update() publishes when the update is valid), dt seconds apart.
  Pose3d noisy_delta(std::uint64_t frame, const Pose3d& T_prev_curr, double dt) const;

 private:
  VoNoiseOptions options_;
  std::vector<VoBurst> bursts_;
};

}  // namespace raymcl::sim
