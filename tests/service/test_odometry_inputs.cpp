// Odometry inputs: a list of channels in priority order whose messages are fovis.update_t or
// bot_core.pose_t, told apart by fingerprint (configured in test_localizer_config); the
// primary's delta is used, the next input's when it has none, else
// constant velocity; pose-stream faults are counted on the service's books.
#include <gtest/gtest.h>

#include <cmath>

#include "localizer_test_support.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/odometry_inputs.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::encoded;
using raymcl::test::flat_frame;
using raymcl::test::room_config;
using raymcl::test::vo_update;

namespace {

const std::string kFrame = "KINECT_FRAME";
const std::string kVo = "KINECT_REL_ODOMETRY";
const std::string kWheel = "POSE_BODY";

/// A level body pose at x metres along the odom x axis.
bot_core::pose_t pose_at_x(std::int64_t utime, double x) {
  bot_core::pose_t m{};
  m.utime = utime;
  m.pos[0] = x;
  m.orientation[0] = 1.0;
  return m;
}

OdometryInputConfig input(const std::string& channel, OdometryType type = OdometryType::kAuto) {
  OdometryInputConfig in;
  in.channel = channel;
  in.type = type;
  return in;
}

TEST(OdometryInputs, MessagesAreToldApartByFingerprint) {
  const auto pose_bytes = encoded(pose_at_x(1, 0.5));
  const auto vo_bytes = encoded(vo_update(1, 2, 0.1));
  raymcl::status_t status{};
  const auto status_bytes = encoded(status);
  EXPECT_EQ(odometry_message_type(pose_bytes.data(), pose_bytes.size()), OdometryType::kPose);
  EXPECT_EQ(odometry_message_type(vo_bytes.data(), vo_bytes.size()), OdometryType::kFovis);
  EXPECT_FALSE(odometry_message_type(status_bytes.data(), status_bytes.size()));
  EXPECT_FALSE(odometry_message_type(pose_bytes.data(), 7));

  // One channel listed as auto decodes both; the legacy VO channel stays fovis.update_t only.
  LocalizerConfig config = room_config();
  config.odometry_inputs = {input(kWheel)};
  const BusDecoder decoder(config);
  EXPECT_TRUE(decoder.subscribed(kWheel));
  const BusInput as_pose = decoder.decode(kWheel, pose_bytes.data(), pose_bytes.size());
  ASSERT_TRUE(std::holds_alternative<bot_core::pose_t>(as_pose));
  EXPECT_EQ(std::get<bot_core::pose_t>(as_pose).pos[0], 0.5);
  const BusInput as_vo = decoder.decode(kWheel, vo_bytes.data(), vo_bytes.size());
  ASSERT_TRUE(std::holds_alternative<fovis::update_t>(as_vo));
  const BusInput other = decoder.decode(kWheel, status_bytes.data(), status_bytes.size());
  ASSERT_TRUE(std::holds_alternative<Rejection>(other));
  EXPECT_EQ(std::get<Rejection>(other).reason, Reason::kBadHash);
  EXPECT_EQ(std::get<Rejection>(other).message,
            "POSE_BODY: fingerprint is neither fovis.update_t's nor bot_core.pose_t's (an "
            "odometry input)");
  const BusInput cut = decoder.decode(kWheel, pose_bytes.data(), 4);
  ASSERT_TRUE(std::holds_alternative<Rejection>(cut));
  EXPECT_EQ(std::get<Rejection>(cut).reason, Reason::kTruncated);
  // A channel typed `pose` refuses VO by its fingerprint.
  config.odometry_inputs = {input(kWheel, OdometryType::kPose)};
  const BusDecoder pose_only(config);
  const BusInput refused = pose_only.decode(kWheel, vo_bytes.data(), vo_bytes.size());
  ASSERT_TRUE(std::holds_alternative<Rejection>(refused));
  EXPECT_EQ(std::get<Rejection>(refused).reason, Reason::kBadHash);

  const BusDecoder legacy(room_config());
  EXPECT_FALSE(legacy.subscribed(kWheel));
  const BusInput legacy_pose = legacy.decode(kVo, pose_bytes.data(), pose_bytes.size());
  ASSERT_TRUE(std::holds_alternative<Rejection>(legacy_pose));
  EXPECT_EQ(std::get<Rejection>(legacy_pose).reason, Reason::kBadHash);
}

TEST(OdometryInputs, AFrameWaitsForThePrimaryThenTakesTheFirstDelta) {
  // VO primary, wheel poses second.
  OdometryInputs inputs({input(kVo, OdometryType::kFovis), input(kWheel, OdometryType::kPose)},
                        OdometryAccumulatorConfig{});
  const Pose3d T_body_cam = default_T_body_cam();
  const std::int64_t t0 = 1000000, t1 = 1100000, t2 = 1200000, t3 = 1300000;
  EXPECT_FALSE(inputs.ready(t0, t1));  // nothing heard yet: wait (for the VO, as ever)
  for (std::int64_t t = t0; t <= t3; t += 50000)
    inputs.add(1, pose_at_x(t, 1e-6 * (t - t0)), nullptr);
  // The VO has never spoken: it is left out, the wheel's delta will do.
  EXPECT_TRUE(inputs.ready(t0, t1));
  EXPECT_EQ(inputs.take(t0, t1, T_body_cam).input, 1);
  // Once the VO speaks, a frame waits for it although the wheel has its delta ...
  inputs.add(0, vo_update(t1, t2, 0.1), nullptr);
  EXPECT_TRUE(inputs.ready(t1, t2));
  const TakenOdometry vo = inputs.take(t1, t2, T_body_cam);
  EXPECT_EQ(vo.input, 0);
  ASSERT_TRUE(vo.body_delta);
  // (0.1 m along the optical z axis is 0.1 m along body x with the default mount.)
  EXPECT_NEAR(vo.body_delta->T_prev_curr.translation().x(), 0.1, 1e-12);
  EXPECT_FALSE(inputs.ready(t2, t3));
  // ... and when it has no estimate for the interval, the wheel's delta is taken.
  inputs.add(0, vo_update(t2, t3, 0.0, fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES), nullptr);
  EXPECT_TRUE(inputs.ready(t2, t3));
  const TakenOdometry wheel = inputs.take(t2, t3, T_body_cam);
  EXPECT_EQ(wheel.input, 1);
  ASSERT_TRUE(wheel.body_delta);
  EXPECT_NEAR(wheel.body_delta->T_prev_curr.translation().x(), 0.1, 1e-12);
  ASSERT_TRUE(wheel.body_delta->covariance);  // per-metre noise: 0.05² · 0.1 m
  EXPECT_NEAR((*wheel.body_delta->covariance)(0, 0), 0.05 * 0.05 * 0.1, 1e-15);
}

/// accept() then process_frame(), as a scheduler would.
std::optional<LocalizerOutput> feed(Localizer& loc, std::int64_t t) {
  auto frame = loc.accept(kFrame, BusInput{flat_frame(t, 64, 48, 1500)}, t);
  if (!frame) return std::nullopt;
  return loc.process_frame(*frame);
}

TEST(OdometryInputs, PrimaryThenSecondaryThenConstantVelocity) {
  LocalizerConfig config = room_config();
  config.odometry_inputs = {input(kWheel), input(kVo)};
  Localizer loc(config);
  const std::int64_t t0 = 1000000, period = 100000;
  // The wheel at 100 Hz, 0.5 m/s, not at the frame times (5 ms after them).
  std::int64_t wheel_t = t0 - 5000;
  const auto wheel_until = [&](std::int64_t t) {
    for (; wheel_t <= t; wheel_t += 10000)
      loc.accept(kWheel, BusInput{pose_at_x(wheel_t, 0.5e-6 * static_cast<double>(wheel_t - t0))},
                 wheel_t);
  };
  wheel_until(t0 + 5000);
  ASSERT_TRUE(feed(loc, t0));
  const std::int64_t t1 = t0 + period;
  wheel_until(t1 - 1000);
  EXPECT_FALSE(loc.odometry_ready(t1));  // the pose after t1 has not come yet
  wheel_until(t1 + 5000);
  EXPECT_TRUE(loc.odometry_ready(t1));
  loc.accept(kVo, BusInput{vo_update(t0, t1, 0.2)}, t1);  // the VO says 0.2 m: not used
  const auto first = feed(loc, t1);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->estimate.odometry_used);
  EXPECT_EQ(loc.last_odometry_input(), 0);

