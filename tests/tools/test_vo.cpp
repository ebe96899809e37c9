// Runs the built raymcl-vo on logs made by raymcl-sim in the bundled office and checks its
// fovis.update_t against ground truth: the delta convention (T_prev_curr maps current-frame
// points into the previous frame), drift of the valid deltas under 5 % of the distance
// travelled, a covariance that matches the errors, the localizer tracking on raymcl-vo's VO
// instead of the simulator's, how logs are rewritten, and bad input.
//
// The requirements (issue #8: drift under 5 % of the distance, the localizer on raymcl-vo's VO
// under 0.25 m median error) are checked with the default method, rgbd-icp, on four tours
// (`--path tour`, 150 frames at 10 Hz, 320×240, Kinect noise, raymcl-sim's default surface
// texture), one test each so that ctest can run them in parallel: seed 1; seed 3 (six seconds
// along a bare wall at the start, where depth alone cannot see the forward motion: 1.7–30 m
// localizer error with depth-only `icp`); seed 5 (the largest drift, 3.5 %: three seconds walking
// straight at a wall 6–8 m away); seed 6 (1.2–6.8 m with `icp`). Seeds 1–8 all pass both
// requirements (tools/vo/README.md has the table); these four are the hardest and the old one.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/service/tum_trajectory.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::test;

const std::string kVo = bin("raymcl-vo");
const std::string kSmallIntrinsics = std::string(" --intrinsics ") + kTestIntrinsics;

/// A tour through the office without simulated VO (dir/sim.lcm, dir/gt.txt).
CommandResult simulate(const std::string& dir, int frames, int seed,
                       const std::string& extra = "") {
  return run(bin("raymcl-sim") + " --map " + source("maps/office/office.ply") +
             " --path tour --frames " + std::to_string(frames) + " --rate 10 --seed " +
             std::to_string(seed) + kSmallIntrinsics +
             " --quiet --vo-dropout 1 --vo-dropout-status missing --out-log " + dir +
             "/sim.lcm --gt-tum " + dir + "/gt.txt " + extra);
}

Pose3d delta_of(const fovis::update_t& u) {
  return make_pose(Eigen::Vector3d(u.translation[0], u.translation[1], u.translation[2]),
                   Eigen::Quaterniond(u.rotation[0], u.rotation[1], u.rotation[2], u.rotation[3]));
}

std::map<std::int64_t, Pose3d> truth_by_time(const std::string& gt_path) {
  std::map<std::int64_t, Pose3d> m;
  for (const auto& p : service::read_tum(gt_path)) m[p.utime] = p.T_map_cam;
  return m;
}

double rotation_deg(const Pose3d& T) {
  return Eigen::AngleAxisd(T.linear()).angle() * 180.0 / M_PI;
}

struct DriftReport {
  int updates = 0, valid = 0;
  double distance_m = 0.0;
  double final_error_m = 0.0;
  double mean_nees = 0.0;
};

/// Composes the VO deltas where they are ESTIMATE_VALID and the true deltas elsewhere (a
/// localizer uses its own motion model there), so the error is what the VO claimed.
DriftReport drift(const std::vector<fovis::update_t>& updates,
                  const std::map<std::int64_t, Pose3d>& truth) {
  DriftReport r;
  Pose3d estimate = Pose3d::Identity(), last_truth = Pose3d::Identity();
  bool started = false;
  double nees = 0.0;
  for (const auto& u : updates) {
    const Pose3d T_prev = truth.at(u.prev_timestamp), T_curr = truth.at(u.timestamp);
    if (!started) estimate = T_prev;
    started = true;
    const Pose3d true_delta = T_prev.inverse() * T_curr;
    ++r.updates;
    if (u.estimate_status == fovis::update_t::ESTIMATE_VALID) {
      ++r.valid;
      estimate = estimate * delta_of(u);
      Matrix6d C;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) C(i, j) = u.covariance[i][j];
      const Vector6d e = log_twist(delta_of(u).inverse() * true_delta);  // T_true = T_vo·exp(e)
      nees += e.dot(C.ldlt().solve(e));
    } else {
      estimate = estimate * true_delta;
    }
    r.distance_m += true_delta.translation().norm();
    last_truth = T_curr;
  }
  r.final_error_m = (estimate.translation() - last_truth.translation()).norm();
  r.mean_nees = r.valid > 0 ? nees / r.valid : 0.0;
  return r;
}

