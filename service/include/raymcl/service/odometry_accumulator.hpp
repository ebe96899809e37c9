#pragma once
/// \file odometry_accumulator.hpp
/// Collects visual-odometry increments (fovis.update_t on KINECT_REL_ODOMETRY,
/// docs/lcm_interface.md) and hands the filter the delta between two depth frames it processes
/// (docs/filter.md "Prediction").
///
/// A fovis update is the motion T_prev_curr (optical frame: it maps points of the camera at
/// `timestamp` into the camera at `prev_timestamp`) between two of the VO's own frames. The
/// localizer may skip frames (it processes only the newest, README.md "Programs"), so the delta
/// from depth frame t_prev to t_curr is the product of the chain of updates (t_prev, t1] (t1, t2] …
/// (tk, t_curr]. If any link is missing or not ESTIMATE_VALID there is no delta and the filter
/// falls back to constant velocity.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "raymcl/motion_model.hpp"
#include "raymcl/service/reason_counter.hpp"
#include "raymcl/service/rejection.hpp"

namespace fovis {
class update_t;
}

namespace raymcl::service {

struct OdometryAccumulatorConfig {
  std::size_t max_updates = 512;       ///< Stored updates; the oldest is dropped beyond
                                       ///< this (≈17 s of 30 Hz VO).
  double quaternion_tolerance = 1e-2;  ///< | ‖q‖ − 1 | up to this is renormalised; beyond
                                       ///< it the update is rejected ("bad_quaternion").
  std::int64_t link_tolerance_us = 0;  ///< Slack when matching a link's prev_timestamp to
                                       ///< the previous timestamp (VO and depth share frame
                                       ///< stamps, so 0 = exact).
  double covariance_symmetry_tolerance = 1e-6;  ///< |Σij − Σji| allowed, relative to max |Σ|.
  double covariance_psd_tolerance = 1e-9;       ///< Smallest eigenvalue allowed down to
                                                ///< −tolerance × max |Σ| (rounding).
  double max_covariance = 1e4;  ///< Largest |Σij| accepted (m², rad²; σ = 100 m or rad per VO
                                ///< step): a larger, still finite one would throw the particles
                                ///< beyond float range (found by tests/fuzz/fuzz_bus_pipeline).
  bool interpolate_within_updates = false;  ///< compose() may start or end inside an update,
                                            ///< taking the fraction of its motion at constant
                                            ///< velocity (a rig: frames between VO stamps;
                                            ///< docs/filter.md "Several cameras"). Off: ends
                                            ///< must be update stamps.
};

/// Outcome of add().
enum class OdometryAddResult {
  kAccepted,  ///< Stored.
  kNotValid,  ///< estimate_status != ESTIMATE_VALID: counted, not stored, not an error.
  kRejected,  ///< Malformed or out of sequence: counted by reason, not stored.
};

/// Not thread-safe: the daemon calls it from its LCM handling thread.
class OdometryAccumulator {
 public:
  explicit OdometryAccumulator(OdometryAccumulatorConfig config = {});

  /// Stores one update. Rejection reasons (counted in rejections()):
  /// "non_finite" (NaN/inf translation or rotation), "bad_quaternion" (far from unit norm),
  /// "backwards" (timestamp ≤ prev_timestamp), "duplicate" (same interval as a stored one),
  /// "out_of_order" (starts before the newest stored update ends), "stale" (ends at or before
  /// the last frame consumed). A covariance that is not finite, symmetric, positive
  /// semi-definite and within max_covariance is dropped (the update is kept without it; counted by
  /// covariance_dropped()).
  OdometryAddResult add(const fovis::update_t& msg, Rejection* why = nullptr);

  /// The composed delta T_prev_curr over (t_prev, t_curr], or nothing when the interval is not
  /// covered by an unbroken chain of stored valid updates (or t_curr ≤ t_prev). The covariance
  /// is propagated to first order through the chain when every link has one, else absent.
  std::optional<Odometry> compose(std::int64_t t_prev, std::int64_t t_curr) const;

  /// Marks frame t_curr as processed: drops updates ending at or before it; later updates that
  /// end at or before it are "stale".
  void consume(std::int64_t t_curr);

  /// compose() then consume(t_curr): what the pipeline calls once per processed frame.
  std::optional<Odometry> take(std::int64_t t_prev, std::int64_t t_curr);

  /// Forgets stored updates and the consumed-frame mark (e.g. on re-initialisation or a log
  /// jump); counters are kept.
  void reset();

  std::size_t size() const { return updates_.size(); }
  std::int64_t accepted() const { return accepted_; }
  std::int64_t not_valid() const { return not_valid_; }
  std::int64_t rejected() const { return rejections_.total(); }
  std::int64_t covariance_dropped() const { return covariance_dropped_; }
  std::int64_t evicted() const { return evicted_; }  ///< Dropped by the max_updates cap.
  const ReasonCounter& rejections() const { return rejections_; }
  const OdometryAccumulatorConfig& config() const { return config_; }

 private:
  struct Update {
    std::int64_t prev_timestamp;
    std::int64_t timestamp;
    Odometry delta;
  };

  OdometryAddResult reject(Reason reason, std::string message, Rejection* why);
  bool links(std::int64_t a, std::int64_t b) const;
  std::optional<Odometry> compose_interpolated(std::int64_t t_prev, std::int64_t t_curr) const;

  OdometryAccumulatorConfig config_;
  std::deque<Update> updates_;            ///< Sorted by timestamp, non-overlapping.
  std::optional<std::int64_t> consumed_;  ///< Last frame time passed to consume().
  ReasonCounter rejections_;
  std::int64_t accepted_ = 0;
  std::int64_t not_valid_ = 0;
  std::int64_t covariance_dropped_ = 0;
  std::int64_t evicted_ = 0;
};

/// True when a 6×6 matrix is finite, symmetric and positive semi-definite within the tolerances
/// of `config` (exposed for the daemon's other covariance inputs, e.g. raymcl.init_t).
bool valid_covariance(const Matrix6d& covariance, const OdometryAccumulatorConfig& config = {});

}  // namespace raymcl::service