  // The wheel stream stops (its last pose at t1 + 5 ms); the VO covers (t1, t2]: used instead.
  const std::int64_t t2 = t1 + period;
  EXPECT_FALSE(loc.odometry_ready(t2));
  loc.accept(kVo, BusInput{vo_update(t1, t2, 0.05)}, t2);
  // The primary may still come: a scheduler waits lcm.odometry_wait_s (daemon) or until the
  // next frame (replay), then processes the frame with what there is.
  EXPECT_FALSE(loc.odometry_ready(t2));
  const auto second = feed(loc, t2);
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->estimate.odometry_used);
  EXPECT_EQ(loc.last_odometry_input(), 1);

  // Neither has the next interval: constant velocity.
  const std::int64_t t3 = t2 + period;
  const auto third = feed(loc, t3);
  ASSERT_TRUE(third);
  EXPECT_FALSE(third->estimate.odometry_used);
  EXPECT_EQ(loc.last_odometry_input(), -1);
  // The VO of (t2, t3] comes after its frame went without: no fault for a fallback input.
  loc.accept(kVo, BusInput{vo_update(t2, t3, 0.05)}, t3);
  EXPECT_EQ(loc.stats().odometry_received, 12 + 3);
  EXPECT_EQ(loc.stats().odometry_rejected, 0);
  EXPECT_EQ(loc.stats().reasons.count(Reason::kStale), 0);
}

