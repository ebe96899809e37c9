// A two-camera rig end to end (docs/filter.md "Several cameras"): raymcl-sim renders a front and
// a back camera into one log, each on its own channel, and writes the matching cameras: list;
// raymcl-replay with it tracks the body from both cameras' frames, and with the two channels
// swapped (each camera's frames processed with the other's T_body_cam) it does not; raymcl-daemon
// reading the log at its recorded speed processes both cameras' frames, none pushed out by the
// other camera's.
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kFrames = 60;  // at 10 Hz: 6 s of the office tour

const std::string& rig_dir() {
  static const std::string dir = [] {
    const std::string d = fresh_dir(unique_test_dir_name("rig_replay_test"));
    const auto r =
        simulate_office(d, kFrames, 3, "--rig front-back --rig-config " + d + "/rig.yaml");
    if (r.exit_code != 0) ADD_FAILURE() << "raymcl-sim failed: " << r.output;
    return d;
  }();
  return dir;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// raymcl-replay of the rig log with `config`; the estimates (camera 0's pose) go to `out`.
CommandResult replay(const std::string& config, const std::string& out) {
  return run(bin("raymcl-replay") + " --config " + config + " --map " +
             source("maps/office/office.ply") + " --log " + rig_dir() + "/sim.lcm --init-tum " +
             rig_dir() + "/gt.txt --particles 500 --seed 5 --threads 2 --tum-out " + out +
             " --gt " + rig_dir() + "/gt.txt");
}

}  // namespace

TEST(RigReplay, SimWritesEachCameraOnItsChannelBetweenThePrimarysFrames) {
  const auto events = read_log(rig_dir() + "/sim.lcm");
  std::vector<std::int64_t> front, back;
  for (const auto& e : events) {
    if (e.channel == "KINECT_FRAME") front.push_back(e.timestamp);
    if (e.channel == "KINECT_FRAME_BACK") back.push_back(e.timestamp);
  }
  ASSERT_EQ(front.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(back.size(), static_cast<std::size_t>(kFrames - 1));  // none after the last frame
  for (std::size_t k = 0; k < back.size(); ++k)
    EXPECT_EQ(back[k], front[k] + 50000) << k;  // half of the 100 ms period
  const std::string rig = text_of(rig_dir() + "/rig.yaml");
  EXPECT_NE(rig.find("channel: KINECT_FRAME_BACK"), std::string::npos) << rig;
  EXPECT_NE(rig.find("rpy_deg: [-90, -0, 90]"), std::string::npos) << rig;  // looking backwards
}

TEST(RigReplay, BothCamerasTrackTheBodyAndSwappedChannelsDoNot) {
  const std::string rig = rig_dir() + "/rig.yaml";
  const auto r = replay(rig, rig_dir() + "/est.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto estimates = service::read_tum(rig_dir() + "/est.txt");
  EXPECT_EQ(estimates.size(), static_cast<std::size_t>(2 * kFrames - 1)) << r.output;
  const auto truth = service::read_tum(rig_dir() + "/gt.txt");
  const auto errors = position_errors(estimates, truth);
  ASSERT_EQ(errors.size(), estimates.size());
  EXPECT_LT(median_of(errors), 0.15) << r.output;

  // The same rig with the channels exchanged: KINECT_FRAME's frames weighed as if seen by the
  // back camera and the other way round.
  std::string swapped = text_of(rig);
  const auto front_at = swapped.find("channel: KINECT_FRAME\n");
  const auto back_at = swapped.find("channel: KINECT_FRAME_BACK\n");
  ASSERT_NE(front_at, std::string::npos);
  ASSERT_NE(back_at, std::string::npos);
  swapped.replace(back_at, std::string("channel: KINECT_FRAME_BACK").size(),
                  "channel: KINECT_FRAME");
  swapped.replace(front_at, std::string("channel: KINECT_FRAME").size(),
                  "channel: KINECT_FRAME_BACK");
  { std::ofstream(rig_dir() + "/swapped.yaml") << swapped; }
  const auto s = replay(rig_dir() + "/swapped.yaml", rig_dir() + "/swapped.txt");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const auto wrong = position_errors(service::read_tum(rig_dir() + "/swapped.txt"), truth);
  EXPECT_GT(median_of(wrong), 0.5) << s.output;
}

TEST(RigReplay, TheDaemonProcessesEveryCamerasFramesLive) {
  // A file:// input played at its recorded speed (10 Hz front, 10 Hz back), outputs to a log.
  const std::string out = rig_dir() + "/daemon_out.lcm";
  const auto r = run("timeout 60 " + bin("raymcl-daemon") + " --config " + rig_dir() +
                     "/rig.yaml --map " + source("maps/office/office.ply") + " --init-tum " +
                     rig_dir() + "/gt.txt --particles 500 --quiet --lcm-url 'file://" + rig_dir() +
                     "/sim.lcm?speed=1' --lcm-out-url 'file://" + out + "?mode=w'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto events = read_log(out);
  const auto estimates = decode_channel<raymcl::estimate_t>(events, "RAYMCL_ESTIMATE");
  const auto status = decode_channel<raymcl::status_t>(events, "RAYMCL_STATUS");
  int per_camera[2] = {0, 0};
  std::vector<service::StampedPose> camera0;
  for (const auto& e : estimates) {
    ASSERT_TRUE(e.camera_index == 0 || e.camera_index == 1) << int{e.camera_index};
    ++per_camera[e.camera_index];
    camera0.push_back(
        {e.utime, make_pose({e.camera_pos[0], e.camera_pos[1], e.camera_pos[2]},
                            Eigen::Quaterniond(e.camera_orientation[0], e.camera_orientation[1],
                                               e.camera_orientation[2], e.camera_orientation[3]))});
  }
  // Each camera's frames are processed (nearly all: the daemon keeps up at 20 steps/s).
  EXPECT_GE(per_camera[0], kFrames * 0.9) << r.output;
  EXPECT_GE(per_camera[1], (kFrames - 1) * 0.9) << r.output;
  ASSERT_FALSE(status.empty());
  const auto& last = status.back();
  EXPECT_EQ(last.frames_received,
            last.frames_processed + last.frames_dropped + last.frames_rejected);
  EXPECT_LE(last.frames_dropped, kFrames / 10);
  EXPECT_LT(median_of(position_errors(camera0, service::read_tum(rig_dir() + "/gt.txt"))), 0.2);
}
