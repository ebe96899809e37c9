// raymcl-daemon on real LCM (issue 4): UDP multicast in a private network namespace with
// Debian's lcm-logplayer and lcm-logger as the other clients; a file:// input URL.
#include <gtest/gtest.h>

#include <cmath>

#include "bot_core/pose_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kFrames = 60;

const std::string& sim_dir() {
  static const std::string dir = [] {
    const std::string d = fresh_dir(unique_test_dir_name("daemon_test"));
    const auto r = simulate_office(d, kFrames, 5);
    if (r.exit_code != 0) ADD_FAILURE() << "raymcl-sim failed: " << r.output;
    return d;
  }();
  return dir;
}

/// Runs a shell script inside a fresh private network namespace (written to a file, so that the
/// outer shell expands nothing).
CommandResult run_in_netns(const std::string& dir, const std::string& name, const std::string& script) {
  const std::string path = dir + "/" + name + ".sh";
  std::ofstream(path) << script << "\n";
  return run("unshare -n sh " + path);
}

/// True when this process may create a network namespace (root, or unprivileged userns).
bool have_netns() {
  return run("unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo'").exit_code == 0;
}

std::string daemon_flags() {
  return " --config " + source("maps/office/raymcl.yaml") + " --intrinsics " + kTestIntrinsics +
         " --init-tum " + sim_dir() + "/gt.txt --particles 500 --quiet";
}

}  // namespace

TEST(Daemon, LocalizesOverUdpMulticastWithLogplayerAndLogger) {
  if (!have_netns()) RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here (needs root or user namespaces)");
  const std::string dir = sim_dir();
  const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";
  // Everything runs inside one private namespace: loopback up, multicast routed over it.
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true; "
      "lcm-logger -q -f --lcm-url='" + url + "' -c 'RAYMCL_.*' " + dir + "/daemon_out.lcm & LOGGER=$!; " +
      "timeout 60 " + bin("raymcl-daemon") + daemon_flags() + " --lcm-url '" + url + "' & DAEMON=$!; "
      "sleep 2; lcm-logplayer -l '" + url + "' -s 1 " + dir + "/sim.lcm; sleep 1.5; "
      "kill -INT $DAEMON; wait $DAEMON && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.3; kill -INT $LOGGER; wait $LOGGER || true; "
      "exit $DAEMON_RC";
  const auto r = run_in_netns(dir, "multicast", script);
  ASSERT_EQ(r.exit_code, 0) << "daemon did not exit cleanly on SIGINT: " << r.output;

  const auto out = read_log(dir + "/daemon_out.lcm");
  const auto estimates = decode_channel<raymcl::estimate_t>(out, "RAYMCL_ESTIMATE");
  const auto poses = decode_channel<bot_core::pose_t>(out, "RAYMCL_POSE");
  const auto status = decode_channel<raymcl::status_t>(out, "RAYMCL_STATUS");
  // Live at 10 Hz the daemon keeps up: (nearly) every frame is processed.
  EXPECT_GE(estimates.size(), static_cast<std::size_t>(kFrames * 0.9)) << r.output;
  EXPECT_EQ(poses.size(), estimates.size());
  ASSERT_FALSE(status.empty());
  EXPECT_GE(status.back().frames_received, kFrames * 0.9);
  EXPECT_EQ(status.back().frames_received,
            status.back().frames_processed + status.back().frames_dropped + status.back().frames_rejected);
  std::vector<service::StampedPose> cameras;
  for (const auto& e : estimates) {
    // A latency is measured (how long it is depends on the machine: raymcl-bench's business).
    EXPECT_GT(e.latency_ms, 0.0);
    EXPECT_TRUE(std::isfinite(e.latency_ms));
    cameras.push_back({e.utime, make_pose({e.camera_pos[0], e.camera_pos[1], e.camera_pos[2]},
                                          Eigen::Quaterniond(e.camera_orientation[0],
                                                             e.camera_orientation[1],
                                                             e.camera_orientation[2],
                                                             e.camera_orientation[3]))});
  }
  const auto errors = position_errors(cameras, service::read_tum(dir + "/gt.txt"));
  EXPECT_LT(median_of(errors), 0.2);
  // RAYMCL_POSE is the body pose of the estimate, the whole pose: and the estimate's camera is
  // that body carrying the default mount (docs/frames.md).
  ASSERT_EQ(poses.size(), estimates.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& e = estimates[i];
    EXPECT_EQ(poses[i].utime, e.utime);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(poses[i].pos[k], e.pos[k]) << i;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(poses[i].orientation[k], e.orientation[k]) << i;
    const Pose3d T_map_body = make_pose({e.pos[0], e.pos[1], e.pos[2]},
                                        Eigen::Quaterniond(e.orientation[0], e.orientation[1],
                                                           e.orientation[2], e.orientation[3]));
    const Pose3d expected_camera = T_map_body * default_T_body_cam();
    EXPECT_NEAR((expected_camera.matrix() - cameras[i].T_map_cam.matrix()).norm(), 0.0, 1e-9) << i;
  }
}

