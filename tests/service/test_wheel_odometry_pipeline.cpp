// Wheel odometry end to end (issue 17): raymcl-sim writes a robot's wheel odometry
// (bot_core.pose_t on POSE_BODY at 100 Hz, drifting per metre, with slips) next to its VO;
// raymcl-replay tracks with the wheel odometry alone (--odometry-channel POSE_BODY) about as well
// as with the VO, on the same frames, rejecting every slip as an odometry jump. A --no-vo log
// gives the same estimates: the VO plays no part. raymcl-daemon subscribes the wheel channel and
// waits for the pose after each frame.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kFrames = 150;  // 15 s at 10 Hz, about 9 m of a tour through the office

std::string sim_command(const std::string& dir, int seed, const std::string& log,
                        const std::string& extra) {
  return bin("raymcl-sim") + " --map " + source("maps/office/office.ply") +
         " --path tour --frames " + std::to_string(kFrames) + " --rate 10 --seed " +
         std::to_string(seed) + " --intrinsics " + kTestIntrinsics +
         " --no-rgb --platform robot --mount 0,0,1.2,-90,0,-90" +
         " --wheel-odometry POSE_BODY --wheel-slip 0.2 --out-log " + dir + "/" + log +
         " --gt-tum " + dir + "/gt.txt " + extra;
}

std::string replay_command(const std::string& dir, const std::string& log, const std::string& out,
                           const std::string& extra) {
  return bin("raymcl-replay") + " --config " + source("maps/office/raymcl.yaml") +
         " --intrinsics " + kTestIntrinsics + " --log " + dir + "/" + log + " --init-tum " + dir +
         "/gt.txt --particles 500 --tum-out " + dir + "/" + out + " " + extra;
}

