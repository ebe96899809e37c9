// Scenario metrics from a replay's files: errors from the TUM estimate against the truth,
// status, particles and covariance from RAYMCL_ESTIMATE (camera or body poses, whichever it
// carries), and the time to settle from the start and after each kidnap.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>

#include "platform.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "scenario_metrics.hpp"

using namespace raymcl;
using namespace raymcl::scenarios;

namespace {

namespace fs = std::filesystem;

struct Files {
  std::string dir, estimate, log, truth;
  Files() {
    dir = (fs::temp_directory_path() / ("raymcl_scenario_metrics_" + std::to_string(getpid())))
              .string();
    fs::create_directories(dir);
    estimate = dir + "/estimate.tum";
    log = dir + "/estimate.lcm";
    truth = dir + "/gt.tum";
  }
  ~Files() { fs::remove_all(dir); }
};

/// 100 frames at 10 Hz along x; the estimate is `error(k)` metres off in y; status TRACKING
/// where the error is below 0.3; 200 particles; covariance σ = 0.1 m; relocalization searches
/// start at frames 20 and 45, the counter restarts (a re-initialisation) at frame 50 and a third
/// search starts at 55; the cloud is replaced at frame 60.
void write_run(const Files& f, const std::function<double(int)>& error, bool body,
               const Pose3d& T_body_cam) {
  std::vector<service::StampedPose> truth, estimate;
  lcm::LogFile log(f.log, "w");
  for (int k = 0; k < 100; ++k) {
    const std::int64_t utime = 1'000'000'000 + 100'000 * k;
    Pose3d T = Pose3d::Identity();
    T.linear() = R_body_optical();
    T.translation() = Eigen::Vector3d(0.05 * k, 2.0, 1.4);
    truth.push_back({utime, T});
    Pose3d E = T;
    E.translation().y() += error(k);
    estimate.push_back({utime, E});
    raymcl::estimate_t msg{};
    msg.utime = utime;
    const Pose3d published = body ? Pose3d(E * T_body_cam.inverse()) : E;
    const Eigen::Quaterniond q(published.linear());
    for (int i = 0; i < 3; ++i) msg.pos[i] = published.translation()[i];
    msg.orientation[0] = q.w(), msg.orientation[1] = q.x(), msg.orientation[2] = q.y(),
    msg.orientation[3] = q.z();
    for (int i = 0; i < 6; ++i) msg.covariance[i][i] = 0.01;
    msg.status = error(k) < 0.3 ? raymcl::estimate_t::TRACKING : raymcl::estimate_t::LOST;
    msg.particle_count = 200 + k;
    msg.searches = k < 50 ? (k >= 20) + (k >= 45) : (k >= 55);
    msg.relocalized = k == 60;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent event{};
    event.timestamp = utime;
    event.channel = "RAYMCL_ESTIMATE";
    event.datalen = static_cast<std::int32_t>(bytes.size());
    event.data = bytes.data();
    log.writeEvent(&event);
  }
  service::write_tum(f.truth, truth);
  service::write_tum(f.estimate, estimate);
}

}  // namespace

