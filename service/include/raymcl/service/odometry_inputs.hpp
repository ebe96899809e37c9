#pragma once
/// \file odometry_inputs.hpp
/// The odometry inputs of the pipeline (docs/lcm_interface.md "Odometry inputs"): a list of
/// channels in priority order, each carrying fovis.update_t VO deltas (camera frame, chained by
/// OdometryAccumulator) or bot_core.pose_t body poses of a wheel/IMU estimator (interpolated by
/// PoseOdometry), told apart by the LCM fingerprint of each message. For each frame interval the
/// first input (the primary) that has a delta is used; the next one when it has none.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/motion_model.hpp"
#include "raymcl/service/odometry_accumulator.hpp"
#include "raymcl/service/pose_odometry.hpp"

namespace raymcl::service {

/// What a channel of an odometry input carries.
enum class OdometryType {
  kAuto,   ///< Either, told by each message's fingerprint.
  kFovis,  ///< fovis.update_t only.
  kPose,   ///< bot_core.pose_t only.
};

/// "auto", "fovis", "pose"; and back (nothing for another word).
const char* odometry_type_name(OdometryType type);
std::optional<OdometryType> parse_odometry_type(const std::string& text);

struct OdometryInputConfig {
  std::string channel;                      ///< LCM channel (required in a list entry).
  OdometryType type = OdometryType::kAuto;  ///< Message type (auto: by fingerprint).
  PoseOdometryConfig pose;                  ///< For bot_core.pose_t messages: buffer, jump
                                            ///< limits and noise per metre / radian.
};

/// The inputs in priority order: `configured` (the `odometry:` list or --odometry-channel), or,
/// when it is empty, fovis.update_t on `legacy_channel` (lcm.channels.odometry), as before
/// odometry lists existed.
std::vector<OdometryInputConfig> effective_odometry_inputs(
    const std::vector<OdometryInputConfig>& configured, const std::string& legacy_channel);

/// The type of an encoded LCM message by its first 8 bytes (the fingerprint, T::getHash()):
/// kFovis, kPose, or nothing (another type, or shorter than 8 bytes).
std::optional<OdometryType> odometry_message_type(const void* data, std::size_t size);

/// One odometry delta handed to the filter.
struct TakenOdometry {
  std::optional<Odometry> body_delta;  ///< T_prev_curr of the body, or nothing.
  int input = -1;                      ///< Index of the input it came from (-1: none).
};

/// The stores of every input. Not thread-safe (the daemon's filter thread owns it).
class OdometryInputs {
 public:
  OdometryInputs(std::vector<OdometryInputConfig> inputs, const OdometryAccumulatorConfig& vo);

  /// Index of the input on `channel`, or -1.
  int index(const std::string& channel) const;
  std::size_t size() const { return inputs_.size(); }
  const OdometryInputConfig& config(std::size_t i) const { return inputs_[i].config; }
  /// The primary's channel (the first input's).
  const std::string& primary_channel() const { return inputs_.front().config.channel; }

  /// Stores a VO update / a pose on input i (see OdometryAccumulator::add, PoseOdometry::add).
  /// A fallback input's (i > 0) VO update that ends at or before a frame already processed is no
  /// fault (the frame went with an earlier input's delta): kNotValid, not "stale".
  OdometryAddResult add(std::size_t i, const fovis::update_t& msg, Rejection* why);
  PoseAddResult add(std::size_t i, const bot_core::pose_t& msg, Rejection* why);

  /// True when processing frame t_curr now loses nothing: an input has its delta over
  /// (t_prev, t_curr] and every input before it has spoken up to t_curr (so it has none), or
  /// every input has spoken up to t_curr. Inputs never heard are left out while another one has
  /// been heard.
  bool ready(std::int64_t t_prev, std::int64_t t_curr) const;

  /// The body delta over (t_prev, t_curr] of the first input that has one (VO deltas made body
  /// deltas with T_body_cam), then every input consumes t_curr.
  TakenOdometry take(std::int64_t t_prev, std::int64_t t_curr, const Pose3d& T_body_cam);
  /// Every input drops what frame t_curr no longer needs.
  void consume(std::int64_t t_curr);
  /// Forgets stored deltas and poses and what was heard (re-initialisation); counters stay.
  void reset();

  const OdometryAccumulator& vo(std::size_t i) const { return inputs_[i].vo; }
  const PoseOdometry& poses(std::size_t i) const { return inputs_[i].poses; }

 private:
  struct Input {
    OdometryInputConfig config;
    OdometryAccumulator vo;
    PoseOdometry poses;
    std::optional<std::int64_t> heard_until;  ///< Latest time the input has spoken up to.
    bool ever_heard = false;                  ///< Any message stored, ever.
  };
  std::optional<Odometry> body_delta(const Input& input, std::int64_t t_prev, std::int64_t t_curr,
                                     const Pose3d& T_body_cam) const;
  void heard(Input& input, std::int64_t utime);

  std::vector<Input> inputs_;
};

}  // namespace raymcl::service