TEST(Daemon, ReadsAFileUrlAndExitsAtItsEnd) {
  if (!have_netns()) RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here");
  const std::string dir = sim_dir();
  const std::string out_url = "udpm://239.255.76.68:7668?ttl=0";
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "lcm-logger -q -f --lcm-url='" + out_url + "' " + dir + "/file_out.lcm & LOGGER=$!; sleep 0.5; " +
      "timeout 60 " + bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + dir + "/sim.lcm?speed=1' --lcm-out-url '" +
      out_url + "' && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true; exit $DAEMON_RC";
  const auto r = run_in_netns(dir, "file_url", script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = read_log(dir + "/file_out.lcm");
  const auto estimates = decode_channel<raymcl::estimate_t>(out, "RAYMCL_ESTIMATE");
  EXPECT_GE(estimates.size(), static_cast<std::size_t>(kFrames * 0.8)) << r.output;
  const auto status = decode_channel<raymcl::status_t>(out, "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().frames_received, kFrames);
}

TEST(Daemon, FileInputNeedsAnOutputUrl) {
  const auto r = run(bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + sim_dir() + "/sim.lcm'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--lcm-out-url"), std::string::npos) << r.output;
}

TEST(Daemon, BadArguments) {
  auto r = run(bin("raymcl-daemon") + " --particles many");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run(bin("raymcl-daemon") + " --config /nonexistent.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.yaml"), std::string::npos) << r.output;
}

TEST(Daemon, CountsBadMessagesAndKeepsLocalizing) {
  if (!have_netns()) RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here");
  const std::string dir = sim_dir();
  const int injected = write_corrupted_log(dir + "/sim.lcm", dir + "/corrupted.lcm");
  ASSERT_GT(injected, 0);
  const std::string out_url = "udpm://239.255.76.69:7669?ttl=0";
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "lcm-logger -q -f --lcm-url='" + out_url + "' " + dir + "/bad_out.lcm & LOGGER=$!; sleep 0.5; "
      "timeout 60 " + bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + dir +
      "/corrupted.lcm?speed=1' --lcm-out-url '" + out_url +
      "' && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true; exit $DAEMON_RC";
  const auto r = run_in_netns(dir, "bad_messages", script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = read_log(dir + "/bad_out.lcm");
  const auto status = decode_channel<raymcl::status_t>(out, "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  const auto& s = status.back();
  EXPECT_EQ(s.messages_undecodable, 3 * injected);
  EXPECT_EQ(s.frames_rejected, 2 * injected);
  EXPECT_GE(s.odometry_rejected, injected);
  EXPECT_EQ(s.frames_received, kFrames + 2 * injected);
  EXPECT_EQ(s.frames_received, s.frames_processed + s.frames_dropped + s.frames_rejected);
  EXPECT_NE(std::string(s.last_error), "");
  std::vector<service::StampedPose> estimated;
  for (const auto& e : decode_channel<raymcl::estimate_t>(out, "RAYMCL_ESTIMATE"))
    estimated.push_back({e.utime, make_pose({e.pos[0], e.pos[1], e.pos[2]},
                                            Eigen::Quaterniond(e.orientation[0], e.orientation[1],
                                                               e.orientation[2], e.orientation[3]))});
  EXPECT_GE(estimated.size(), static_cast<std::size_t>(kFrames * 0.8));
  EXPECT_LT(median_of(position_errors(estimated, service::read_tum(dir + "/gt.txt"))), 0.2);
}