/// The first number group of `pattern` in `text` (-1 when absent).
long number_in(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return -1;
  return std::stol(m[1]);
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(WheelOdometryPipeline, ReplayTracksAsWellAsVoAndRejectsEverySlip) {
  std::vector<double> vo_all, wheel_all;
  for (const int seed : {4, 5, 6}) {
    const std::string dir = fresh_dir(unique_test_dir_name("wheel") + std::to_string(seed));
    const auto sim = run(sim_command(dir, seed, "both.lcm", ""));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const long slips = number_in(sim.output, R"(at 100 Hz, (\d+) slips)");
    ASSERT_GE(slips, 0) << sim.output;
    const auto no_vo = run(sim_command(dir, seed, "wheel.lcm", "--no-vo --quiet"));
    ASSERT_EQ(no_vo.exit_code, 0) << no_vo.output;

    const auto vo = run(replay_command(dir, "both.lcm", "vo.txt", "--quiet"));
    ASSERT_EQ(vo.exit_code, 0) << vo.output;
    const auto wheel =
        run(replay_command(dir, "wheel.lcm", "wheel.txt", "--odometry-channel POSE_BODY"));
    ASSERT_EQ(wheel.exit_code, 0) << wheel.output;
    // 100 Hz over 14.9 s from the first frame: 1491 poses; each slip is one rejected step.
    EXPECT_EQ(number_in(wheel.output, R"(odometry (\d+) received)"), 1491) << wheel.output;
    EXPECT_EQ(number_in(wheel.output, R"((\d+) rejected; final)"), slips) << wheel.output;
    if (slips > 0) {
      EXPECT_NE(wheel.output.find("POSE_BODY: bot_core.pose_t at"), std::string::npos);
    }
    // The VO on the log with both is not read when the wheel is the odometry input.
    const auto wheel_both = run(
        replay_command(dir, "both.lcm", "wheel_both.txt", "--odometry-channel POSE_BODY --quiet"));
    ASSERT_EQ(wheel_both.exit_code, 0) << wheel_both.output;
    EXPECT_EQ(file_text(dir + "/wheel.txt"), file_text(dir + "/wheel_both.txt"));

    // Both, the wheel first: the VO fills the frame intervals that hold a slip.
    const auto both =
        run(replay_command(dir, "both.lcm", "both.txt",
                           "--odometry-channel POSE_BODY --odometry-channel KINECT_REL_ODOMETRY"));
    ASSERT_EQ(both.exit_code, 0) << both.output;
    // The VO comes after each frame, too late for the frames the wheel covers: not counted as
    // stale; only the slips are refused. Where a slip is, the VO's delta moves the particles.
    EXPECT_EQ(number_in(both.output, R"((\d+) rejected; final)"), slips) << both.output;
    if (slips > 0) {
      EXPECT_NE(file_text(dir + "/wheel.txt"), file_text(dir + "/both.txt"));
    }
    const auto truth = service::read_tum(dir + "/gt.txt");
    const auto vo_errors = position_errors(service::read_tum(dir + "/vo.txt"), truth);
    const auto wheel_errors = position_errors(service::read_tum(dir + "/wheel.txt"), truth);
    const auto both_errors = position_errors(service::read_tum(dir + "/both.txt"), truth);
    ASSERT_EQ(vo_errors.size(), static_cast<std::size_t>(kFrames));
    ASSERT_EQ(wheel_errors.size(), static_cast<std::size_t>(kFrames));
    const double vo_median = median_of(vo_errors), wheel_median = median_of(wheel_errors);
    const double both_median = median_of(both_errors);
    std::printf(
        "seed %d: median position error VO %.3f m, wheel %.3f m, wheel then VO %.3f m "
        "(%ld slips)\n",
        seed, vo_median, wheel_median, both_median, slips);
    EXPECT_LE(wheel_median, std::max(1.5 * vo_median, vo_median + 0.02)) << "seed " << seed;
    EXPECT_LE(both_median, std::max(1.5 * vo_median, vo_median + 0.02)) << "seed " << seed;
    vo_all.insert(vo_all.end(), vo_errors.begin(), vo_errors.end());
    wheel_all.insert(wheel_all.end(), wheel_errors.begin(), wheel_errors.end());
  }
  const double vo_median = median_of(vo_all), wheel_median = median_of(wheel_all);
  std::printf("pooled: median position error VO %.3f m, wheel %.3f m\n", vo_median, wheel_median);
  EXPECT_LE(wheel_median, std::max(1.5 * vo_median, vo_median + 0.02));
  EXPECT_LT(wheel_median, 0.15);
}

TEST(WheelOdometryPipeline, TheDaemonTracksOnWheelOdometry) {
  const std::string dir = fresh_dir(unique_test_dir_name("wheel_daemon"));
  constexpr int frames = 40;  // 4 s, played in real time
  const auto sim =
      run(bin("raymcl-sim") + " --map " + source("maps/office/office.ply") +
          " --path tour --frames " + std::to_string(frames) + " --rate 10 --seed 4 --intrinsics " +
          kTestIntrinsics + " --no-rgb --platform robot --mount 0,0,1.2,-90,0,-90 --no-vo" +
          " --wheel-odometry POSE_BODY --quiet --out-log " + dir + "/in.lcm --gt-tum " + dir +
          "/gt.txt");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // A file:// bus in, a file:// log out: no network needed.
  const auto r =
      run("timeout 60 " + bin("raymcl-daemon") + " --config " + source("maps/office/raymcl.yaml") +
          " --intrinsics " + kTestIntrinsics + " --init-tum " + dir +
          "/gt.txt --particles 500 --quiet" + " --odometry-channel POSE_BODY --lcm-url 'file://" +
          dir + "/in.lcm?speed=1' --lcm-out-url 'file://" + dir + "/out.lcm?mode=w'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = read_log(dir + "/out.lcm");
  const auto estimates = decode_channel<raymcl::estimate_t>(out, "RAYMCL_ESTIMATE");
  const auto status = decode_channel<raymcl::status_t>(out, "RAYMCL_STATUS");
  ASSERT_GE(estimates.size(), static_cast<std::size_t>(frames * 0.8));
  ASSERT_FALSE(status.empty());
  // 100 Hz from the first frame to the last: 391 poses, all received, none refused.
  EXPECT_GE(status.back().odometry_received, 380);
  EXPECT_EQ(status.back().odometry_rejected, 0);
  int used = 0;
  std::vector<service::StampedPose> cameras;
  for (const auto& e : estimates) {
    used += e.odometry_used;
    cameras.push_back(
        {e.utime, make_pose({e.camera_pos[0], e.camera_pos[1], e.camera_pos[2]},
                            Eigen::Quaterniond(e.camera_orientation[0], e.camera_orientation[1],
                                               e.camera_orientation[2], e.camera_orientation[3]))});
  }
  // Every frame but the first is predicted with the wheel odometry (it waits for the pose after
  // it, at most lcm.odometry_wait_s).
  EXPECT_GE(used, static_cast<int>(estimates.size()) - 2);
  EXPECT_LT(median_of(position_errors(cameras, service::read_tum(dir + "/gt.txt"))), 0.15);
}

}  // namespace