/// kinect.frame_msg_t of a channel (value-initialised before decoding).
std::vector<kinect::frame_msg_t> frames_of(const std::vector<LoggedEvent>& events) {
  std::vector<kinect::frame_msg_t> out;
  for (const auto& e : events) {
    if (e.channel != "KINECT_FRAME") continue;
    kinect::frame_msg_t msg{};
    if (msg.decode(e.data.data(), 0, static_cast<int>(e.data.size())) >= 0) out.push_back(msg);
  }
  return out;
}

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

class VoTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_dir(unique_test_dir_name("vo")); }
  std::string dir_;
};

TEST_F(VoTest, DeltaConventionMatchesGroundTruth) {
  // Depth only (--method icp, a log without colour) and the default colour method (rgbd-icp).
  for (const auto& [method, sim_extra] :
       {std::pair<std::string, std::string>{"icp", "--noise none --no-rgb"},
        std::pair<std::string, std::string>{"rgbd-icp", "--noise none"}}) {
    SCOPED_TRACE(method);
    ASSERT_EQ(simulate(dir_, 40, 1, sim_extra).exit_code, 0);
    const auto sim = read_log(dir_ + "/sim.lcm");
    ASSERT_TRUE(decode_channel<fovis::update_t>(sim, "KINECT_REL_ODOMETRY").empty())
        << "--vo-dropout 1 left VO in";
    const auto r = run(kVo + " --method " + method + " --log " + dir_ + "/sim.lcm --out-log " +
                       dir_ + "/vo.lcm" + kSmallIntrinsics);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto events = read_log(dir_ + "/vo.lcm");
    const auto frames = frames_of(events);
    const auto updates = decode_channel<fovis::update_t>(events, "KINECT_REL_ODOMETRY");
    ASSERT_EQ(frames.size(), 40u);
    ASSERT_EQ(updates.size(), 39u);
    const auto truth = truth_by_time(dir_ + "/gt.txt");
    std::vector<double> err_t, err_r, inverted_t;
    for (std::size_t k = 0; k < updates.size(); ++k) {
      const auto& u = updates[k];
      EXPECT_EQ(u.timestamp, frames[k + 1].timestamp);   // the current frame's time
      EXPECT_EQ(u.prev_timestamp, frames[k].timestamp);  // and the previous frame's
      if (u.estimate_status != fovis::update_t::ESTIMATE_VALID) continue;
      const Pose3d T_prev_curr = truth.at(u.prev_timestamp).inverse() * truth.at(u.timestamp);
      const Pose3d vo = delta_of(u);
      err_t.push_back((vo.translation() - T_prev_curr.translation()).norm());
      err_r.push_back(rotation_deg(vo.inverse() * T_prev_curr));
      inverted_t.push_back((vo.inverse().translation() - T_prev_curr.translation()).norm());
    }
    ASSERT_GE(err_t.size(), 20u);
    // Noise-free depth: a few millimetres a step (the walk moves 6 cm a step).
    EXPECT_LT(median_of(err_t), 0.005);
    EXPECT_LT(median_of(err_r), 0.1);
    EXPECT_GT(median_of(inverted_t), 0.08);  // the inverse convention would be twice the step off
    std::printf("%s on noise-free depth: median error %.2f mm, %.3f deg over %zu valid deltas\n",
                method.c_str(), 1e3 * median_of(err_t), median_of(err_r), err_t.size());
  }
}

class VoTour : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    dir_ = fresh_dir(unique_test_dir_name("vo_tour" + std::to_string(GetParam())));
  }
  std::string dir_;
};