TEST(ScenarioMetrics, SettleTime) {
  const std::vector<std::pair<std::int64_t, double>> e{{0, 1.0},         {1'000'000, 0.5},
                                                       {2'000'000, 0.1}, {3'000'000, 0.2},
                                                       {4'000'000, 0.9}, {5'000'000, 0.1}};
  EXPECT_DOUBLE_EQ(settle_time(e, 0, 4'000'000, 0.3), 2.0);
  EXPECT_DOUBLE_EQ(settle_time(e, 2'000'000, 4'000'000, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(settle_time(e, 4'000'000, INT64_MAX, 0.3), 1.0);
  EXPECT_TRUE(std::isinf(settle_time(e, 0, 5'000'000, 0.3))) << "ends off";
  EXPECT_TRUE(std::isinf(settle_time(e, 6'000'000, INT64_MAX, 0.3))) << "no frames";
}

TEST(ScenarioMetrics, FromTheReplaysFilesWithAKidnap) {
  const Files f;
  // Tracked 0.05 m off, kidnapped at frame 40 (12 m off), found again at frame 62.
  const auto error = [](int k) { return k < 40 ? 0.05 : (k < 62 ? 12.0 : 0.02); };
  write_run(f, error, false, raymcl::default_T_body_cam());
  const std::vector<std::int64_t> kidnaps{1'000'000'000 + 100'000 * 40};
  const ScenarioMetrics m =
      evaluate_replay(f.estimate, f.log, f.truth, raymcl::default_T_body_cam(), kidnaps, {});
  EXPECT_EQ(m.frames, 100);
  EXPECT_NEAR(m.median_error_m, 0.05, 1e-5);
  EXPECT_NEAR(m.p95_error_m, 12.0, 1e-5);
  EXPECT_NEAR(m.tracking_share, 0.78, 1e-12);
  EXPECT_NEAR(m.particles_median, 249.5, 1e-9);
  // σ = 0.1 m: 0.05 and 0.02 m errors are inside 3σ, 12 m ones are not.
  EXPECT_NEAR(m.within_3sigma, 0.78, 1e-12);
  EXPECT_FALSE(m.body_estimates);
  EXPECT_DOUBLE_EQ(m.converge_s, 0.0);
  ASSERT_EQ(m.recover_s.size(), 1u);
  EXPECT_NEAR(m.recover_s[0], 2.2, 1e-9);
  // Searches at 20 (tracked: a false alarm), 45 and 55 (kidnapped), one switch.
  EXPECT_EQ(m.searches, 3);
  EXPECT_EQ(m.searches_while_tracked, 1);
  EXPECT_EQ(m.switches, 1);
  // Tracked: frames 1-39 and 62-99 close 77 intervals of 0.1 s.
  EXPECT_NEAR(m.tracked_minutes, 7.7 / 60.0, 1e-9);
}

TEST(ScenarioMetrics, BodyEstimatesAreComparedWithTheTrueBody) {
  const Files f;
  // A mount 0.5 m above and 0.3 m ahead of the body: camera and body positions differ.
  const Pose3d mount = sim::mount_from_xyz_rpy_deg({0.3, 0.0, 0.5, -110, 5, -90});
  write_run(
      f, [](int) { return 0.05; }, true, mount);
  const ScenarioMetrics m = evaluate_replay(f.estimate, f.log, f.truth, mount, {}, {});
  EXPECT_TRUE(m.body_estimates);
  EXPECT_NEAR(m.within_3sigma, 1.0, 1e-12)
      << "against the camera's truth they would all be 0.5 m off";
  EXPECT_TRUE(std::isinf(
      evaluate_replay(f.estimate, f.log, f.truth, mount, {}, MetricsSettings{0.01}).converge_s));
}

TEST(ScenarioMetrics, KidnapTimesFromTheSimulatorsInfo) {
  const Files f;
  const std::string info = f.dir + "/info.json";
  std::ofstream(info)
      << "{\n  \"kidnaps\": [\n    {\"frame\": 40, \"utime\": 1004000000, \"from\": [1, 2], "
         "\"to\": [3, 4]},\n"
         "    {\"frame\": 95, \"utime\": 1009500000, \"from\": [1, 2], \"to\": [3, 4]}\n  ],\n"
         "  \"vo\": {\"utime\": 5}\n}\n";
  EXPECT_EQ(read_kidnap_utimes(info), (std::vector<std::int64_t>{1004000000, 1009500000}));
  std::ofstream(info) << "{\"kidnaps\": [], \"vo\": {}}";
  EXPECT_TRUE(read_kidnap_utimes(info).empty());
  EXPECT_THROW(read_kidnap_utimes(f.dir + "/missing.json"), std::runtime_error);
}
