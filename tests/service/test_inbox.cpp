// The daemon's Inbox (service/daemon/inbox.hpp): the LCM thread's hand-over to the filter
// thread. At most one live depth frame (a newer one supersedes it, leaving a marker with its
// time), inputs in arrival order, bounded with the overflow tallied by channel and reason.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "inbox.hpp"
#include "localizer_test_support.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::flat_frame;
using raymcl::test::vo_update;

namespace {

const std::string kFrame = "KINECT_FRAME", kVo = "KINECT_REL_ODOMETRY";

Posted frame(std::int64_t t) { return {kFrame, BusInput{flat_frame(t, 8, 6, 1500)}, t, {}}; }
Posted vo(std::int64_t prev, std::int64_t curr) {
  return {kVo, BusInput{vo_update(prev, curr)}, curr, {}};
}

TEST(Inbox, ANewerFrameSupersedesTheWaitingOneAndOrderIsKept) {
  Inbox inbox(16);
  inbox.post(frame(100));
  inbox.post(vo(0, 100));
  inbox.post(frame(200));
  inbox.post(frame(300));
  const Inbox::Batch batch = inbox.take();
  ASSERT_EQ(batch.items.size(), 4u);
  EXPECT_EQ(batch.items[0].superseded_utime, 100);
  EXPECT_TRUE(std::holds_alternative<Ignored>(batch.items[0].input)) << "the image is freed";
  EXPECT_TRUE(std::holds_alternative<fovis::update_t>(batch.items[1].input));
  EXPECT_EQ(batch.items[2].superseded_utime, 200);
  ASSERT_TRUE(std::holds_alternative<DepthImage>(batch.items[3].input));
  EXPECT_EQ(std::get<DepthImage>(batch.items[3].input).utime, 300);
  EXPECT_FALSE(batch.items[3].superseded_utime);
  EXPECT_TRUE(batch.overflow.empty());
  EXPECT_FALSE(batch.closed);
  // A frame posted after a take is not superseded by what was taken.
  inbox.post(frame(400));
  const Inbox::Batch next = inbox.take();
  ASSERT_EQ(next.items.size(), 1u);
  EXPECT_FALSE(next.items[0].superseded_utime);
}

TEST(Inbox, BeyondItsCapacityTheOldestInputIsDroppedAndTallied) {
  Inbox inbox(3);
  inbox.post(frame(100));
  inbox.post(frame(200));  // supersedes 100 (a marker)
  inbox.post(vo(0, 100));
  inbox.post(vo(100, 200));  // full: the marker of frame 100 goes
  inbox.post(vo(200, 300));  // frame 200 goes
  inbox.post(vo(300, 400));  // VO (0, 100] goes
  const Inbox::Batch batch = inbox.take();
  ASSERT_EQ(batch.items.size(), 3u);
  for (const Posted& p : batch.items) EXPECT_EQ(p.channel, kVo);
  std::int64_t superseded = 0, frames_overflowed = 0, vo_overflowed = 0;
  for (const Overflow& o : batch.overflow) {
    if (o.channel == kFrame && o.reason == Reason::kSuperseded) superseded += o.count;
    if (o.channel == kFrame && o.reason == Reason::kInboxOverflow) frames_overflowed += o.count;
    if (o.channel == kVo && o.reason == Reason::kInboxOverflow) vo_overflowed += o.count;
  }
  EXPECT_EQ(superseded, 1);
  EXPECT_EQ(frames_overflowed, 1);
  EXPECT_EQ(vo_overflowed, 1);
  // The next frame is live again (the dropped one no longer is).
  inbox.post(frame(500));
  const Inbox::Batch next = inbox.take();
  ASSERT_EQ(next.items.size(), 1u);
  EXPECT_FALSE(next.items[0].superseded_utime);
  EXPECT_TRUE(next.overflow.empty());
}

TEST(Inbox, WaitEndsWhenSomethingIsPostedOrTheInboxCloses) {
  Inbox inbox(8);
  const auto start = Inbox::Clock::now();
  std::thread poster([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inbox.post(vo(0, 100));
  });
  inbox.wait_until(start + std::chrono::seconds(30));
  poster.join();
  EXPECT_EQ(inbox.take().items.size(), 1u);
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inbox.close();
  });
  inbox.wait_until(Inbox::Clock::now() + std::chrono::seconds(30));
  closer.join();
  const Inbox::Batch last = inbox.take();
  EXPECT_TRUE(last.closed);
  EXPECT_TRUE(last.items.empty());
  // Neither wait ran into its 30 s deadline.
  EXPECT_LT(Inbox::Clock::now() - start, std::chrono::seconds(25));
}

}  // namespace

TEST(Inbox, AFrameSupersedesOnlyAFrameOfItsOwnCamera) {
  // A rig (docs/filter.md "Several cameras"): camera 1's frame leaves camera 0's waiting.
  const auto of_camera = [](std::int64_t t, int camera) {
    DepthImage image = flat_frame(t, 8, 6, 1500);
    image.camera = camera;
    return Posted{camera == 0 ? "FRONT" : "BACK", BusInput{std::move(image)}, t, {}};
  };
  Inbox inbox(16);
  inbox.post(of_camera(100, 0));
  inbox.post(of_camera(150, 1));
  inbox.post(of_camera(200, 0));  // supersedes 100, not 150
  inbox.post(of_camera(250, 1));  // supersedes 150
  const Inbox::Batch batch = inbox.take();
  ASSERT_EQ(batch.items.size(), 4u);
  EXPECT_EQ(batch.items[0].superseded_utime, 100);
  EXPECT_EQ(batch.items[1].superseded_utime, 150);
  EXPECT_FALSE(batch.items[2].superseded_utime);
  EXPECT_FALSE(batch.items[3].superseded_utime);
  EXPECT_EQ(std::get<DepthImage>(batch.items[3].input).camera, 1);
}
