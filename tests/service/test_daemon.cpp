// raymcl-daemon on real LCM (issue 4): UDP multicast in a private network namespace with
// Debian's lcm-logplayer and lcm-logger as the other clients; a file:// input URL.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bot_core/pose_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/state_file.hpp"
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
CommandResult run_in_netns(const std::string& dir, const std::string& name,
                           const std::string& script) {
  const std::string path = dir + "/" + name + ".sh";
  std::ofstream(path) << script << "\n";
  return run("unshare -n sh " + path);
}

/// True when this process may create a network namespace (root, or unprivileged userns).
bool have_netns() {
  return run("unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo'").exit_code ==
         0;
}

std::string daemon_flags() {
  return " --config " + source("maps/office/raymcl.yaml") + " --intrinsics " + kTestIntrinsics +
         " --init-tum " + sim_dir() + "/gt.txt --particles 500 --quiet";
}

}  // namespace

TEST(Daemon, LocalizesOverUdpMulticastWithLogplayerAndLogger) {
  if (!have_netns())
    RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here (needs root or user namespaces)");
  const std::string dir = sim_dir();
  const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";
  // Everything runs inside one private namespace: loopback up, multicast routed over it.
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true; "
      "lcm-logger -q -f --lcm-url='" +
      url + "' -c 'RAYMCL_.*' " + dir + "/daemon_out.lcm & LOGGER=$!; " + "timeout 60 " +
      bin("raymcl-daemon") + daemon_flags() + " --lcm-url '" + url +
      "' & DAEMON=$!; "
      "sleep 2; lcm-logplayer -l '" +
      url + "' -s 1 " + dir +
      "/sim.lcm; sleep 1.5; "
      "kill -INT $DAEMON; wait $DAEMON && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.3; kill -INT "
      "$LOGGER; wait $LOGGER || true; "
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
  EXPECT_EQ(status.back().frames_received, status.back().frames_processed +
                                               status.back().frames_dropped +
                                               status.back().frames_rejected);
  std::vector<service::StampedPose> cameras;
  for (const auto& e : estimates) {
    // A latency is measured (how long it is depends on the machine: raymcl-bench's business).
    EXPECT_GT(e.latency_ms, 0.0);
    EXPECT_TRUE(std::isfinite(e.latency_ms));
    cameras.push_back(
        {e.utime, make_pose({e.camera_pos[0], e.camera_pos[1], e.camera_pos[2]},
                            Eigen::Quaterniond(e.camera_orientation[0], e.camera_orientation[1],
                                               e.camera_orientation[2], e.camera_orientation[3]))});
  }
  const auto errors = position_errors(cameras, service::read_tum(dir + "/gt.txt"));
  std::printf("live daemon: %zu estimates, median error %.3f m, max %.3f m\n", errors.size(),
              median_of(errors), *std::max_element(errors.begin(), errors.end()));
  EXPECT_LT(median_of(errors), 0.2);
  // RAYMCL_POSE is the body pose of the estimate, the whole pose: and the estimate's camera is
  // that body carrying the default mount (docs/frames.md).
  ASSERT_EQ(poses.size(), estimates.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& e = estimates[i];
    EXPECT_EQ(poses[i].utime, e.utime);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(poses[i].pos[k], e.pos[k]) << i;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(poses[i].orientation[k], e.orientation[k]) << i;
    const Pose3d T_map_body = make_pose(
        {e.pos[0], e.pos[1], e.pos[2]},
        Eigen::Quaterniond(e.orientation[0], e.orientation[1], e.orientation[2], e.orientation[3]));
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
      "lcm-logger -q -f --lcm-url='" +
      out_url + "' " + dir + "/file_out.lcm & LOGGER=$!; sleep 0.5; " + "timeout 60 " +
      bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + dir +
      "/sim.lcm?speed=1' --lcm-out-url '" + out_url +
      "' && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true; exit "
      "$DAEMON_RC";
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
  const auto r =
      run(bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + sim_dir() + "/sim.lcm'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--lcm-out-url"), std::string::npos) << r.output;
}

TEST(Daemon, BadArguments) {
  auto r = run(bin("raymcl-daemon") + " --particles many");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run(bin("raymcl-daemon") + " --config /nonexistent.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.yaml"), std::string::npos) << r.output;
  r = run(bin("raymcl-daemon") + daemon_flags() + " --state-file /nonexistent/dir/raymcl.state");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/dir/raymcl.state: state.file: directory /nonexistent/dir "
                          "does not exist"),
            std::string::npos)
      << r.output;
}

