// The daemon's filter thread without threads or LCM (service/daemon/filter_worker.hpp), on a
// clock the test drives: a frame waits for its VO at most lcm.odometry_wait_s or until its
// camera's next frame, not at all while VO is absent; an exception in a step is caught, counted and
// reported, and the next frame is processed; the particle ceiling follows the step time.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "filter_worker.hpp"
#include "localizer_test_support.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::flat_frame;
using raymcl::test::room_config;
using raymcl::test::vo_update;

namespace {

const std::string kFrame = "KINECT_FRAME", kVo = "KINECT_REL_ODOMETRY";

struct Harness {
  explicit Harness(const LocalizerConfig& config = room_config())
      : localizer(config),
        worker(
            localizer,
            [this](const LocalizerOutput& out, double latency_ms, std::int64_t) {
              if (throw_on_publish) throw std::runtime_error("sink failed");
              published.push_back(out.utime);
              weighed.push_back(out.estimate.particles_weighed);
              latencies_ms.push_back(latency_ms);
            },
            [this] { return now; }) {}

  /// A frame of time t, received at `at`, then one worker round at `at`.
  std::optional<std::int64_t> frame(std::int64_t t, std::int64_t at) {
    now = at;  // a waiting frame may be processed while this one is applied
    post({kFrame, BusInput{flat_frame(t, 64, 48, 1500)}, at, {}});
    return round(at);
  }
  std::optional<std::int64_t> vo(std::int64_t prev, std::int64_t curr, std::int64_t at) {
    post({kVo, BusInput{vo_update(prev, curr, 0.01)}, at, {}});
    return round(at);
  }
  void post(Posted&& p) {
    Inbox::Batch batch;
    batch.items.push_back(std::move(p));
    worker.apply(std::move(batch));
  }
  std::optional<std::int64_t> round(std::int64_t at) {
    now = at;
    return worker.step(at);
  }

