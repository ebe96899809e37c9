// Runs the built raymcl-import on folders the test writes itself (7-Scenes layout), on a TUM
// RGB-D folder raymcl-sim writes, and on the redkitchen frames when present; decodes the log with
// the project's types and depth decoder and checks frame count, times, depths, ground truth and
// VO against the folder; bad folders give one line, a non-zero exit and no log.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "program_runner.hpp"
#include "raymcl/pose.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace raymcl;
using raymcl::test::ProgramResult;

constexpr int kWidth = 64, kHeight = 48;

/// One decoded log: every event by channel, in order.
struct DecodedLog {
  std::vector<std::int64_t> event_utimes;  ///< KINECT_FRAME event times.
  std::vector<kinect::frame_msg_t> frames;
  std::vector<service::DepthImage> depths;
  std::vector<fovis::update_t> vo;
  std::vector<bot_core::pose_t> truth;
  std::vector<std::string> order;  ///< Channel of every event.
};

DecodedLog read_log(const std::string& path) {
  DecodedLog out;
  lcm::LogFile log(path, "r");
  EXPECT_TRUE(log.good()) << path;
  if (!log.good()) return out;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    out.order.push_back(e->channel);
    if (e->channel == "KINECT_FRAME") {
      kinect::frame_msg_t msg;
      EXPECT_GE(msg.decode(e->data, 0, e->datalen), 0);
      service::DepthImage depth;
      service::Rejection why;
      EXPECT_TRUE(service::decode_depth(msg, depth, why)) << why.message;
      out.event_utimes.push_back(e->timestamp);
      out.frames.push_back(msg);
      out.depths.push_back(depth);
    } else if (e->channel == "KINECT_REL_ODOMETRY") {
      fovis::update_t msg;
      EXPECT_GE(msg.decode(e->data, 0, e->datalen), 0);
      out.vo.push_back(msg);
    } else if (e->channel == "GROUND_TRUTH") {
      bot_core::pose_t msg;
      EXPECT_GE(msg.decode(e->data, 0, e->datalen), 0);
      out.truth.push_back(msg);
    }
  }
  return out;
}

/// The depth pattern of synthetic frame `i`: a slope with holes, one 65535 (7-Scenes' "no
/// return") per row.
cv::Mat synthetic_depth(int i) {
  cv::Mat depth(kHeight, kWidth, CV_16UC1);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      depth.at<std::uint16_t>(v, u) =
          (u + v) % 17 == 0 ? 0 : static_cast<std::uint16_t>(800 + 10 * u + 7 * v + 31 * i);
  for (int v = 0; v < kHeight; ++v) depth.at<std::uint16_t>(v, (v * 5) % kWidth) = 65535;
  return depth;
}

/// Camera pose of synthetic frame `i`: walking along x at 1 m/s (30 Hz) and turning slowly.
Pose3d synthetic_pose(int i) {
  return make_pose_rpy(i / 30.0, 0.02 * i, 1.2, -1.6, 0.01 * i, -1.5 + 0.03 * i);
}

class Import : public raymcl::test::ProgramTest {
 protected:
  Import() : ProgramTest("raymcl-import") {}

  /// A 7-Scenes folder of `frames` frames (with colour JPEGs) and camera-intrinsics.txt.
  std::string seven_scenes(int frames, const std::string& name = "scene") {
    const std::string dir = path(name);
    fs::create_directories(dir);
    for (int i = 0; i < frames; ++i) {
      char number[16];
      std::snprintf(number, sizeof number, "%06d", i);
      const std::string stem = dir + "/frame-" + number;
      EXPECT_TRUE(cv::imwrite(stem + ".depth.png", synthetic_depth(i)));
      cv::Mat colour(kHeight, kWidth, CV_8UC3, cv::Scalar(20 * i, 100, 200));
      EXPECT_TRUE(cv::imwrite(stem + ".color.jpg", colour));
      std::ofstream pose(stem + ".pose.txt");
      const Eigen::Matrix4d M = synthetic_pose(i).matrix();
      pose.precision(17);
      for (int r = 0; r < 4; ++r)
        pose << M(r, 0) << " " << M(r, 1) << " " << M(r, 2) << " " << M(r, 3) << "\n";
    }
    std::ofstream(dir + "/camera-intrinsics.txt") << "58.5 0 32\n0 58.5 24\n0 0 1\n";
    return dir;
  }

