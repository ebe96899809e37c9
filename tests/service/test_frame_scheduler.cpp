// FrameScheduler in process: every frame of a log is processed, each when its VO is in (or the
// next frame comes); while no VO is on the input, at once; VO coming back is used at once.
#include <gtest/gtest.h>

#include <vector>

#include "localizer_test_support.hpp"
#include "raymcl/service/frame_scheduler.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::flat_frame;
using raymcl::test::room_config;
using raymcl::test::vo_update;

namespace {

const std::string kFrame = "KINECT_FRAME", kVo = "KINECT_REL_ODOMETRY";

struct Output {
  std::int64_t utime;
  std::int64_t event_utime;
  bool odometry_used;
};

struct Harness {
  explicit Harness(const LocalizerConfig& config = room_config())
      : localizer(config), scheduler(localizer, [this](const LocalizerOutput& out, std::int64_t t) {
          outputs.push_back({out.utime, t, out.estimate.odometry_used});
        }) {}
  /// A frame of time t, arriving at t.
  void frame(std::int64_t t) {
    scheduler.on_input(kFrame, BusInput{flat_frame(t, 64, 48, 1500)}, t);
  }
  /// The VO of (prev, curr], arriving at `at`.
  void vo(std::int64_t prev, std::int64_t curr, std::int64_t at) {
    scheduler.on_input(kVo, BusInput{vo_update(prev, curr, 0.01)}, at);
  }
  Localizer localizer;
  std::vector<Output> outputs;
  FrameScheduler scheduler;
};

TEST(FrameScheduler, AFrameWaitsForItsVo) {
  Harness h;
  h.frame(1000000);  // The first frame needs no VO.
  ASSERT_EQ(h.outputs.size(), 1u);
  h.frame(1100000);
  EXPECT_EQ(h.outputs.size(), 1u) << "processed before its VO came";
  h.vo(1000000, 1100000, 1105000);
  ASSERT_EQ(h.outputs.size(), 2u);
  EXPECT_EQ(h.outputs[1].utime, 1100000);
  EXPECT_EQ(h.outputs[1].event_utime, 1100000);  // The event time of the frame's own message.
  EXPECT_TRUE(h.outputs[1].odometry_used);
}

TEST(FrameScheduler, TheNextFrameReleasesAFrameWithoutItsVo) {
  Harness h;
  h.frame(1000000);
  h.frame(1100000);
  h.frame(1200000);  // No VO for (1.0, 1.1]: 1.1 goes without, 1.2 now waits.
  ASSERT_EQ(h.outputs.size(), 2u);
  EXPECT_EQ(h.outputs[1].utime, 1100000);
  EXPECT_FALSE(h.outputs[1].odometry_used);
  h.scheduler.finish();  // The end of the log: the waiting frame goes too.
  ASSERT_EQ(h.outputs.size(), 3u);
  EXPECT_EQ(h.outputs[2].utime, 1200000);
  EXPECT_EQ(h.localizer.stats().frames_processed, 3);
}

// 30 Hz frames and no VO: for the first odometry_absent_s each frame waits for the next one
// (VO may still come); after that each is processed on arrival. Then the VO comes back: the
// first frame whose VO can still be used waits for it and uses it.
TEST(FrameScheduler, WithoutVoFramesGoAtOnceAndVoComingBackIsUsedAtOnce) {
  Harness h;
  const std::int64_t period = 33333, t0 = 1000000;
  int on_arrival = 0;
  std::int64_t t = t0;
  for (int i = 0; i < 60; ++i, t += period) {
    const std::size_t before = h.outputs.size();
    h.frame(t);
    if (i > 0 && h.outputs.size() > before && h.outputs.back().utime == t) ++on_arrival;
  }
  // From 1 s after the first input on (frame 31: 31 × 33.333 ms), each frame goes on arrival.
  EXPECT_EQ(on_arrival, 60 - 31);
  EXPECT_EQ(h.localizer.stats().frames_processed, 60);
  // VO resumes as a live VO publishes it: the update ending at a frame just after that frame.
  const std::int64_t last = t - period;
  h.vo(last - period, last, last + 2000);  // Too late for its frame, already processed: stale.
  EXPECT_EQ(h.localizer.stats().reasons.count(Reason::kStale), 1);
  h.frame(t);
  EXPECT_EQ(h.outputs.back().utime, last) << "waits for its VO now";
  h.vo(last, t, t + 2000);
  ASSERT_EQ(h.outputs.back().utime, t);
  EXPECT_TRUE(h.outputs.back().odometry_used);
  for (int i = 0; i < 5; ++i) {
    const std::int64_t next = t + period;
    h.frame(next);
    h.vo(t, next, next + 2000);
    t = next;
    ASSERT_EQ(h.outputs.back().utime, t);
    EXPECT_TRUE(h.outputs.back().odometry_used) << i;
  }
  EXPECT_EQ(h.localizer.stats().frames_received, h.localizer.stats().frames_processed);
}

TEST(FrameScheduler, RawMessagesAreDecodedByThePipelinesDecoder) {
  Harness h;
  const auto good = test::frame_bytes(flat_frame(1000000, 64, 48, 1500));
  h.scheduler.on_message(kFrame, good.data(), good.size(), 1000000);
  const auto vo = test::encoded(vo_update(1000000, 1100000, 0.02));
  const auto next = test::frame_bytes(flat_frame(1100000, 64, 48, 1400));
  h.scheduler.on_message(kFrame, next.data(), next.size(), 1100000);
  h.scheduler.on_message(kVo, vo.data(), vo.size(), 1101000);
  h.scheduler.on_message("GROUND_TRUTH", vo.data(), vo.size(), 1102000);  // Not read.
  ASSERT_EQ(h.outputs.size(), 2u);
  EXPECT_TRUE(h.outputs[1].odometry_used);
  EXPECT_EQ(h.localizer.stats().odometry_received, 1);
  EXPECT_EQ(h.localizer.stats().messages_undecodable, 0);
}

}  // namespace