TEST(Daemon, CountsBadMessagesAndKeepsLocalizing) {
  if (!have_netns()) RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here");
  const std::string dir = sim_dir();
  const int injected = write_corrupted_log(dir + "/sim.lcm", dir + "/corrupted.lcm");
  ASSERT_GT(injected, 0);
  const std::string out_url = "udpm://239.255.76.69:7669?ttl=0";
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "lcm-logger -q -f --lcm-url='" +
      out_url + "' " + dir +
      "/bad_out.lcm & LOGGER=$!; sleep 0.5; "
      "timeout 60 " +
      bin("raymcl-daemon") + daemon_flags() + " --lcm-url 'file://" + dir +
      "/corrupted.lcm?speed=1' --lcm-out-url '" + out_url +
      "' && DAEMON_RC=0 || DAEMON_RC=$?; sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true; exit "
      "$DAEMON_RC";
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
    estimated.push_back(
        {e.utime, make_pose({e.pos[0], e.pos[1], e.pos[2]},
                            Eigen::Quaterniond(e.orientation[0], e.orientation[1], e.orientation[2],
                                               e.orientation[3]))});
  EXPECT_GE(estimated.size(), static_cast<std::size_t>(kFrames * 0.8));
  EXPECT_LT(median_of(position_errors(estimated, service::read_tum(dir + "/gt.txt"))), 0.2);
}

namespace {

/// The log's events from `from_utime` (inclusive) to `to_utime` (exclusive), by event time.
std::vector<LoggedEvent> log_slice(const std::vector<LoggedEvent>& events, std::int64_t from_utime,
                                   std::int64_t to_utime) {
  std::vector<LoggedEvent> slice;
  for (const auto& e : events)
    if (e.timestamp >= from_utime && e.timestamp < to_utime) slice.push_back(e);
  return slice;
}

/// RAYMCL_INIT at a camera pose with the configured spread.
LoggedEvent init_event(std::int64_t utime, const Pose3d& T_map_cam) {
  raymcl::init_t init{};
  init.utime = utime;
  init.mode = raymcl::init_t::POSE;
  init.pose_frame = raymcl::init_t::FRAME_CAMERA;
  const Eigen::Quaterniond q(T_map_cam.linear());
  for (int i = 0; i < 3; ++i) init.pos[i] = T_map_cam.translation()[i];
  init.orientation[0] = q.w();
  init.orientation[1] = q.x();
  init.orientation[2] = q.y();
  init.orientation[3] = q.z();
  return {utime, "RAYMCL_INIT", encode(init)};
}

std::vector<service::StampedPose> camera_poses(const std::vector<raymcl::estimate_t>& estimates) {
  std::vector<service::StampedPose> cameras;
  for (const auto& e : estimates)
    cameras.push_back(
        {e.utime, make_pose({e.camera_pos[0], e.camera_pos[1], e.camera_pos[2]},
                            Eigen::Quaterniond(e.camera_orientation[0], e.camera_orientation[1],
                                               e.camera_orientation[2], e.camera_orientation[3]))});
  return cameras;
}

std::int64_t reason_count(const raymcl::status_t& s, const std::string& reason) {
  for (int i = 0; i < s.n_reasons; ++i)
    if (s.reason[i] == reason) return s.reason_count[i];
  return 0;
}

/// Flags of both daemons of a restart: the same config and state file, no init.
std::string restart_flags(const std::string& state_file) {
  return " --config " + source("maps/office/raymcl.yaml") + " --intrinsics " + kTestIntrinsics +
         " --particles 500 --state-file " + state_file;
}

}  // namespace

