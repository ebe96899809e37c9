// raymcl-replay over simulated logs (issue 4): accuracy, determinism, outputs, bad messages.
#include <gtest/gtest.h>

#include <cmath>

#include "bot_core/pose_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/estimate_t.hpp"
#include "raymcl/particles_t.hpp"
#include "raymcl/status_t.hpp"

using namespace raymcl;
using namespace raymcl::test;

namespace {

constexpr int kFrames = 80;

/// One simulated log shared by the tests of this file.
const std::string& sim_dir() {
  static const std::string dir = [] {
    const std::string d = fresh_dir(unique_test_dir_name("replay_test"));
    const auto r = simulate_office(d, kFrames);
    if (r.exit_code != 0) ADD_FAILURE() << "raymcl-sim failed: " << r.output;
    return d;
  }();
  return dir;
}

std::string replay_command(const std::string& log, const std::string& out_prefix,
                           const std::string& extra = "") {
  return bin("raymcl-replay") + " --config " + source("maps/office/raymcl.yaml") +
         " --intrinsics " + kTestIntrinsics + " --log " + log + " --init-tum " + sim_dir() +
         "/gt.txt --particles 500 --tum-out " + out_prefix + ".txt --out-log " + out_prefix +
         ".lcm " + extra;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Replay, MedianErrorUnder15cmWith500Particles) {
  const std::string out = sim_dir() + "/est";
  const auto r = run(replay_command(sim_dir() + "/sim.lcm", out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto estimates = service::read_tum(out + ".txt");
  EXPECT_EQ(estimates.size(), static_cast<std::size_t>(kFrames));
  const auto errors = position_errors(estimates, service::read_tum(sim_dir() + "/gt.txt"));
  ASSERT_EQ(errors.size(), estimates.size());
  EXPECT_LT(median_of(errors), 0.15);
  EXPECT_NE(r.output.find("80 frames processed"), std::string::npos) << r.output;
}

TEST(Replay, DeterministicForAnyThreadCount) {
  const auto a =
      run(replay_command(sim_dir() + "/sim.lcm", sim_dir() + "/det1", "--threads 1 --quiet"));
  const auto b =
      run(replay_command(sim_dir() + "/sim.lcm", sim_dir() + "/det2", "--threads 2 --quiet"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const std::string t1 = file_text(sim_dir() + "/det1.txt");
  EXPECT_GT(t1.size(), 1000u);
  EXPECT_EQ(t1, file_text(sim_dir() + "/det2.txt"));
}

TEST(Replay, OutLogCarriesEveryOutputWithInputTimestamps) {
  const std::string out = sim_dir() + "/outlog";
  const auto r = run(replay_command(sim_dir() + "/sim.lcm", out, "--quiet"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto input = read_log(sim_dir() + "/sim.lcm");
  const auto output = read_log(out + ".lcm");
  std::vector<std::int64_t> frame_times;
  for (const auto& e : input)
    if (e.channel == "KINECT_FRAME") frame_times.push_back(e.timestamp);
  const auto estimates = decode_channel<raymcl::estimate_t>(output, "RAYMCL_ESTIMATE");
  const auto poses = decode_channel<bot_core::pose_t>(output, "RAYMCL_POSE");
  const auto particles = decode_channel<raymcl::particles_t>(output, "RAYMCL_PARTICLES");
  const auto status = decode_channel<raymcl::status_t>(output, "RAYMCL_STATUS");
  ASSERT_EQ(estimates.size(), frame_times.size());
  ASSERT_EQ(poses.size(), frame_times.size());
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    EXPECT_EQ(estimates[i].frame_index, static_cast<std::int64_t>(i));
    EXPECT_EQ(estimates[i].utime, poses[i].utime);
    const double qn =
        std::hypot(std::hypot(estimates[i].orientation[0], estimates[i].orientation[1]),
                   std::hypot(estimates[i].orientation[2], estimates[i].orientation[3]));
    EXPECT_NEAR(qn, 1.0, 1e-9);
    EXPECT_GT(estimates[i].particle_count, 0);
    EXPECT_GE(estimates[i].covariance[0][0], 0.0);
  }
  // Output events carry the input frames' log timestamps.
  std::vector<std::int64_t> estimate_times;
  for (const auto& e : output)
    if (e.channel == "RAYMCL_ESTIMATE") estimate_times.push_back(e.timestamp);
  EXPECT_EQ(estimate_times, frame_times);
  // Particles throttled to 2 Hz over an 8 s log, capped at 2000.
  EXPECT_GE(particles.size(), 14u);
  EXPECT_LE(particles.size(), 18u);
  for (const auto& p : particles) {
    EXPECT_LE(p.n, 2000);
    EXPECT_EQ(p.n, static_cast<int>(p.x.size()));
  }
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().frames_processed, kFrames);
  EXPECT_EQ(status.back().frames_received, kFrames);
  EXPECT_EQ(status.back().odometry_received, kFrames - 1);
}

TEST(Replay, BadMessagesAreCountedAndSkipped) {
  const int injected = write_corrupted_log(sim_dir() + "/sim.lcm", sim_dir() + "/corrupted.lcm");
  EXPECT_EQ(injected, kFrames / 10);
  const std::string out = sim_dir() + "/bad";
  const auto r = run(replay_command(sim_dir() + "/corrupted.lcm", out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto status = decode_channel<raymcl::status_t>(read_log(out + ".lcm"), "RAYMCL_STATUS");
  ASSERT_FALSE(status.empty());
  const auto& s = status.back();
  EXPECT_EQ(s.frames_processed, kFrames);
  EXPECT_EQ(s.messages_undecodable, 3 * injected);  // truncated, wrong hash, claimed size
  EXPECT_EQ(s.frames_rejected, 2 * injected);       // zlib bomb, wrong size
  EXPECT_GE(s.odometry_rejected, injected);         // NaN
  std::map<std::string, std::int64_t> reasons;
  for (int i = 0; i < s.n_reasons; ++i) reasons[s.reason[i]] = s.reason_count[i];
  // A frame cut in half ends inside its depth payload: its claimed size is beyond the data.
  EXPECT_EQ(reasons["truncated"] + reasons["claimed_size"], 2 * injected);
  EXPECT_EQ(reasons["bad_hash"], injected);
  EXPECT_EQ(reasons["stale"], 0) << "a bad frame made a good one go without its VO";
  EXPECT_EQ(reasons["zlib"], injected);
  EXPECT_EQ(reasons["wrong_size"], injected);
  EXPECT_EQ(reasons["non_finite"], injected);
  // And it kept localizing.
  const auto errors =
      position_errors(service::read_tum(out + ".txt"), service::read_tum(sim_dir() + "/gt.txt"));
  EXPECT_LT(median_of(errors), 0.15);
}

TEST(Replay, BadArgumentsAndFiles) {
  auto r = run(bin("raymcl-replay") + " --bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("raymcl-replay: "), std::string::npos);
  r = run(bin("raymcl-replay") + " --map " + source("maps/room/room.ply"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--log is required"), std::string::npos) << r.output;
  r = run(bin("raymcl-replay") + " --map " + source("maps/room/room.ply") +
          " --log /nonexistent.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.lcm"), std::string::npos) << r.output;
  r = run(bin("raymcl-replay") + " --map /nonexistent.ply --log " + sim_dir() + "/sim.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.ply"), std::string::npos) << r.output;
  r = run(bin("raymcl-replay") + " --map " + source("maps/room/room.ply") + " --log " + sim_dir() +
          "/sim.lcm --init-pose 1,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--init-pose"), std::string::npos) << r.output;
}

// A new user's first run: intrinsics of another aspect ratio refuse every frame, and the run
// fails saying why; intrinsics of the same camera at another resolution are scaled to the
// frames (the log's frames are 320x240).
TEST(Replay, AFirstRunWhoseEveryFrameIsRefusedFailsSayingWhy) {
  const std::string common = bin("raymcl-replay") + " --config " +
                             source("maps/office/raymcl.yaml") + " --log " + sim_dir() +
                             "/sim.lcm --init-tum " + sim_dir() + "/gt.txt --particles 300";
  auto r = run(common + " --intrinsics 320,180,262.5,262.5,159.5,89.5");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("0 frames processed: " + std::to_string(kFrames) + " received, " +
                          std::to_string(kFrames) +
                          " rejected: wrong_size: KINECT_FRAME: depth "
                          "frame is 320x240, intrinsics say 320x180 (another aspect ratio)"),
            std::string::npos)
      << r.output;

  const std::string out = sim_dir() + "/scaled.txt";
  r = run(common + " --intrinsics 640,480,525,525,319.5,239.5 --tum-out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(kFrames) + " frames processed"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("depth frames are 320x240: intrinsics 640x480 scaled"), std::string::npos)
      << r.output;
  const auto errors =
      position_errors(service::read_tum(out), service::read_tum(sim_dir() + "/gt.txt"));
  ASSERT_EQ(errors.size(), static_cast<std::size_t>(kFrames));
  EXPECT_LT(median_of(errors), 0.15);
}
