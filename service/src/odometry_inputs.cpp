#include "raymcl/service/odometry_inputs.hpp"

#include <algorithm>
#include <utility>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace raymcl::service {

const char* odometry_type_name(OdometryType type) {
  switch (type) {
    case OdometryType::kAuto:
      return "auto";
    case OdometryType::kFovis:
      return "fovis";
    case OdometryType::kPose:
      return "pose";
  }
  return "auto";
}

std::optional<OdometryType> parse_odometry_type(const std::string& text) {
  for (OdometryType t : {OdometryType::kAuto, OdometryType::kFovis, OdometryType::kPose})
    if (text == odometry_type_name(t)) return t;
  return std::nullopt;
}

std::vector<OdometryInputConfig> effective_odometry_inputs(
    const std::vector<OdometryInputConfig>& configured, const std::string& legacy_channel) {
  if (!configured.empty()) return configured;
  OdometryInputConfig vo;
  vo.channel = legacy_channel;
  vo.type = OdometryType::kFovis;
  return {vo};
}

std::optional<OdometryType> odometry_message_type(const void* data, std::size_t size) {
  const std::optional<std::uint64_t> hash = message_fingerprint(data, size);
  if (hash == static_cast<std::uint64_t>(fovis::update_t::getHash())) return OdometryType::kFovis;
  if (hash == static_cast<std::uint64_t>(bot_core::pose_t::getHash())) return OdometryType::kPose;
  return std::nullopt;
}

OdometryInputs::OdometryInputs(std::vector<OdometryInputConfig> inputs,
                               const OdometryAccumulatorConfig& vo) {
  if (inputs.empty()) inputs.resize(1);  // Never empty: the primary always exists.
  inputs_.reserve(inputs.size());
  for (OdometryInputConfig& c : inputs) {
    Input input{c, OdometryAccumulator(vo), PoseOdometry(c.pose), std::nullopt, false};
    inputs_.push_back(std::move(input));
  }
}

int OdometryInputs::index(const std::string& channel) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].config.channel == channel) return static_cast<int>(i);
  return -1;
}

void OdometryInputs::heard(Input& input, std::int64_t utime) {
  input.ever_heard = true;
  if (!input.heard_until || utime > *input.heard_until) input.heard_until = utime;
}

OdometryAddResult OdometryInputs::add(std::size_t i, const fovis::update_t& msg, Rejection* why) {
  Input& input = inputs_.at(i);
  Rejection local;
  Rejection& refusal = why ? *why : local;
  const OdometryAddResult result = input.vo.add(msg, &refusal);
  if (result == OdometryAddResult::kRejected && refusal.reason == Reason::kStale && i > 0) {
    // A fallback input's update that came after its frame was processed with an earlier input's
    // delta: expected (VO publishes after the frame), no fault; it has spoken up to its time.
    heard(input, msg.timestamp);
    refusal = {};
    return OdometryAddResult::kNotValid;
  }
  // Valid or not, the VO has spoken up to its timestamp: a frame waiting for it need not wait.
  if (result != OdometryAddResult::kRejected) heard(input, msg.timestamp);
  return result;
}

PoseAddResult OdometryInputs::add(std::size_t i, const bot_core::pose_t& msg, Rejection* why) {
  Input& input = inputs_.at(i);
  const PoseAddResult result = input.poses.add(msg, why);
  if (result != PoseAddResult::kRejected) heard(input, msg.utime);
  return result;
}

std::optional<Odometry> OdometryInputs::body_delta(const Input& input, std::int64_t t_prev,
                                                   std::int64_t t_curr,
                                                   const Pose3d& T_body_cam) const {
  // VO measures the camera's motion: the filter moves bodies (docs/frames.md). A pose stream
  // is the body's own.
  if (std::optional<Odometry> vo = input.vo.compose(t_prev, t_curr))
    return camera_to_body_odometry(*vo, T_body_cam);
  return input.poses.delta(t_prev, t_curr);
}

bool OdometryInputs::ready(std::int64_t t_prev, std::int64_t t_curr) const {
  const bool any_heard =
      std::any_of(inputs_.begin(), inputs_.end(), [](const Input& in) { return in.ever_heard; });
  for (const Input& input : inputs_) {
    if (any_heard && !input.ever_heard) continue;
    if (input.vo.compose(t_prev, t_curr) || input.poses.delta(t_prev, t_curr)) return true;
    if (!input.heard_until || *input.heard_until < t_curr) return false;  // may still come
  }
  return true;  // every input has spoken up to t_curr without a delta
}

TakenOdometry OdometryInputs::take(std::int64_t t_prev, std::int64_t t_curr,
                                   const Pose3d& T_body_cam) {
  TakenOdometry taken;
  for (std::size_t i = 0; i < inputs_.size() && !taken.body_delta; ++i) {
    taken.body_delta = body_delta(inputs_[i], t_prev, t_curr, T_body_cam);
    if (taken.body_delta) taken.input = static_cast<int>(i);
  }
  consume(t_curr);
  return taken;
}

void OdometryInputs::consume(std::int64_t t_curr) {
  for (Input& input : inputs_) {
    input.vo.consume(t_curr);
    input.poses.consume(t_curr);
  }
}

void OdometryInputs::reset() {
  for (Input& input : inputs_) {
    input.vo.reset();
    input.poses.reset();
    input.heard_until.reset();
  }
}

}  // namespace raymcl::service