  void expect_no_log(const std::string& log) const {
    EXPECT_FALSE(fs::exists(log)) << log;
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
  }
};

Pose3d camera_of(const bot_core::pose_t& msg) {
  // GROUND_TRUTH is the body; the default mount puts the camera at the body origin with
  // R_body_optical.
  Pose3d T_map_body = make_pose(Eigen::Vector3d(msg.pos[0], msg.pos[1], msg.pos[2]),
                                Eigen::Quaterniond(msg.orientation[0], msg.orientation[1],
                                                   msg.orientation[2], msg.orientation[3]));
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = R_body_optical();
  return T_map_body * T_body_cam;
}

TEST_F(Import, SevenScenesFolderBecomesALogOfItsFramesTimesDepthsAndTruth) {
  const std::string dir = seven_scenes(6);
  const ProgramResult r = run("--frames " + dir + " --out-log " + path("out.lcm") +
                              " --vo synthetic --gt-tum " + path("gt.tum") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 frames 64x48"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(30.0 Hz)"), std::string::npos) << r.out;
  const DecodedLog log = read_log(path("out.lcm"));
  ASSERT_EQ(log.frames.size(), 6u);
  ASSERT_EQ(log.truth.size(), 6u);
  ASSERT_EQ(log.vo.size(), 5u);
  // Per frame: the frame, its VO (from the second on), its ground truth.
  EXPECT_EQ(log.order[0], "KINECT_FRAME");
  EXPECT_EQ(log.order[1], "GROUND_TRUTH");
  EXPECT_EQ(log.order[2], "KINECT_FRAME");
  EXPECT_EQ(log.order[3], "KINECT_REL_ODOMETRY");
  EXPECT_EQ(log.order[4], "GROUND_TRUTH");
  for (int i = 0; i < 6; ++i) {
    const std::int64_t utime = std::llround(i * 1e6 / 30.0);  // 7-Scenes: frame i at i / 30 s
    EXPECT_EQ(log.event_utimes[i], utime);
    EXPECT_EQ(log.frames[i].timestamp, utime);
    EXPECT_EQ(log.truth[i].utime, utime);
    EXPECT_EQ(log.frames[i].depth.depth_data_format, kinect::depth_msg_t::DEPTH_MM);
    EXPECT_EQ(log.frames[i].depth.compression, kinect::depth_msg_t::COMPRESSION_ZLIB);
    EXPECT_EQ(log.frames[i].image.image_data_format, kinect::image_msg_t::VIDEO_NONE);
    const cv::Mat expected = synthetic_depth(i);
    const service::DepthImage& depth = log.depths[i];
    ASSERT_EQ(depth.width, kWidth);
    ASSERT_EQ(depth.height, kHeight);
    int mismatches = 0;
    for (int v = 0; v < kHeight; ++v)
      for (int u = 0; u < kWidth; ++u) {
        const std::uint16_t raw = expected.at<std::uint16_t>(v, u);
        mismatches += depth.at(u, v) != (raw == 65535 ? 0 : raw);
      }
    EXPECT_EQ(mismatches, 0) << "frame " << i;
    // GROUND_TRUTH is the body pose of the file's camera pose.
    const Pose3d T = camera_of(log.truth[i]);
    EXPECT_TRUE(T.translation().isApprox(synthetic_pose(i).translation(), 1e-9));
    EXPECT_TRUE(T.linear().isApprox(synthetic_pose(i).linear(), 1e-9));
    if (i > 0) {
      // Body velocity by finite differences: 1 m/s along x (the times are whole microseconds).
      EXPECT_NEAR(log.truth[i].vel[0], 1.0, 1e-4);
      // VO: the true delta within its noise (0.016 m/√s by default: 2.9 mm per 1/30 s step).
      const fovis::update_t& vo = log.vo[i - 1];
      EXPECT_EQ(vo.timestamp, utime);
      EXPECT_EQ(vo.prev_timestamp, std::llround((i - 1) * 1e6 / 30.0));
      EXPECT_EQ(vo.estimate_status, fovis::update_t::ESTIMATE_VALID);
      const Pose3d truth_delta = synthetic_pose(i - 1).inverse() * synthetic_pose(i);
      const Eigen::Vector3d t(vo.translation[0], vo.translation[1], vo.translation[2]);
      EXPECT_LT((t - truth_delta.translation()).norm(), 0.03);
      const double dt = (vo.timestamp - vo.prev_timestamp) * 1e-6;
      EXPECT_NEAR(vo.covariance[0][0], 0.016 * 0.016 * dt, 1e-12);
    }
  }
  // The ground truth as a TUM file: the camera poses at the frame times.
  const auto gt = service::read_tum(path("gt.tum"));
  ASSERT_EQ(gt.size(), 6u);
  EXPECT_EQ(gt[3].utime, 100'000);
  EXPECT_TRUE(gt[3].T_map_cam.translation().isApprox(synthetic_pose(3).translation(), 1e-5));
}

