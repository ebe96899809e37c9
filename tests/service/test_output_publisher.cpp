// OutputPublisher in process: every processed frame gives RAYMCL_POSE and RAYMCL_ESTIMATE,
// RAYMCL_PARTICLES follows particles_rate_hz and particles_max, RAYMCL_STATUS status_rate_hz,
// all on the caller's clock, and what is sent decodes to what the pipeline computed.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "localizer_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/service/localizer.hpp"
#include "raymcl/service/output_publisher.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::service;
using raymcl::test::flat_frame;
using raymcl::test::room_config;

namespace {

struct Sent {
  std::string channel;
  std::vector<std::uint8_t> bytes;
  std::int64_t utime;
};

template <class T>
T decoded(const Sent& s) {
  T msg;
  EXPECT_EQ(msg.decode(s.bytes.data(), 0, static_cast<int>(s.bytes.size())),
            static_cast<int>(s.bytes.size()))
      << s.channel;
  return msg;
}

TEST(OutputPublisher, ThrottlesOnTheCallersClockAndSendsWhatThePipelineComputed) {
  LocalizerConfig config = room_config();
  config.publish.particles_rate_hz = 2.0;
  config.publish.particles_max = 50;
  config.publish.status_rate_hz = 1.0;
  Localizer localizer(config);
  std::vector<Sent> sent;
  std::size_t cloud_size_when_sent = 0;
  OutputPublisher publisher(
      config.channels, config.publish,
      [&](const std::string& channel, const std::vector<std::uint8_t>& b, std::int64_t utime) {
        sent.push_back({channel, b, utime});
        if (channel == "RAYMCL_PARTICLES")
          cloud_size_when_sent = localizer.filter().particles().size();
      });
  // 30 frames at 10 Hz: 3 s of clock.
  const std::int64_t t0 = 5000000;
  LocalizerOutput last;
  for (int i = 0; i < 30; ++i) {
    const std::int64_t t = t0 + i * 100000;
    auto out = localizer.process_frame(flat_frame(t, 64, 48, 1500));
    ASSERT_TRUE(out);
    publisher.publish_frame(*out, localizer.filter(), 7.5, t);
    if (publisher.status_due(t))
      publisher.publish_status(localizer.stats(), localizer.filter(), t, 0.0);
    last = *out;
  }
  std::map<std::string, int> per_channel;
  for (const Sent& s : sent) ++per_channel[s.channel];
  EXPECT_EQ(per_channel["RAYMCL_POSE"], 30);
  EXPECT_EQ(per_channel["RAYMCL_ESTIMATE"], 30);
  EXPECT_EQ(per_channel["RAYMCL_PARTICLES"], 6);  // t = 0, 0.5, ..., 2.5 s
  EXPECT_EQ(per_channel["RAYMCL_STATUS"], 3);     // t = 0, 1, 2 s
  EXPECT_EQ(publisher.messages_published(), static_cast<std::int64_t>(sent.size()));

  // The last frame's messages: pose = body pose, estimate with its latency, on the clock given.
  const Sent* pose = nullptr;
  const Sent* estimate = nullptr;
  const Sent* particles = nullptr;
  const Sent* status = nullptr;
  for (const Sent& s : sent) {
    if (s.channel == "RAYMCL_POSE") pose = &s;
    if (s.channel == "RAYMCL_ESTIMATE") estimate = &s;
    if (s.channel == "RAYMCL_PARTICLES") particles = &s;
    if (s.channel == "RAYMCL_STATUS") status = &s;
  }
  ASSERT_TRUE(pose && estimate && particles && status);
  EXPECT_EQ(pose->utime, t0 + 29 * 100000);
  const auto p = decoded<bot_core::pose_t>(*pose);
  EXPECT_EQ(p.utime, last.utime);
  const Eigen::Vector3d body = last.T_map_body.translation();
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(p.pos[k], body[k]);
  const Eigen::Quaterniond q(last.T_map_body.linear());
  EXPECT_NEAR(std::abs(p.orientation[0] * q.w() + p.orientation[1] * q.x() +
                       p.orientation[2] * q.y() + p.orientation[3] * q.z()),
              1.0, 1e-9);
  const auto e = decoded<raymcl::estimate_t>(*estimate);
  EXPECT_EQ(e.utime, last.utime);
  EXPECT_DOUBLE_EQ(e.latency_ms, 7.5);
  EXPECT_EQ(e.particle_count, last.estimate.particle_count);
  const auto pt = decoded<raymcl::particles_t>(*particles);
  EXPECT_EQ(pt.n, 50);
  EXPECT_EQ(pt.total_particles, static_cast<int>(cloud_size_when_sent));
  EXPECT_EQ(particles->utime, t0 + 2500000);
  const auto st = decoded<raymcl::status_t>(*status);
  EXPECT_EQ(st.utime, t0 + 2000000);
  EXPECT_EQ(st.frames_processed, 21);
  EXPECT_EQ(st.frames_received, 21);
}

TEST(OutputPublisher, RateZeroTurnsAMessageOff) {
  LocalizerConfig config = room_config();
  config.publish.particles_rate_hz = 0.0;
  config.publish.status_rate_hz = 0.0;
  Localizer localizer(config);
  int particles = 0;
  OutputPublisher publisher(config.channels, config.publish,
                            [&](const std::string& channel, const std::vector<std::uint8_t>&,
                                std::int64_t) { particles += channel == "RAYMCL_PARTICLES"; });
  auto out = localizer.process_frame(flat_frame(1000000, 64, 48, 1500));
  ASSERT_TRUE(out);
  publisher.publish_frame(*out, localizer.filter(), 1.0, 1000000);
  EXPECT_EQ(particles, 0);
  EXPECT_FALSE(publisher.status_due(1000000));
  EXPECT_EQ(publisher.messages_published(), 2);
}

}  // namespace