  Localizer localizer;
  std::vector<std::int64_t> published;
  std::vector<int> weighed;  ///< Particles each published step weighed.
  std::vector<double> latencies_ms;
  bool throw_on_publish = false;
  std::int64_t now = 0;
  FilterWorker worker;
};

void expect_frames_balance(const ServiceStats& s) {
  EXPECT_EQ(s.frames_received, s.frames_processed + s.frames_dropped + s.frames_rejected);
}

constexpr std::int64_t kT0 = 1000000, kPeriod = 33333;

TEST(FilterWorker, AFrameWaitsForItsVoAtMostTheConfiguredTime) {
  Harness h;
  EXPECT_FALSE(h.frame(kT0, kT0)) << "the first frame needs no VO";
  ASSERT_EQ(h.published.size(), 1u);
  // VO arrives 5 ms after its frame: the frame waits for it.
  const auto due = h.frame(kT0 + kPeriod, kT0 + kPeriod);
  ASSERT_TRUE(due);
  EXPECT_EQ(*due, kT0 + kPeriod + 50000);  // odometry_wait_s 0.05
  EXPECT_TRUE(h.worker.frame_waiting());
  EXPECT_FALSE(h.vo(kT0, kT0 + kPeriod, kT0 + kPeriod + 5000));
  ASSERT_EQ(h.published.size(), 2u);
  // No VO this time: processed when its wait is over, not before.
  ASSERT_TRUE(h.frame(kT0 + 2 * kPeriod, kT0 + 2 * kPeriod));
  EXPECT_TRUE(h.round(kT0 + 2 * kPeriod + 49000));
  EXPECT_EQ(h.published.size(), 2u);
  EXPECT_FALSE(h.round(kT0 + 2 * kPeriod + 50000));
  ASSERT_EQ(h.published.size(), 3u);
  EXPECT_NEAR(h.latencies_ms.back(), 50.0, 1e-9) << "latency runs from reception to publication";
  // A frame waiting when the next one comes is processed then, without its VO (as in
  // replay), and the newer one waits: nothing is lost while VO is late.
  ASSERT_TRUE(h.frame(kT0 + 3 * kPeriod, kT0 + 3 * kPeriod));
  ASSERT_EQ(h.published.size(), 3u);
  ASSERT_TRUE(h.frame(kT0 + 4 * kPeriod, kT0 + 4 * kPeriod));
  ASSERT_EQ(h.published.size(), 4u);
  EXPECT_EQ(h.published.back(), kT0 + 3 * kPeriod);
  EXPECT_NEAR(h.latencies_ms.back(), kPeriod * 1e-3, 1e-9);
  EXPECT_TRUE(h.worker.frame_waiting());
  EXPECT_EQ(h.localizer.stats().reasons.count(Reason::kSuperseded), 0);
  h.worker.shutdown();
  EXPECT_EQ(h.localizer.stats().reasons.count(Reason::kShutdown), 1);
  EXPECT_EQ(h.localizer.stats().frames_processed, 4);
  expect_frames_balance(h.localizer.stats());
}

TEST(FilterWorker, WithoutVoOnTheBusFramesGoAtOnceAndVoComingBackIsWaitedFor) {
  Harness h;  // lcm.odometry_absent_s 1 s
  std::int64_t t = kT0;
  h.frame(t, t);
  // Frames without VO for a second: each waits its 50 ms while VO may still come ...
  for (t += kPeriod; t < kT0 + 1000000; t += kPeriod) {
    ASSERT_TRUE(h.frame(t, t)) << t;
    h.round(t + 50000);
  }
  // ... then VO is absent: a frame is processed on arrival.
  const std::size_t before = h.published.size();
  for (int i = 0; i < 30; ++i, t += kPeriod) EXPECT_FALSE(h.frame(t, t)) << t;
  EXPECT_EQ(h.published.size(), before + 30);
  // VO again: it is used, and the next frame waits for its own VO once more.
  h.vo(t - kPeriod, t, t + 1000);
  EXPECT_TRUE(h.frame(t + kPeriod, t + kPeriod));
  EXPECT_FALSE(h.vo(t, t + kPeriod, t + kPeriod + 2000));
  EXPECT_EQ(h.localizer.stats().frames_processed, static_cast<std::int64_t>(h.published.size()));
  expect_frames_balance(h.localizer.stats());
}

TEST(FilterWorker, AnExceptionInAStepIsCountedReportedAndTheNextFrameIsProcessed) {
  Harness h;
  h.frame(kT0, kT0);
  h.throw_on_publish = true;
  EXPECT_NO_THROW(h.frame(kT0 + kPeriod, kT0 + kPeriod));
  EXPECT_NO_THROW(h.round(kT0 + kPeriod + 50000));
  const ServiceStats& s = h.localizer.stats();
  EXPECT_EQ(s.reasons.count(Reason::kFilterException), 1);
  EXPECT_NE(s.last_error.find("sink failed"), std::string::npos) << s.last_error;
  EXPECT_NE(s.last_error.find("filter thread"), std::string::npos) << s.last_error;
  h.throw_on_publish = false;
  h.frame(kT0 + 2 * kPeriod, kT0 + 2 * kPeriod);
  h.round(kT0 + 2 * kPeriod + 50000);
  EXPECT_EQ(h.published.size(), 2u);
  EXPECT_EQ(h.published.back(), kT0 + 2 * kPeriod);
  // The frame whose publication failed was processed (and counted once).
  EXPECT_EQ(s.frames_processed, 3);
  expect_frames_balance(s);
}

TEST(FilterWorker, TheParticleCeilingFollowsTheStepTime) {
  // Frames 0.1 ms apart: no step of 200 particles fits 70 % of that, so the ceiling falls to
  // the KLD minimum at once.
  LocalizerConfig config = room_config();
  Harness h(config);
  EXPECT_EQ(h.localizer.filter().particle_ceiling(), config.filter.resampling.kld.n_max);
  EXPECT_EQ(h.worker.budget().ms_per_particle(), 0.0);
  std::int64_t t = kT0;
  for (int i = 0; i < 4; ++i, t += 100) {
    h.frame(t, t);
    h.round(t + 50000);
  }
  EXPECT_EQ(h.worker.budget().ceiling(), config.filter.resampling.kld.n_min);
  EXPECT_EQ(h.localizer.filter().particle_ceiling(), config.filter.resampling.kld.n_min);
  EXPECT_GT(h.worker.budget().ms_per_particle(), 0.0);

  // With the probe (budget.probe_particles) the first step after the init already keeps to the
  // budget: the probe measures the init cloud's cost before it, and the cloud is weighed cut to
  // the ceiling. A camera assumed at 1 MHz allows no step at all: the n_min (100) of the 200
  // init particles are weighed.
  config.budget.probe_particles = 32;
  config.budget.assumed_rate_hz = 1e6;
  Harness fast(config);
  fast.frame(kT0, kT0);
  fast.round(kT0 + 50000);
  ASSERT_EQ(fast.weighed.size(), 1u);
  EXPECT_EQ(fast.weighed[0], config.filter.resampling.kld.n_min);
  // Without the probe the first step weighs the whole init cloud.
  config.budget.probe_particles = 0;
  Harness unprobed(config);
  unprobed.frame(kT0, kT0);
  unprobed.round(kT0 + 50000);
  ASSERT_EQ(unprobed.weighed.size(), 1u);
  EXPECT_EQ(unprobed.weighed[0], config.filter.initial_particles);

  // Switched off: the ceiling stays at n_max.
  config.budget.enabled = false;
  Harness off(config);
  t = kT0;
  for (int i = 0; i < 4; ++i, t += 100) {
    off.frame(t, t);
    off.round(t + 50000);
  }
  EXPECT_EQ(off.localizer.filter().particle_ceiling(), config.filter.resampling.kld.n_max);
}

}  // namespace