TEST_P(VoTour, DriftAndLocalizerOnIt) {
  const int seed = GetParam();
  ASSERT_EQ(simulate(dir_, 150, seed).exit_code, 0);
  const auto r = run(kVo + " --log " + dir_ + "/sim.lcm --out-log " + dir_ + "/vo.lcm --tum-out " +
                     dir_ + "/vo.txt" + kSmallIntrinsics);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto updates =
      decode_channel<fovis::update_t>(read_log(dir_ + "/vo.lcm"), "KINECT_REL_ODOMETRY");
  const DriftReport d = drift(updates, truth_by_time(dir_ + "/gt.txt"));
  std::printf(
      "raymcl-vo on the office tour (seed %d): %d of %d deltas valid, %.2f m travelled, final "
      "error %.3f m "
      "(%.2f%%), mean NEES %.2f\n",
      seed, d.valid, d.updates, d.distance_m, d.final_error_m,
      100.0 * d.final_error_m / d.distance_m, d.mean_nees);
  EXPECT_EQ(d.updates, 149);
  EXPECT_GE(d.valid, 0.8 * d.updates);  // measured 90–100 % on seeds 1–8
  EXPECT_GT(d.distance_m, 6.0);
  EXPECT_LT(d.final_error_m, 0.05 * d.distance_m);
  // An honest covariance: the normalised squared error of six-dimensional deltas averages 6.
  EXPECT_GT(d.mean_nees, 1.5);
  EXPECT_LT(d.mean_nees, 20.0);
  EXPECT_EQ(service::read_tum(dir_ + "/vo.txt").size(), 150u);

  // The localizer moved by raymcl-vo's deltas (its own constant-velocity model where they are not
  // valid).
  const auto l = run(bin("raymcl-replay") + " --log " + dir_ + "/vo.lcm --config " +
                     source("maps/office/raymcl.yaml") + kSmallIntrinsics + " --init-tum " + dir_ +
                     "/gt.txt --gt " + dir_ + "/gt.txt --quiet");
  ASSERT_EQ(l.exit_code, 0) << l.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(l.output, m, std::regex("median ([0-9.]+) m"))) << l.output;
  std::printf("raymcl-replay on raymcl-vo's VO (seed %d): %s", seed, l.output.c_str());
  EXPECT_LT(std::stod(m[1]), 0.25) << l.output;
}

INSTANTIATE_TEST_SUITE_P(Office, VoTour, ::testing::Values(1, 3, 5, 6),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "seed" + std::to_string(info.param);
                         });

TEST_F(VoTest, ReplacesTheLogsVoAndKeepsEverythingElse) {
  // The simulator's own VO in, raymcl-vo's out: one update per frame after the first, each right
  // after its frame and stamped with it.
  ASSERT_EQ(run(bin("raymcl-sim") + " --map " + source("maps/office/office.ply") +
                " --path tour --frames 12 --rate 10 --seed 1" + kSmallIntrinsics +
                " --no-rgb --quiet --out-log " + dir_ + "/sim.lcm")
                .exit_code,
            0);
  const auto in = read_log(dir_ + "/sim.lcm");
  const auto r = run(kVo + " --method icp --log " + dir_ + "/sim.lcm --out-log " + dir_ +
                     "/vo.lcm" + kSmallIntrinsics);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("11 KINECT_REL_ODOMETRY events of the input replaced"), std::string::npos)
      << r.output;
  const auto out = read_log(dir_ + "/vo.lcm");
  std::map<std::string, int> in_count, out_count;
  for (const auto& e : in) ++in_count[e.channel];
  for (const auto& e : out) ++out_count[e.channel];
  EXPECT_EQ(out_count["KINECT_FRAME"], 12);
  EXPECT_EQ(out_count["GROUND_TRUTH"], in_count["GROUND_TRUTH"]);
  EXPECT_EQ(out_count["KINECT_REL_ODOMETRY"], 11);
  for (std::size_t i = 1; i < out.size(); ++i) {
    if (out[i].channel != "KINECT_REL_ODOMETRY") continue;
    EXPECT_EQ(out[i - 1].channel, "KINECT_FRAME");
    EXPECT_EQ(out[i].timestamp, out[i - 1].timestamp);
    EXPECT_GE(out[i].timestamp, out[i - 1].timestamp);
  }
}

TEST_F(VoTest, PublishesOnTheBus) {
  // LCM's file:// provider stands in for the bus: frames in from a log, updates out to another.
  ASSERT_EQ(simulate(dir_, 15, 1, "--no-rgb").exit_code, 0);
  const auto r = run("timeout 60 " + kVo + " --method icp --lcm-url 'file://" + dir_ +
                     "/sim.lcm?speed=0' --lcm-out-url 'file://" + dir_ + "/bus.lcm?mode=w'" +
                     kSmallIntrinsics);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("15 frames, 14 updates"), std::string::npos) << r.output;
  const auto events = read_log(dir_ + "/bus.lcm");
  const auto updates = decode_channel<fovis::update_t>(events, "KINECT_REL_ODOMETRY");
  EXPECT_EQ(updates.size(), 14u);
  EXPECT_EQ(events.size(), updates.size());  // only what raymcl-vo published
}

