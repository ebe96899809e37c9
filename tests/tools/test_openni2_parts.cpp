// The OpenNI2 driver's device-independent parts (tools/openni2): device time → utime, --rate
// throttling, depth/colour pairing.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "frame_pairer.hpp"
#include "rate_throttle.hpp"
#include "timestamp_mapper.hpp"

namespace {

using namespace raymcl::openni2;

TEST(TimestampMapper, KeepsDeviceSpacingFromTheBase) {
  TimestampMapper m(33'333);
  EXPECT_EQ(m.map(33'000, 1'000'000'000), 1'000'000'000);
  EXPECT_EQ(m.map(66'000, 5), 1'000'033'000);  // the base is used once
  EXPECT_EQ(m.map(99'000, 5), 1'000'066'000);
  EXPECT_EQ(m.discontinuities(), 0);
}

TEST(TimestampMapper, BridgesStepsBackAndJumps) {
  TimestampMapper m(33'333, 1'000'000);
  const std::int64_t t0 = m.map(500'000, 0);
  const std::int64_t t1 = m.map(0, 0);          // a recording looped: back to its start
  const std::int64_t t2 = m.map(0, 0);          // the same stamp twice
  const std::int64_t t3 = m.map(9'000'000, 0);  // a 9 s jump (device reset)
  const std::int64_t t4 = m.map(9'033'000, 0);
  EXPECT_EQ(t1 - t0, 33'333);
  EXPECT_EQ(t2 - t1, 33'333);
  EXPECT_EQ(t3 - t2, 33'333);
  EXPECT_EQ(t4 - t3, 33'000);
  EXPECT_EQ(m.discontinuities(), 3);
}

std::vector<std::int64_t> passed(double rate_hz, double device_hz, int frames) {
  RateThrottle throttle(rate_hz);
  std::vector<std::int64_t> out;
  for (int k = 0; k < frames; ++k) {
    const auto t = static_cast<std::int64_t>(k * 1e6 / device_hz);
    if (throttle.accept(t)) out.push_back(t);
  }
  return out;
}

TEST(RateThrottle, PassesTheAverageRate) {
  EXPECT_EQ(passed(0.0, 30.0, 90).size(), 90u);
  EXPECT_EQ(passed(10.0, 30.0, 90).size(), 30u);
  EXPECT_EQ(passed(15.0, 30.0, 90).size(), 45u);
  const auto twenty = passed(20.0, 30.0, 90);  // not a divisor of 30: two frames in three
  EXPECT_NEAR(static_cast<double>(twenty.size()), 60.0, 1.0);
  EXPECT_EQ(passed(60.0, 30.0, 90).size(), 90u);  // faster than the device: everything
}

TEST(RateThrottle, DoesNotBurstAfterAGap) {
  RateThrottle throttle(10.0);
  EXPECT_TRUE(throttle.accept(0));
  EXPECT_TRUE(throttle.accept(5'000'000));   // 5 s later
  EXPECT_FALSE(throttle.accept(5'033'000));  // not a burst to repay the gap
  EXPECT_TRUE(throttle.accept(5'100'000));
}

DepthFrame depth(std::uint64_t t) {
  DepthFrame d;
  d.device_us = t;
  d.width = d.height = 1;
  d.depth_mm = {static_cast<std::uint16_t>(t / 1000)};
  return d;
}
ColourFrame colour(std::uint64_t t) {
  ColourFrame c;
  c.device_us = t;
  c.width = c.height = 1;
  c.rgb = {1, 2, 3};
  return c;
}

TEST(FramePairer, PairsInEitherArrivalOrder) {
  FramePairer p(true, 16'000);
  EXPECT_TRUE(p.add_depth(depth(33'000)).empty());  // waits for its colour
  auto out = p.add_colour(colour(33'000));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].has_colour);
  EXPECT_TRUE(p.add_colour(colour(66'000)).empty());  // colour first this time
  out = p.add_depth(depth(66'000));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].has_colour);
  EXPECT_EQ(out[0].colour.device_us, 66'000u);
}

TEST(FramePairer, GivesUpWhenColourMovesPast) {
  FramePairer p(true, 16'000);
  EXPECT_TRUE(p.add_depth(depth(33'000)).empty());
  const auto out = p.add_colour(colour(99'000));  // the colour of 33 ms never came
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].has_colour);
  EXPECT_EQ(out[0].depth.device_us, 33'000u);
}

TEST(FramePairer, DepthOnlyAndBoundedLatency) {
  FramePairer none(false, 16'000);
  EXPECT_EQ(none.add_depth(depth(1)).size(), 1u);
  FramePairer p(true, 16'000, 2);
  EXPECT_TRUE(p.add_depth(depth(33'000)).empty());
  EXPECT_TRUE(p.add_depth(depth(66'000)).empty());
  const auto out = p.add_depth(depth(99'000));  // colour stream silent: oldest goes out bare
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].depth.device_us, 33'000u);
  const auto rest = p.flush();
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[1].depth.device_us, 99'000u);
}

TEST(FramePairer, OrderIsKept) {
  FramePairer p(true, 16'000);
  std::vector<std::uint64_t> seen;
  const auto take = [&](std::vector<PairedFrame> v) {
    for (auto& f : v) seen.push_back(f.depth.device_us);
  };
  take(p.add_depth(depth(33'000)));
  take(p.add_depth(depth(66'000)));
  take(p.add_colour(colour(66'000)));  // pairs 66; 33 then has no chance: out first
  take(p.add_colour(colour(99'000)));
  take(p.add_depth(depth(99'000)));
  take(p.flush());
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{33'000, 66'000, 99'000}));
}

}  // namespace