TEST_F(Import, SelectsFramesPassesJpegThroughAndMovesPosesIntoAMap) {
  const std::string dir = seven_scenes(6);
  // A map frame 1 m up and turned 90° about z.
  std::ofstream(path("T.txt")) << "0 -1 0 0\n1 0 0 0\n0 0 1 1\n0 0 0 1\n";
  const ProgramResult r =
      run("--frames " + dir + " --first 1 --step 2 --rgb --rate 10 --start-utime 5000000 " +
          "--transform " + path("T.txt") + " --out-log " + path("out.lcm") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const DecodedLog log = read_log(path("out.lcm"));
  ASSERT_EQ(log.frames.size(), 3u);  // frames 1, 3, 5
  EXPECT_TRUE(log.vo.empty());       // VO only with --vo synthetic
  for (int k = 0; k < 3; ++k) {
    const int i = 1 + 2 * k;
    EXPECT_EQ(log.frames[k].timestamp, 5'000'000 + 100'000 * i);
    EXPECT_EQ(log.frames[k].image.image_data_format, kinect::image_msg_t::VIDEO_RGB_JPEG);
    EXPECT_EQ(log.frames[k].image.width, kWidth);
    char name[64];
    std::snprintf(name, sizeof name, "/frame-%06d.color.jpg", i);
    const std::string jpeg = raymcl::test::read_file(dir + name);
    EXPECT_EQ(
        std::string(log.frames[k].image.image_data.begin(), log.frames[k].image.image_data.end()),
        jpeg);
    const Eigen::Vector3d p = synthetic_pose(i).translation();
    EXPECT_TRUE(camera_of(log.truth[k])
                    .translation()
                    .isApprox(Eigen::Vector3d(-p.y(), p.x(), p.z() + 1.0), 1e-9));
  }
}

TEST_F(Import, TumFolderOfTheSimulatorMatchesItsOwnLog) {
  const std::string room = raymcl::test::source_path("maps/room/room.ply");
  ProgramResult r = raymcl::test::run_program(
      "raymcl-sim",
      "--map " + room + " --frames 5 --rate 30 --intrinsics 80,60,65.6,65.6,39.5,29.5 " +
          "--tum-dir " + path("tum") + " --out-log " + path("sim.lcm") + " --quiet",
      dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("--tum " + path("tum") + " --out-log " + path("out.lcm") + " --gt-tum " + path("gt.tum") +
          " --check-map " + room + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  // The frames explain themselves in the map they were rendered from (up to the Kinect noise).
  EXPECT_NE(r.out.find("room.ply at the true poses: 9"), std::string::npos) << r.out;
  const DecodedLog sim = read_log(path("sim.lcm")), imported = read_log(path("out.lcm"));
  ASSERT_EQ(imported.frames.size(), 5u);
  ASSERT_EQ(sim.frames.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(imported.frames[k].timestamp, sim.frames[k].timestamp);
    EXPECT_EQ(imported.depths[k].depth_mm, sim.depths[k].depth_mm) << k;  // 5000/m and back
    EXPECT_TRUE(camera_of(imported.truth[k]).isApprox(camera_of(sim.truth[k]), 1e-5));
  }
  const auto gt = service::read_tum(path("gt.tum"));
  const auto folder_gt = service::read_tum(path("tum/groundtruth.txt"));
  ASSERT_EQ(gt.size(), folder_gt.size());
  EXPECT_EQ(gt.back().utime, folder_gt.back().utime);
}

TEST_F(Import, BadFoldersGiveOneLineAndNoLog) {
  const std::string log = path("out.lcm");
  expect_error("--out-log " + log, 2, "give the recording");
  expect_error("--frames " + path("x"), 2, "--out-log");
  expect_error("--frames " + path("x") + " --out-log " + log + " --vo magic", 2, "--vo");
  expect_error("--frames " + path("x") + " --out-log " + log + " --first 5 --last 2", 2, "--last");
  expect_error("--frames " + path("x") + " --out-log " + log, 1, "x: no such folder");

  std::string dir = seven_scenes(4, "no_pose");
  fs::remove(dir + "/frame-000002.pose.txt");
  expect_error("--frames " + dir + " --out-log " + log, 1,
               "frame-000002.pose.txt: missing (frame 2 has a depth image but no pose)");
  dir = seven_scenes(4, "gap");
  fs::remove(dir + "/frame-000001.depth.png");
  expect_error("--frames " + dir + " --out-log " + log, 1, "frame-000001.depth.png: missing");
  dir = seven_scenes(4, "truncated");
  const std::string png = raymcl::test::read_file(dir + "/frame-000003.depth.png");
  std::ofstream(dir + "/frame-000003.depth.png", std::ios::binary) << png.substr(0, 100);
  expect_error("--frames " + dir + " --out-log " + log, 1, "frame-000003.depth.png: truncated");
  dir = seven_scenes(4, "eight_bit");
  cv::imwrite(dir + "/frame-000002.depth.png", cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(9)));
  expect_error("--frames " + dir + " --out-log " + log, 1, "not a 16-bit greyscale depth image");
  dir = seven_scenes(4, "no_intrinsics");
  fs::remove(dir + "/camera-intrinsics.txt");
  expect_error("--frames " + dir + " --out-log " + log, 1,
               "camera-intrinsics.txt: missing; give the camera as --intrinsics");
  dir = seven_scenes(4, "bad_pose");
  std::ofstream(dir + "/frame-000001.pose.txt") << "-inf -inf -inf -inf\n";
  expect_error("--frames " + dir + " --out-log " + log, 1, "frame-000001.pose.txt: expected a 4x4");
  // --rgb without colour images.
  dir = seven_scenes(2, "no_colour");
  fs::remove(dir + "/frame-000001.color.jpg");
  expect_error("--frames " + dir + " --rgb --out-log " + log, 1, "no colour image beside it");
  expect_no_log(log);
  // An unwritable log.
  expect_error("--frames " + seven_scenes(2, "fine") + " --out-log " + path("no/such/dir.lcm"), 1,
               "no/such/dir.lcm");
}

TEST_F(Import, RedkitchenFramesMatchTheFolder) {
  const std::string dir = RAYMCL_SHARED_DATA_DIR "/redkitchen";
  if (!fs::exists(dir + "/frame-000000.depth.png")) RAYMCL_SKIP_ALLOWED("no " << dir);
  const ProgramResult r = run("--frames " + dir +
                              " --intrinsics 640,480,585,585,320,240 --first 20 --last 29 --rgb "
                              "--vo synthetic --out-log " +
                              path("kitchen.lcm") + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const DecodedLog log = read_log(path("kitchen.lcm"));
  ASSERT_EQ(log.frames.size(), 10u);
  EXPECT_EQ(log.vo.size(), 9u);
  for (int k = 0; k < 10; ++k) {
    const int i = 20 + k;
    EXPECT_EQ(log.frames[k].timestamp, std::llround(i * 1e6 / 30.0));
    char name[64];
    std::snprintf(name, sizeof name, "/frame-%06d.depth.png", i);
    const cv::Mat png = cv::imread(dir + name, cv::IMREAD_ANYDEPTH);
    ASSERT_EQ(png.type(), CV_16UC1);
    int mismatches = 0, valid = 0;
    for (int v = 0; v < png.rows; ++v)
      for (int u = 0; u < png.cols; ++u) {
        const std::uint16_t raw = png.at<std::uint16_t>(v, u);
        mismatches += log.depths[k].at(u, v) != (raw == 65535 ? 0 : raw);
        valid += log.depths[k].at(u, v) != 0;
      }
    EXPECT_EQ(mismatches, 0) << name;
    EXPECT_GT(valid, 200000) << name;  // Real Kinect frames: most pixels have depth.
    EXPECT_EQ(log.frames[k].image.image_data_format, kinect::image_msg_t::VIDEO_RGB_JPEG);
  }
}

}  // namespace