TEST(Daemon, ResumesFromItsStateFileAfterSigkill) {
  if (!have_netns()) RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here");
  const std::string dir = sim_dir();
  const auto events = read_log(dir + "/sim.lcm");
  const auto truth = service::read_tum(dir + "/gt.txt");
  ASSERT_FALSE(events.empty());
  ASSERT_FALSE(truth.empty());
  // The walk is cut in two at its middle: the first daemon is initialised by RAYMCL_INIT, sees the
  // first half live and is killed; the second, started with the same config and state file and
  // no init, reads the rest.
  const std::int64_t start = events.front().timestamp;
  const std::int64_t cut = start + (events.back().timestamp - start) / 2;
  auto first = log_slice(events, start, cut);
  first.insert(first.begin(), init_event(start, truth.front().T_map_cam));
  write_log(dir + "/first.lcm", first);
  write_log(dir + "/rest.lcm", log_slice(events, cut, events.back().timestamp + 1));
  const std::string state = dir + "/raymcl.state";
  std::filesystem::remove(state);

  const std::string url = "udpm://239.255.76.70:7670?ttl=0&recv_buf_size=8388608";
  const std::string out_url = "udpm://239.255.76.71:7671?ttl=0";
  const std::string daemon = bin("raymcl-daemon") + restart_flags(state);
  const std::string script =
      "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
      "sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true; "
      // First daemon, live: wait until it has subscribed, play the first half, let it save (1 Hz).
      // (Not under timeout(1), which would take the SIGKILL itself: --max-runtime is the net.)
      + daemon + " --max-runtime 60 --lcm-url '" + url + "' 2> " + dir +
      "/first.err & FIRST=$!; "
      "trap 'kill -KILL $FIRST 2>/dev/null || true' EXIT; "
      "i=0; until grep -q 'running on map' " +
      dir +
      "/first.err; do "
      "  sleep 0.1; i=$((i+1)); [ $i -lt 300 ] || { cat " +
      dir +
      "/first.err; exit 3; }; done; "
      "lcm-logplayer -l '" +
      url + "' -s 1 " + dir +
      "/first.lcm; sleep 1.5; "
      "kill -KILL $FIRST; wait $FIRST || true; cp " +
      state + " " + dir +
      "/state_at_kill; "
      // Second daemon: the rest of the walk, from its start, published for the logger.
      "lcm-logger -q -f --lcm-url='" +
      out_url + "' " + dir +
      "/rest_out.lcm & LOGGER=$!; sleep 0.5; "
      "timeout 60 " +
      daemon + " --lcm-url 'file://" + dir + "/rest.lcm?speed=1' --lcm-out-url '" + out_url +
      "' 2> " + dir +
      "/rest.err && RC=0 || RC=$?; "
      "sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true; exit $RC";
  const auto r = run_in_netns(dir, "restart", script);
  const auto text_of = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string rest_err = text_of(dir + "/rest.err");
  ASSERT_EQ(r.exit_code, 0) << r.output << "\nfirst daemon:\n"
                            << text_of(dir + "/first.err") << "\nsecond daemon:\n"
                            << rest_err;

  // The first daemon saved a TRACKING estimate of the first half's end before it was killed.
  const auto saved = service::read_state_file(dir + "/state_at_kill");
  EXPECT_LT(saved.estimate_utime, cut);
  EXPECT_GT(saved.estimate_utime, cut - 2000000);
  Pose3d T_true_cam;
  ASSERT_TRUE(service::interpolate_pose(truth, saved.estimate_utime, 60000, T_true_cam));
  const Pose3d T_true_body = T_true_cam * default_T_body_cam().inverse();
  EXPECT_LT((saved.T_map_body.translation() - T_true_body.translation()).norm(), 0.2);

  // The second one resumed from it (stderr and RAYMCL_STATUS) and tracks again within a second
  // of log time.
  EXPECT_NE(rest_err.find("resumed from state file " + state), std::string::npos) << rest_err;
  const auto out = read_log(dir + "/rest_out.lcm");
  const auto status = decode_channel<raymcl::status_t>(out, "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(reason_count(status.back(), "state_resumed"), 1);
  EXPECT_EQ(reason_count(status.back(), "state_file"), 0);
  const auto estimates = camera_poses(decode_channel<raymcl::estimate_t>(out, "RAYMCL_ESTIMATE"));
  std::vector<service::StampedPose> after_a_second;
  for (const auto& e : estimates)
    if (e.utime >= cut + 1000000) after_a_second.push_back(e);
  // Most frames of the rest from one second on (about 20 at 10 Hz) are estimated.
  ASSERT_GE(after_a_second.size(), 15u) << rest_err;
  const auto errors = position_errors(after_a_second, truth);
  ASSERT_EQ(errors.size(), after_a_second.size());
  std::printf("resumed daemon: %zu estimates from 1 s on, median error %.3f m, max %.3f m\n",
              errors.size(), median_of(errors), *std::max_element(errors.begin(), errors.end()));
  // As accurate as any start from a cloud of the configured init spread (0.3 m): that, not an
  // uninterrupted run (0.04-0.06 m here), is what a resume is, since the state file's estimate
  // is up to a second old and the robot may have moved meanwhile. raymcl-replay on this half
  // from the true pose with that spread, seeds 1-6: medians 0.06-0.15 m; this daemon over runs:
  // 0.10-0.21 m (which estimate the kill left in the state file changes from run to run).
  EXPECT_LT(median_of(errors), 0.3) << rest_err;
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.45) << rest_err;
  // Already near the truth at the first frame: resumed, not found again.
  ASSERT_FALSE(estimates.empty());
  EXPECT_LT(position_errors({estimates.front()}, truth).at(0), 0.5);
}