TEST(OdometryInputs, PoseStreamFaultsAreCountedAndNamed) {
  LocalizerConfig config = room_config();
  config.odometry_inputs = {input(kWheel)};
  Localizer loc(config);
  const std::int64_t t0 = 1000000;
  loc.accept(kWheel, BusInput{pose_at_x(t0, 0.0)}, t0);
  ASSERT_TRUE(feed(loc, t0));
  loc.accept(kWheel, BusInput{pose_at_x(t0 + 10000, 0.01)}, t0 + 10000);
  loc.accept(kWheel, BusInput{pose_at_x(t0 + 10000, 0.01)}, t0 + 10000);  // duplicate
  bot_core::pose_t bad = pose_at_x(t0 + 20000, 0.02);
  bad.orientation[0] = 0.0;  // zero quaternion
  loc.accept(kWheel, BusInput{bad}, t0 + 20000);
  loc.accept(kWheel, BusInput{pose_at_x(t0 + 30000, 1.0)}, t0 + 30000);  // slip: 33 m/s
  loc.accept(kWheel, BusInput{pose_at_x(t0 + 40000, 1.01)}, t0 + 40000);
  loc.accept(kWheel, BusInput{pose_at_x(t0 + 200000, 1.10)}, t0 + 200000);
  const ServiceStats& s = loc.stats();
  EXPECT_EQ(s.odometry_received, 7);
  EXPECT_EQ(s.odometry_rejected, 3);
  EXPECT_EQ(s.reasons.count(Reason::kDuplicate), 1);
  EXPECT_EQ(s.reasons.count(Reason::kBadQuaternion), 1);
  EXPECT_EQ(s.reasons.count(Reason::kOdometryJump), 1);
  EXPECT_EQ(s.last_error.rfind("POSE_BODY: bot_core.pose_t at 1030000 us jumps 0.990 m", 0), 0u)
      << s.last_error;
  // The frame interval holding the slip falls back to constant velocity ...
  const auto across = feed(loc, t0 + 100000);
  ASSERT_TRUE(across);
  EXPECT_FALSE(across->estimate.odometry_used);
  // ... and the next one uses the stream again from its new origin.
  const auto after = feed(loc, t0 + 200000);
  ASSERT_TRUE(after);
  EXPECT_TRUE(after->estimate.odometry_used);
  // The status message carries the new reasons by name.
  bool found = false;
  for (const auto& [reason, count] : s.reasons.counts())
    if (name(reason) == "odometry_jump") found = count == 1;
  EXPECT_TRUE(found);
}

}  // namespace