TEST(FilterWorker, EachCameraKeepsItsOwnFrameWaitingForVo) {
  // A rig: FRONT (camera 0, the VO's) and BACK (camera 1) frames, VO at FRONT's times only.
  LocalizerConfig config = room_config();
  config.cameras = {{"FRONT", config.intrinsics, config.decimation, config.T_body_cam, 0.0},
                    {"BACK", config.intrinsics, config.decimation, config.T_body_cam, 0.0}};
  Harness h(config);
  const auto frame = [&](const std::string& channel, std::int64_t t, std::int64_t at) {
    h.post({channel, BusInput{flat_frame(t, 64, 48, 1500)}, at, {}});
    return h.round(at);
  };
  EXPECT_FALSE(frame("FRONT", kT0, kT0));  // the first frame needs no VO
  ASSERT_TRUE(frame("FRONT", kT0 + kPeriod, kT0 + kPeriod));
  // BACK's frame does not push out FRONT's, which waits for its VO.
  ASSERT_TRUE(frame("BACK", kT0 + kPeriod + 10000, kT0 + kPeriod + 10000));
  EXPECT_EQ(h.localizer.stats().reasons.count(Reason::kSuperseded), 0);
  EXPECT_EQ(h.published.size(), 1u);
  // The VO (kT0, kT0 + kPeriod] covers FRONT's frame; BACK's, 10 ms later, waits for the next.
  ASSERT_TRUE(h.vo(kT0, kT0 + kPeriod, kT0 + kPeriod + 12000));
  ASSERT_EQ(h.published.size(), 2u);
  EXPECT_EQ(h.published[1], kT0 + kPeriod);
  // A FRONT frame waits for its VO; a newer BACK frame ends the wait of BACK's waiting frame
  // only: that one is processed, FRONT's keeps waiting.
  ASSERT_TRUE(frame("FRONT", kT0 + 2 * kPeriod, kT0 + 2 * kPeriod));
  ASSERT_TRUE(frame("BACK", kT0 + 2 * kPeriod + 10000, kT0 + 2 * kPeriod + 10000));
  ASSERT_EQ(h.published.size(), 3u);
  EXPECT_EQ(h.published[2], kT0 + kPeriod + 10000);
  EXPECT_EQ(h.localizer.stats().reasons.count(Reason::kSuperseded), 0);
  // FRONT's VO: FRONT's frame goes; BACK's, 10 ms later, waits until its wait is over.
  ASSERT_TRUE(h.vo(kT0 + kPeriod, kT0 + 2 * kPeriod, kT0 + 2 * kPeriod + 12000));
  ASSERT_EQ(h.published.size(), 4u);
  EXPECT_EQ(h.published[3], kT0 + 2 * kPeriod);
  EXPECT_FALSE(h.round(kT0 + 2 * kPeriod + 60000));
  ASSERT_EQ(h.published.size(), 5u);
  EXPECT_EQ(h.published[4], kT0 + 2 * kPeriod + 10000);
  EXPECT_EQ(h.localizer.stats().frames_processed, 5);
  expect_frames_balance(h.localizer.stats());
}