TEST(Daemon, ReportsAndIgnoresABadStateFileAndAConfigInitComesFirst) {
  const std::string dir = sim_dir();
  const auto events = read_log(dir + "/sim.lcm");
  ASSERT_FALSE(events.empty());
  // A second of the walk is enough: without an init every frame is dropped (not_initialized).
  write_log(dir + "/second.lcm",
            log_slice(events, events.front().timestamp, events.front().timestamp + 1000000));
  const auto truth = service::read_tum(dir + "/gt.txt");
  const std::string state = dir + "/raymcl.state";
  const auto run_daemon = [&](const std::string& extra, const std::string& name) {
    // A file:// output too: the status is read back from it, no bus needed.
    return run(bin("raymcl-daemon") + restart_flags(state) + extra + " --lcm-url 'file://" + dir +
               "/second.lcm?speed=0' --lcm-out-url 'file://" + dir + "/" + name + ".lcm?mode=w'");
  };
  service::SavedState good;
  good.T_map_body = truth.front().T_map_cam * default_T_body_cam().inverse();
  good.covariance = 0.01 * Matrix6d::Identity();
  good.estimate_utime = truth.front().utime;
  const std::int64_t now = std::chrono::duration_cast<std::chrono::microseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();

  // Truncated: named with what is wrong, counted on RAYMCL_STATUS, and the daemon waits for init.
  good.written_utime = now;
  service::write_state_file(state, good);
  std::filesystem::resize_file(state, std::filesystem::file_size(state) / 2);
  auto r = run_daemon("", "truncated");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // Not one frame processed: the end-of-log report.
  EXPECT_NE(r.output.find(state + ": truncated (no 'end' line); state file ignored, waiting for "
                                  "RAYMCL_INIT"),
            std::string::npos)
      << r.output;
  // Every frame dropped: not_initialized, or superseded while the filter thread was busy (the
  // log is read at full speed), as the load of the machine decides.
  EXPECT_NE(r.output.find("second.lcm: 0 frames processed"), std::string::npos) << r.output;
  auto status = decode_channel<raymcl::status_t>(read_log(dir + "/truncated.lcm"), "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(reason_count(status.back(), "state_file"), 1);
  EXPECT_EQ(reason_count(status.back(), "state_resumed"), 0);
  EXPECT_EQ(status.back().frames_processed, 0);

  // Stale: written longer ago than state.max_age_s (30 s).
  good.written_utime = now - 100 * 1000000;
  service::write_state_file(state, good);
  r = run_daemon("", "stale");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(state + ": stale: written 10"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("state file ignored"), std::string::npos) << r.output;

  // A config init comes first: a good, fresh state file is not read.
  good.written_utime = now;
  service::write_state_file(state, good);
  r = run_daemon(" --init-tum " + dir + "/gt.txt", "config_init");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(state + ": state file not read, the config initialises"),
            std::string::npos)
      << r.output;
  status = decode_channel<raymcl::status_t>(read_log(dir + "/config_init.lcm"), "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(reason_count(status.back(), "state_resumed"), 0);
  EXPECT_GT(status.back().frames_processed, 0);
  // A clean stop (the end of the file:// input) leaves the newest TRACKING estimate saved.
  std::int64_t last_tracking_utime = -1;
  for (const auto& e :
       decode_channel<raymcl::estimate_t>(read_log(dir + "/config_init.lcm"), "RAYMCL_ESTIMATE"))
    if (e.status == raymcl::estimate_t::TRACKING) last_tracking_utime = e.utime;
  ASSERT_GT(last_tracking_utime, 0);
  EXPECT_EQ(service::read_state_file(state).estimate_utime, last_tracking_utime);
}