TEST_F(VoTest, BadFramesAreCountedAndSkipped) {
  ASSERT_EQ(simulate(dir_, 10, 1, "--no-rgb").exit_code, 0);
  auto events = read_log(dir_ + "/sim.lcm");
  int frame = 0;
  std::int64_t bad_time = 0, before_bad = 0;
  for (auto& e : events) {
    if (e.channel != "KINECT_FRAME") continue;
    if (frame == 4) before_bad = e.timestamp;
    if (++frame == 6) {
      e.data.resize(e.data.size() / 2);  // truncated on the wire
      bad_time = e.timestamp;
    }
  }
  write_log(dir_ + "/bad.lcm", events);
  const auto r = run(kVo + " --method icp --log " + dir_ + "/bad.lcm --out-log " + dir_ +
                     "/vo.lcm" + kSmallIntrinsics);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 frames skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("last skipped frame"), std::string::npos) << r.output;
  const auto updates =
      decode_channel<fovis::update_t>(read_log(dir_ + "/vo.lcm"), "KINECT_REL_ODOMETRY");
  ASSERT_EQ(updates.size(), 8u);
  bool bridged = false;
  for (const auto& u : updates) {
    EXPECT_NE(u.timestamp, bad_time);
    if (u.prev_timestamp == before_bad)
      bridged = u.timestamp > bad_time;  // next good frame from the last good
  }
  EXPECT_TRUE(bridged);
}

TEST_F(VoTest, ColourMethodOnAColourLog) {
  ASSERT_EQ(simulate(dir_, 30, 1).exit_code, 0);
  const auto r = run(kVo + " --method rgbd --log " + dir_ + "/sim.lcm --out-log " + dir_ +
                     "/vo.lcm" + kSmallIntrinsics);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto updates =
      decode_channel<fovis::update_t>(read_log(dir_ + "/vo.lcm"), "KINECT_REL_ODOMETRY");
  ASSERT_EQ(updates.size(), 29u);
  const DriftReport d = drift(updates, truth_by_time(dir_ + "/gt.txt"));
  EXPECT_GE(d.valid, 15);
  EXPECT_LT(d.final_error_m, 0.1 * d.distance_m);
  // Without colour the colour methods, the default among them, have nothing to work on: every
  // frame is skipped, with a reason.
  ASSERT_EQ(simulate(dir_, 5, 1, "--no-rgb").exit_code, 0);
  for (const std::string method : {" --method rgbd", ""}) {
    const auto n = run(kVo + method + " --log " + dir_ + "/sim.lcm" + kSmallIntrinsics);
    EXPECT_EQ(n.exit_code, 0) << n.output;
    EXPECT_NE(n.output.find("5 frames skipped"), std::string::npos) << method << ": " << n.output;
    EXPECT_NE(n.output.find("carries no colour image"), std::string::npos)
        << method << ": " << n.output;
  }
}

TEST_F(VoTest, BadInput) {
  auto r = run(kVo + " --log " + dir_ + "/missing.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.lcm: no such log file"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;

  write_log(dir_ + "/empty.lcm", {{1, "GROUND_TRUTH", {1, 2, 3}}});
  r = run(kVo + " --quiet --log " + dir_ + "/empty.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("empty.lcm: no frames on KINECT_FRAME"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;

  r = run(kVo + " --log " + dir_ + "/empty.lcm --out-log /nonexistent/dir/vo.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/dir/vo.lcm: cannot write LCM log"), std::string::npos)
      << r.output;

  for (const std::string args :
       {"--method sift", "--out-log x.lcm", "--intrinsics 1,2,3", "--max-depth 0.1",
        "--covariance-scale 0", "--log a.lcm --lcm-url udpm://", "--bogus",
        "--photometric-weight -1", "--max-photometric-rms 0"}) {
    r = run(kVo + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("raymcl-vo: ", 0), 0u) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
  }
}

}  // namespace
