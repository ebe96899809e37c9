// Runs the built raymcl-sim on a small map and checks what it writes: the LCM log decodes with
// the project's types and depth decoder, depth equals the engine's rendering under --noise none,
// ground truth agrees with --gt-tum and the TUM folder, VO noise / drift / dropout statistics,
// generated paths keep to free space, runs are deterministic, bad input is one line + exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bot_core/pose_t.hpp"
#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "program_runner.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

namespace fs = std::filesystem;

// 80×60: the default Kinect camera decimated by 8 (fx 525/8, principal point moved accordingly).
const std::string kSmall = "--intrinsics 80,60,65.625,65.625,39.5,29.5";

using test::ProgramResult;
using test::read_file;

/// Non-comment lines of a text file.
std::vector<std::string> data_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

Pose3d body_pose(const bot_core::pose_t& msg) {
  return make_pose(Eigen::Vector3d(msg.pos[0], msg.pos[1], msg.pos[2]),
                   Eigen::Quaterniond(msg.orientation[0], msg.orientation[1], msg.orientation[2],
                                      msg.orientation[3]));
}

/// The camera (optical frame) pose of a GROUND_TRUTH body pose: T_map_cam = T_map_body · T_body_cam
/// with the default mount.
Pose3d camera_from_body(const bot_core::pose_t& msg) {
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.linear() = R_body_optical();
  return body_pose(msg) * T_body_cam;
}

/// Every number after `"key": ` in a JSON text, in order.
std::vector<double> json_numbers(const std::string& text, const std::string& key) {
  std::vector<double> values;
  const std::regex pattern("\"" + key + "\": (-?[0-9.eE+-]+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern);
       it != std::sregex_iterator(); ++it)
    values.push_back(std::stod((*it)[1]));
  return values;
}

Pose3d vo_delta(const fovis::update_t& msg) {
  return make_pose(
      Eigen::Vector3d(msg.translation[0], msg.translation[1], msg.translation[2]),
      Eigen::Quaterniond(msg.rotation[0], msg.rotation[1], msg.rotation[2], msg.rotation[3]));
}

/// Everything of interest in a simulator log, in order.
struct Log {
  std::vector<std::string> channels;
  std::vector<std::int64_t> event_times;
  std::vector<kinect::frame_msg_t> frames;
  std::vector<fovis::update_t> vo;
  std::vector<bot_core::pose_t> truth;
};

Log read_log(const std::string& path) {
  Log log;
  lcm::LogFile file(path, "r");
  EXPECT_TRUE(file.good()) << path;
  if (!file.good()) return log;
  for (const lcm::LogEvent* e = file.readNextEvent(); e != nullptr; e = file.readNextEvent()) {
    log.channels.push_back(e->channel);
    log.event_times.push_back(e->timestamp);
    if (e->channel == "KINECT_FRAME") {
      kinect::frame_msg_t m;
      EXPECT_GT(m.decode(e->data, 0, e->datalen), 0);
      log.frames.push_back(std::move(m));
    } else if (e->channel == "KINECT_REL_ODOMETRY") {
      fovis::update_t m;
      EXPECT_GT(m.decode(e->data, 0, e->datalen), 0);
      log.vo.push_back(m);
    } else if (e->channel == "GROUND_TRUTH") {
      bot_core::pose_t m;
      EXPECT_GT(m.decode(e->data, 0, e->datalen), 0);
      log.truth.push_back(m);
    } else {
      ADD_FAILURE() << "unexpected channel " << e->channel;
    }
  }
  return log;
}

class Sim : public test::ProgramTest {
 protected:
  Sim() : ProgramTest("raymcl-sim") {}
  void SetUp() override {
    ProgramTest::SetUp();
    map_ = RAYMCL_SOURCE_DIR "/maps/room/room.ply";
    if (!fs::exists(map_)) {
      // The bundled map is not there: a plain 6 × 5 × 2.5 m room serves.
      map_ = path("room.ply");
      write_ply(test::box_room(6, 5, 2.5), map_);
    }
  }

  /// A run that must succeed.
  void run_ok(const std::string& args) const {
    const ProgramResult r = run("--map " + map_ + " --quiet " + args);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
  }

  std::string map_;
};

}  // namespace

TEST_F(Sim, LogDecodesWithTheProjectsTypesInLiveOrder) {
  run_ok(kSmall + " --frames 20 --out-log " + path("sim.lcm"));
  const Log log = read_log(path("sim.lcm"));
  ASSERT_EQ(log.frames.size(), 20u);
  ASSERT_EQ(log.truth.size(), 20u);
  ASSERT_EQ(log.vo.size(), 19u);  // none before the first frame
  // Per frame: the frame, then (from the second on) its VO update, then ground truth; event
  // time = frame time, 10 Hz from the fixed start 1e9 µs.
  std::size_t e = 0;
  for (int k = 0; k < 20; ++k) {
    const std::int64_t utime = 1'000'000'000 + 100'000 * k;
    ASSERT_EQ(log.channels[e], "KINECT_FRAME");
    EXPECT_EQ(log.event_times[e++], utime);
    if (k > 0) {
      ASSERT_EQ(log.channels[e], "KINECT_REL_ODOMETRY");
      EXPECT_EQ(log.event_times[e++], utime);
      EXPECT_EQ(log.vo[k - 1].timestamp, utime);
      EXPECT_EQ(log.vo[k - 1].prev_timestamp, utime - 100'000);
      EXPECT_EQ(log.vo[k - 1].estimate_status, fovis::update_t::ESTIMATE_VALID);
    }
    ASSERT_EQ(log.channels[e], "GROUND_TRUTH");
    EXPECT_EQ(log.event_times[e++], utime);
    EXPECT_EQ(log.truth[k].utime, utime);

    const kinect::frame_msg_t& f = log.frames[k];
    EXPECT_EQ(f.timestamp, utime);
    EXPECT_EQ(f.depth.depth_data_format, kinect::depth_msg_t::DEPTH_MM);
    EXPECT_EQ(f.depth.compression, kinect::depth_msg_t::COMPRESSION_ZLIB);
    EXPECT_EQ(f.depth.uncompressed_size, 80 * 60 * 2);
    EXPECT_EQ(f.image.image_data_format, kinect::image_msg_t::VIDEO_RGB);
    EXPECT_EQ(f.image.image_data_nbytes, 80 * 60 * 3);
    service::DepthImage depth;
    service::Rejection why;
    ASSERT_TRUE(service::decode_depth(f, depth, why)) << why.message;
    EXPECT_EQ(depth.width, 80);
    EXPECT_EQ(depth.height, 60);
    EXPECT_EQ(depth.utime, utime);
    const auto valid =
        std::count_if(depth.depth_mm.begin(), depth.depth_mm.end(), [](auto d) { return d > 0; });
    EXPECT_GT(valid, 80 * 60 / 2) << "frame " << k;
  }
  EXPECT_EQ(e, log.channels.size());

  // Without colour: VIDEO_NONE and no image bytes.
  run_ok(kSmall + " --frames 2 --no-rgb --out-log " + path("depth_only.lcm"));
  const Log depth_only = read_log(path("depth_only.lcm"));
  ASSERT_EQ(depth_only.frames.size(), 2u);
  EXPECT_EQ(depth_only.frames[0].image.image_data_format, kinect::image_msg_t::VIDEO_NONE);
  EXPECT_EQ(depth_only.frames[0].image.image_data_nbytes, 0);
}

TEST_F(Sim, NoiseNoneDepthIsTheEnginesRenderingOfTheTrajectory) {
  // A given trajectory: the sim must render exactly these poses.
  std::vector<service::StampedPose> input;
  for (int k = 0; k < 5; ++k) {
    Pose3d T = Pose3d::Identity();
    T.linear() = rpy_to_rotation(0.02 * k, 0.1, 0.4 + 0.3 * k) * R_body_optical();
    T.translation() = Eigen::Vector3d(1.5 + 0.2 * k, 1.2 + 0.1 * k, 1.4);
    input.push_back({2'000'000 + 50'000 * k, T});
  }
  service::write_tum(path("in.tum"), input);
  run_ok(kSmall + " --noise none --trajectory " + path("in.tum") + " --out-log " + path("sim.lcm") +
         " --gt-tum " + path("gt.tum"));
  const auto poses = service::read_tum(path("in.tum"));  // the same parsed doubles the sim used
  const Log log = read_log(path("sim.lcm"));
  ASSERT_EQ(log.frames.size(), poses.size());

  const Map map(load_mesh(map_));
  DepthRendererOptions options;
  options.max_range = 65.f;
  options.texture.kind = SurfaceTextureKind::kNoise;  // raymcl-sim's default --texture noise
  const DepthRenderer renderer(map, Intrinsics::parse("80,60,65.625,65.625,39.5,29.5"), options);
  options.texture.kind = SurfaceTextureKind::kNone;
  const DepthRenderer flat_renderer(map, Intrinsics::parse("80,60,65.625,65.625,39.5,29.5"),
                                    options);
  RenderedImage image, flat;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(log.frames[k].timestamp, poses[k].utime);  // the file's own times
    service::DepthImage depth;
    service::Rejection why;
    ASSERT_TRUE(service::decode_depth(log.frames[k], depth, why)) << why.message;
    renderer.render(poses[k].T_map_cam, image);
    for (std::size_t i = 0; i < depth.depth_mm.size(); ++i) {
      const float z = image.depth_m[i];
      const std::uint16_t expected =
          std::isfinite(z) ? static_cast<std::uint16_t>(std::lround(z * 1000.0)) : 0;
      ASSERT_EQ(depth.depth_mm[i], expected) << "frame " << k << " pixel " << i;
    }
    // The RGB payload is the renderer's colour image, textured: darker than the flat colours and
    // not flat within a surface.
    ASSERT_EQ(log.frames[k].image.image_data.size(), image.rgb.size());
    EXPECT_TRUE(
        std::equal(image.rgb.begin(), image.rgb.end(), log.frames[k].image.image_data.begin()));
    flat_renderer.render(poses[k].T_map_cam, flat);
    int darker = 0, lighter = 0;
    for (std::size_t i = 0; i < flat.rgb.size(); ++i) {
      darker += image.rgb[i] < flat.rgb[i];
      lighter += image.rgb[i] > flat.rgb[i];
    }
    EXPECT_EQ(lighter, 0);
    EXPECT_GT(darker, static_cast<int>(flat.rgb.size()) / 2);
  }
  // --texture none: the mesh colours as they are.
  run_ok(kSmall + " --noise none --texture none --trajectory " + path("in.tum") + " --out-log " +
         path("flat.lcm"));
  const Log flat_log = read_log(path("flat.lcm"));
  ASSERT_EQ(flat_log.frames.size(), poses.size());
  flat_renderer.render(poses.back().T_map_cam, flat);
  EXPECT_TRUE(std::equal(flat.rgb.begin(), flat.rgb.end(),
                         flat_log.frames.back().image.image_data.begin()));
  // --gt-tum repeats the input poses.
  const auto gt = service::read_tum(path("gt.tum"));
  ASSERT_EQ(gt.size(), poses.size());
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_EQ(gt[k].utime, poses[k].utime);
    EXPECT_LT((gt[k].T_map_cam.translation() - poses[k].T_map_cam.translation()).norm(), 1e-5);
  }

  // --rate resamples the file at the sensor rate: 200 ms of poses at 20 Hz = 5 frames.
  run_ok(kSmall + " --noise none --rate 20 --trajectory " + path("in.tum") + " --gt-tum " +
         path("gt20.tum"));
  const auto gt20 = service::read_tum(path("gt20.tum"));
  ASSERT_EQ(gt20.size(), 5u);
  EXPECT_EQ(gt20[1].utime - gt20[0].utime, 50'000);
}

TEST_F(Sim, GroundTruthIsTheBodyOfTheGtTumCameraAndTheTumFolderAgrees) {
  run_ok(kSmall + " --frames 20 --out-log " + path("sim.lcm") + " --gt-tum " + path("gt.tum") +
         " --tum-dir " + path("tum") + " --cloud-dir " + path("clouds"));
  const Log log = read_log(path("sim.lcm"));
  const auto gt = service::read_tum(path("gt.tum"));
  ASSERT_EQ(gt.size(), 20u);
  ASSERT_EQ(log.truth.size(), 20u);
  for (std::size_t k = 0; k < gt.size(); ++k) {
    EXPECT_EQ(gt[k].utime, log.truth[k].utime);
    const Pose3d T_map_cam = camera_from_body(log.truth[k]);
    EXPECT_LT((T_map_cam.translation() - gt[k].T_map_cam.translation()).norm(), 2e-6) << k;
    EXPECT_LT(Eigen::AngleAxisd(T_map_cam.linear().transpose() * gt[k].T_map_cam.linear()).angle(),
              1e-6)
        << k;
    // The body's X axis is the camera's viewing direction, its Z axis the camera's "up".
    const Eigen::Matrix3d R_map_body = T_map_cam.linear() * R_body_optical().transpose();
    EXPECT_LT((R_map_body.col(0) - T_map_cam.linear().col(2)).norm(), 1e-9);
    EXPECT_GT(R_map_body(2, 2), 0.9);  // a hand-held camera stays roughly upright
  }

  // TUM RGB-D folder: lists, groundtruth and 16-bit depth at 5000 per metre.
  const std::string tum = path("tum");
  const auto depth_list = data_lines(tum + "/depth.txt"), rgb_list = data_lines(tum + "/rgb.txt");
  const auto gt_list = data_lines(tum + "/groundtruth.txt");
  ASSERT_EQ(depth_list.size(), 20u);
  ASSERT_EQ(rgb_list.size(), 20u);
  ASSERT_EQ(gt_list.size(), 20u);
  EXPECT_EQ(depth_list[3], "1000.300000 depth/1000.300000.png");
  EXPECT_EQ(rgb_list[3], "1000.300000 rgb/1000.300000.png");
  EXPECT_EQ(gt_list[3], service::format_tum_line(gt[3].utime, gt[3].T_map_cam));
  for (std::size_t k = 0; k < depth_list.size(); ++k) {
    const cv::Mat png = cv::imread(tum + "/" + depth_list[k].substr(depth_list[k].find(' ') + 1),
                                   cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_16UC1);
    ASSERT_EQ(png.cols, 80);
    ASSERT_EQ(png.rows, 60);
    service::DepthImage depth;
    service::Rejection why;
    ASSERT_TRUE(service::decode_depth(log.frames[k], depth, why));
    for (int v = 0; v < 60; ++v)
      for (int u = 0; u < 80; ++u)
        ASSERT_EQ(png.at<std::uint16_t>(v, u) / 5000.0, depth.at(u, v) / 1000.0)
            << k << " " << u << "," << v;
    const cv::Mat rgb =
        cv::imread(tum + "/" + rgb_list[k].substr(rgb_list[k].find(' ') + 1), cv::IMREAD_COLOR);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    // OpenCV reads BGR; the frame carries RGB.
    const auto& data = log.frames[k].image.image_data;
    EXPECT_EQ(rgb.at<cv::Vec3b>(30, 40)[2], data[3 * (30 * 80 + 40)]);
    EXPECT_EQ(rgb.at<cv::Vec3b>(30, 40)[0], data[3 * (30 * 80 + 40) + 2]);
  }

  // PCD clouds: PCL's binary layout, organised, camera frame, NaN for no return.
  const std::string pcd = read_file(path("clouds") + "/1000.000000.pcd");
  const std::string header_end = "DATA binary\n";
  const std::size_t data_at = pcd.find(header_end);
  ASSERT_NE(data_at, std::string::npos);
  const std::string header = pcd.substr(0, data_at);
  EXPECT_NE(
      header.find(
          "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 80\n"
          "HEIGHT 60\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4800\n"),
      std::string::npos)
      << header;
  ASSERT_EQ(pcd.size() - data_at - header_end.size(), 4800u * 16u);
  // Copied out: the binary payload starts right after the text header, at no float alignment
  // (a reinterpret_cast read is a misaligned load, caught by UBSan).
  std::vector<float> point_storage(4800u * 4u);
  std::memcpy(point_storage.data(), pcd.data() + data_at + header_end.size(),
              point_storage.size() * sizeof(float));
  const float* points = point_storage.data();
  service::DepthImage depth0;
  service::Rejection why;
  ASSERT_TRUE(service::decode_depth(log.frames[0], depth0, why));
  for (int i = 0; i < 4800; ++i) {
    const float z = points[4 * i + 2];
    if (depth0.depth_mm[i] == 0) {
      EXPECT_TRUE(std::isnan(z));
    } else {
      EXPECT_FLOAT_EQ(z, depth0.depth_mm[i] / 1000.f);
      EXPECT_NEAR(points[4 * i], ((i % 80) - 39.5) / 65.625 * z, 1e-5);
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(path("clouds")), fs::directory_iterator{}), 20);
}

TEST_F(Sim, VoNoiseMatchesItsSigmaAndCovariance) {
  // Tiny images: only the VO matters here. σ is per second (a random walk): at 10 Hz a step
  // gets σ·√0.1, at 30 Hz σ·√(1/30).
  for (const int rate : {10, 30}) {
    const std::string log = path("sim" + std::to_string(rate) + ".lcm");
    run_ok(
        "--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 400 --vo-noise-trans 0.03 --vo-noise-rot 1.5 "
        "--seed 3 --rate " +
        std::to_string(rate) + " --out-log " + log);
    const Log sim = read_log(log);
    ASSERT_EQ(sim.vo.size(), 399u);
    const double dt = 1.0 / rate;
    const double st = 0.03 * std::sqrt(dt), sr = 1.5 * M_PI / 180.0 * std::sqrt(dt);
    std::vector<Vector6d> errors;
    for (std::size_t k = 0; k < sim.vo.size(); ++k) {
      const Pose3d T_true =
          camera_from_body(sim.truth[k]).inverse() * camera_from_body(sim.truth[k + 1]);
      errors.push_back(
          log_twist(T_true.inverse() * vo_delta(sim.vo[k])));  // noise in the current frame
      const double vo_dt =
          1e-6 * static_cast<double>(sim.vo[k].timestamp - sim.vo[k].prev_timestamp);
      EXPECT_NEAR(sim.vo[k].covariance[0][0], 0.03 * 0.03 * vo_dt, 1e-15);
      EXPECT_NEAR(sim.vo[k].covariance[5][5], std::pow(1.5 * M_PI / 180.0, 2) * vo_dt, 1e-15);
      EXPECT_EQ(sim.vo[k].covariance[0][1], 0.0);
    }
    const double sigmas[6] = {st, st, st, sr, sr, sr};
    const double n = static_cast<double>(errors.size());
    for (int a = 0; a < 6; ++a) {
      double sum = 0, sum2 = 0;
      for (const auto& e : errors) sum += e[a], sum2 += e[a] * e[a];
      const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
      EXPECT_NEAR(mean, 0.0, 4.0 * sigmas[a] / std::sqrt(n)) << rate << " Hz, axis " << a;
      EXPECT_NEAR(sigma, sigmas[a], 0.15 * sigmas[a]) << rate << " Hz, axis " << a;
    }
  }
}

TEST_F(Sim, VoDriftIsASlowBiasAndDropoutsFollowTheirProbability) {
  // No noise, 5 % long and 2°/m heading drift: every step is exactly biased.
  run_ok(
      "--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 60 --vo-noise-trans 0 --vo-noise-rot 0 --vo-drift "
      "0.05,2 "
      "--out-log " +
      path("drift.lcm"));
  const Log drift = read_log(path("drift.lcm"));
  ASSERT_EQ(drift.vo.size(), 59u);
  int moving = 0;
  for (std::size_t k = 0; k < drift.vo.size(); ++k) {
    const Pose3d T_true =
        camera_from_body(drift.truth[k]).inverse() * camera_from_body(drift.truth[k + 1]);
    const Pose3d T_vo = vo_delta(drift.vo[k]);
    const double travelled = T_true.translation().norm();
    EXPECT_NEAR(T_vo.translation().norm(), 1.05 * travelled, 1e-6);
    // The extra turn is about the current camera's −Y (up), 2° per metre.
    const Vector6d error = log_twist(T_true.inverse() * T_vo);
    EXPECT_NEAR(error[4], -2.0 * M_PI / 180.0 * travelled, 1e-6);
    EXPECT_NEAR(error[3], 0.0, 1e-9);
    EXPECT_NEAR(error[5], 0.0, 1e-9);
    moving += travelled > 0.01 ? 1 : 0;
  }
  EXPECT_GT(moving, 30);

  // Dropouts published as invalid (default status) ...
  run_ok("--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 301 --vo-dropout 0.3 --out-log " +
         path("invalid.lcm"));
  const Log invalid = read_log(path("invalid.lcm"));
  ASSERT_EQ(invalid.vo.size(), 300u);
  int bad = 0;
  for (const auto& u : invalid.vo) {
    if (u.estimate_status == fovis::update_t::ESTIMATE_VALID) continue;
    ++bad;
    EXPECT_EQ(u.estimate_status, fovis::update_t::ESTIMATE_INSUFFICIENT_FEATURES);
    EXPECT_EQ(u.translation[0], 0.0);
    EXPECT_EQ(u.rotation[0], 1.0);
  }
  const double spread = 4.0 * std::sqrt(300 * 0.3 * 0.7);
  EXPECT_NEAR(bad, 90, spread);
  // ... or missing: fewer messages, the rest still linking consecutive frames.
  run_ok(
      "--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 301 --vo-dropout 0.3 --vo-dropout-status missing "
      "--out-log " +
      path("missing.lcm"));
  const Log missing = read_log(path("missing.lcm"));
  EXPECT_NEAR(static_cast<double>(missing.vo.size()), 210, spread);
  for (const auto& u : missing.vo) {
    EXPECT_EQ(u.estimate_status, fovis::update_t::ESTIMATE_VALID);
    EXPECT_EQ(u.timestamp - u.prev_timestamp, 100'000);
  }
}

TEST_F(Sim, GeneratedPathsKeepToFreeSpaceWithTheirMargin) {
  const Map map(load_mesh(map_));
  FreeSpaceOptions fs_options;
  fs_options.min_height = 1.1;
  fs_options.max_height = 1.5;
  fs_options.wall_margin = 0.45;
  const FreeSpace free_space(map, fs_options);
  for (const std::string kind : {"random", "tour"}) {
    run_ok("--intrinsics 8,6,6.5,6.5,3.5,2.5 --path " + kind +
           " --length 25 --speed 0.8 --camera-height 1.1,1.5 --margin 0.45 --seed 5 --gt-tum " +
           path(kind + ".tum"));
    const auto poses = service::read_tum(path(kind + ".tum"));
    ASSERT_GT(poses.size(), 25 / 0.8 * 10 * 0.9) << kind;  // 25 m at 0.8 m/s, 10 Hz, plus turns
    double walked = 0.0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Eigen::Vector3d p = poses[k].T_map_cam.translation();
      ASSERT_TRUE(free_space.contains(p.x(), p.y()))
          << kind << " frame " << k << " at " << p.transpose();
      const double height = p.z() - free_space.floor_at(p.x(), p.y());
      EXPECT_GE(height, 1.1 - 1e-5) << kind << " frame " << k;
      EXPECT_LE(height, 1.5 + 1e-5) << kind << " frame " << k;
      // Nothing within the margin, in 64 horizontal directions.
      for (int j = 0; j < 64; ++j) {
        const double a = 2.0 * M_PI * j / 64;
        const float d =
            map.cast_ray(p.cast<float>(), Eigen::Vector3f(std::cos(a), std::sin(a), 0.f), 10.f);
        ASSERT_GE(d, 0.45f * 0.97f) << kind << " frame " << k << " direction " << j;
      }
      if (k > 0) {
        const double step = (p - poses[k - 1].T_map_cam.translation()).head<2>().norm();
        EXPECT_LE(step, 0.8 / 10 + 1e-5) << kind << " frame " << k;  // walking speed
        walked += step;
        const double turn = Eigen::AngleAxisd(poses[k - 1].T_map_cam.linear().transpose() *
                                              poses[k].T_map_cam.linear())
                                .angle();
        EXPECT_LT(turn, 0.2) << kind << " frame " << k;  // 60°/s turns plus wobble, at 10 Hz
      }
    }
    EXPECT_NEAR(walked, 25.0, 0.1) << kind;
  }
}

TEST_F(Sim, MountedCameraGroundTruthIsTheBodyOnTheMount) {
  // The camera 5 cm ahead, 10 cm right, 20 cm above the body, pitched and turned a little
  // (camera.T_body_cam's convention: xyz, then rpy_deg of the whole rotation).
  run_ok(kSmall + " --frames 30 --mount 0.05,-0.1,0.2,-100,3,-85 --out-log " + path("sim.lcm") +
         " --gt-tum " + path("gt.tum"));
  const Log log = read_log(path("sim.lcm"));
  const auto gt = service::read_tum(path("gt.tum"));
  ASSERT_EQ(gt.size(), 30u);
  ASSERT_EQ(log.truth.size(), 30u);
  Pose3d T_body_cam = Pose3d::Identity();
  T_body_cam.translation() = Eigen::Vector3d(0.05, -0.1, 0.2);
  T_body_cam.linear() = rpy_to_rotation(-100 * M_PI / 180, 3 * M_PI / 180, -85 * M_PI / 180);
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const Pose3d camera = body_pose(log.truth[k]) * T_body_cam;
    // TUM files carry 6 decimals (positions) and 9 (quaternions); the in-memory poses agree to
    // 1e-9 (tests/tools/sim/test_path_generator.cpp).
    EXPECT_LT((camera.translation() - gt[k].T_map_cam.translation()).norm(), 2e-6) << k;
    EXPECT_LT(Eigen::AngleAxisd(camera.linear().transpose() * gt[k].T_map_cam.linear()).angle(),
              1e-6)
        << k;
    EXPECT_GT((body_pose(log.truth[k]).translation() - gt[k].T_map_cam.translation()).norm(), 0.2)
        << k;
  }
}

TEST_F(Sim, RobotBodyIsLevelAtAConstantHeightWithTheCameraOnItsMount) {
  run_ok(kSmall +
         " --frames 60 --rate 30 --platform robot --body-height 0.05 --mount 0,0,0.6,-110,5,-90 "
         "--out-log " +
         path("robot.lcm") + " --gt-tum " + path("gt.tum"));
  const Log log = read_log(path("robot.lcm"));
  const auto gt = service::read_tum(path("gt.tum"));
  ASSERT_EQ(log.truth.size(), 60u);
  for (std::size_t k = 0; k < log.truth.size(); ++k) {
    const bot_core::pose_t& b = log.truth[k];
    EXPECT_EQ(b.orientation[1], 0.0) << k;  // (w, x, y, z): a turn about Z alone
    EXPECT_EQ(b.orientation[2], 0.0) << k;
    EXPECT_EQ(b.pos[2], 0.05) << k;
    EXPECT_NEAR(gt[k].T_map_cam.translation().z(), 0.65, 1e-6) << k;
    // Looking 20 degrees down (rolled 5 degrees: sin 20° · cos 5°).
    EXPECT_NEAR(-gt[k].T_map_cam.linear()(2, 2),
                std::sin(20 * M_PI / 180) * std::cos(5 * M_PI / 180), 1e-6);
  }
  // Bad robots: no camera height, a hand-held flag.
  expect_error("--map " + map_ + " --platform robot --frames 3", 2, "--mount");
  expect_error(
      "--map " + map_ + " --platform robot --mount 0,0,0.5,-90,0,-90 --wobble 1 --frames 3", 2,
      "--wobble");
  expect_error("--map " + map_ + " --body-height 0.3 --frames 3", 2, "--body-height");
}

TEST_F(Sim, KidnappedBodyJumpsAndTheVoDoesNotSeeIt) {
  // No VO noise: the VO of the kidnap step must be exactly the step before's true motion.
  const ProgramResult r =
      run("--map " + map_ + " --quiet " + kSmall +
          " --frames 150 --kidnap 4 --kidnap 9.5 --kidnap-distance 2.5 --vo-noise-trans 0 "
          "--vo-noise-rot 0 --out-log " +
          path("k.lcm") + " --info-json " + path("k.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Log log = read_log(path("k.lcm"));
  ASSERT_EQ(log.truth.size(), 150u);
  ASSERT_EQ(log.vo.size(), 149u);
  const std::string info = read_file(path("k.json"));
  const std::vector<double> frames = json_numbers(info, "frame");
  const std::vector<double> distances = json_numbers(info, "distance_m");
  ASSERT_EQ(frames, (std::vector<double>{40, 95}));
  ASSERT_EQ(distances.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto k = static_cast<std::size_t>(frames[j]);
    const Pose3d before = body_pose(log.truth[k - 1]), after = body_pose(log.truth[k]);
    const double jump = (after.translation() - before.translation()).head<2>().norm();
    EXPECT_GE(jump, 2.5);
    EXPECT_NEAR(jump, distances[j], 1e-3);
    // vo[k - 1] ends at frame k: it repeats the motion from k − 2 to k − 1.
    const Pose3d seen = vo_delta(log.vo[k - 1]);
    const Pose3d previous =
        camera_from_body(log.truth[k - 2]).inverse() * camera_from_body(log.truth[k - 1]);
    EXPECT_LT((seen.translation() - previous.translation()).norm(), 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(seen.linear().transpose() * previous.linear()).angle(), 1e-9);
    EXPECT_EQ(log.vo[k - 1].estimate_status, fovis::update_t::ESTIMATE_VALID);
  }
  // Without --quiet the kidnaps are printed.
  const ProgramResult loud =
      run("--map " + map_ + " " + kSmall + " --frames 150 --kidnap 4,9.5 --kidnap-distance 2.5");
  EXPECT_NE(loud.out.find("kidnap at 3.95 s (frame 40)"), std::string::npos) << loud.out;
  expect_error("--map " + map_ + " --frames 50 --kidnap 0", 2, "--kidnap");
  expect_error("--map " + map_ + " --frames 50 --kidnap 9", 2, "--kidnap 9");
  expect_error("--map " + map_ + " --frames 50 --kidnap 2 --kidnap-distance 40", 1,
               "--kidnap-distance");
}

TEST_F(Sim, ObstaclesAreInTheWorldAndNotInTheMap) {
  const std::string office = RAYMCL_SOURCE_DIR "/maps/office/office.ply";
  map_ = office;
  run_ok(kSmall +
         " --frames 80 --seed 4 --clutter 12 --furniture 6 --obstacle-clearance 0.7,3 "
         "--world-out " +
         path("world.ply") + " --info-json " + path("w.json") + " --gt-tum " + path("gt.tum") +
         " --out-log " + path("w.lcm"));
  // The map as the sim read it, and the world it rendered: the map's triangles plus the objects'.
  const TriangleMesh map = load_mesh(office), world = load_mesh(path("world.ply"));
  EXPECT_GT(world.triangles.size(), map.triangles.size() + 12 * 12);
  const std::string info = read_file(path("w.json"));
  // Every object at least 0.7 m (plus half its narrowest side) from the camera's walk.
  const std::regex centre(
      "\"centre\": \\[(-?[0-9.]+), (-?[0-9.]+), (-?[0-9.]+)\\], \"size\": \\[([0-9.]+), ([0-9.]+)");
  const auto gt = service::read_tum(path("gt.tum"));
  int objects = 0;
  for (auto it = std::sregex_iterator(info.begin(), info.end(), centre);
       it != std::sregex_iterator(); ++it, ++objects) {
    const Eigen::Vector2d c(std::stod((*it)[1]), std::stod((*it)[2]));
    const double half = 0.5 * std::min(std::stod((*it)[4]), std::stod((*it)[5]));
    double nearest = INFINITY;
    for (const auto& p : gt)
      nearest = std::min(nearest, (p.T_map_cam.translation().head<2>() - c).norm());
    EXPECT_GE(nearest, 0.7 + half - 1e-3) << c.transpose();
    EXPECT_LE(nearest, 3.0 + 0.1) << c.transpose();
  }
  EXPECT_EQ(objects, 18);
  // The frames show the world: rendering the map alone at a frame differs somewhere along the walk.
  const Log log = read_log(path("w.lcm"));
  const Map map_scene(map), world_scene(world);
  DepthRendererOptions options;
  options.max_range = 65.f;
  int differing = 0;
  const Intrinsics small = Intrinsics::parse("80,60,65.625,65.625,39.5,29.5");
  const DepthRenderer map_view(map_scene, small, options), world_view(world_scene, small, options);
  RenderedImage a, b;
  for (std::size_t k = 0; k < gt.size(); k += 4) {
    map_view.render(gt[k].T_map_cam, a);
    world_view.render(gt[k].T_map_cam, b);
    for (std::size_t i = 0; i < a.depth_m.size(); ++i)
      differing += std::abs(a.depth_m[i] - b.depth_m[i]) > 0.05f;
  }
  EXPECT_GT(differing, 100) << "the obstacles are seen";
}

TEST_F(Sim, FurnitureOfTheBoxListIsMovedAndRemovedInTheWorld) {
  const std::string boxes = RAYMCL_SOURCE_DIR "/maps/room/room_boxes.yaml";
  run_ok(kSmall + " --frames 20 --move-furniture " + boxes +
         " --move-count 1 --remove-count 1 --obstacle-clearance 0.4"
         " --world-out " +
         path("world.ply") + " --info-json " + path("m.json"));
  const TriangleMesh map = load_mesh(map_), world = load_mesh(path("world.ply"));
  // One box out (12 triangles), one out and back in elsewhere.
  EXPECT_EQ(world.triangles.size(), map.triangles.size() - 12);
  const std::string info = read_file(path("m.json"));
  EXPECT_NE(info.find("\"removed\": [\""), std::string::npos) << info;
  EXPECT_NE(info.find("\"kind\": \"moved\""), std::string::npos) << info;
  expect_error("--map " + map_ + " --frames 3 --move-furniture " + path("nope.yaml"), 1,
               "nope.yaml");
  expect_error("--map " + map_ +
                   " --frames 3 --move-furniture " RAYMCL_SOURCE_DIR
                   "/maps/office/office_boxes.yaml",
               1, "not in the map mesh");
  expect_error("--map " + map_ + " --frames 3 --move-count 2", 2, "--move-furniture");
}

TEST_F(Sim, VoDropoutBurstsAndNoVoAtAll) {
  run_ok(
      "--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 121 --vo-dropout-burst 1.5,4 --vo-dropout-status "
      "missing "
      "--out-log " +
      path("b.lcm") + " --info-json " + path("b.json"));
  const Log log = read_log(path("b.lcm"));
  // 12 s: three windows of 4 s, each with 1.5 s (15 updates at 10 Hz) without VO.
  EXPECT_EQ(log.vo.size(), 120u - 45u);
  const std::vector<double> starts = json_numbers(read_file(path("b.json")), "start_s");
  ASSERT_EQ(starts.size(), 3u);
  for (std::size_t w = 0; w < 3; ++w) {
    EXPECT_GE(starts[w], 4.0 * w);
    EXPECT_LE(starts[w] + 1.5, 4.0 * (w + 1));
  }
  // The longest stretch of frames without an update is a burst.
  int longest = 0;
  for (std::size_t i = 1; i < log.vo.size(); ++i)
    longest = std::max<int>(
        longest, static_cast<int>((log.vo[i].timestamp - log.vo[i - 1].timestamp) / 100'000) - 1);
  EXPECT_GE(longest, 15);
  run_ok("--intrinsics 8,6,6.5,6.5,3.5,2.5 --frames 30 --no-vo --out-log " + path("none.lcm"));
  const Log none = read_log(path("none.lcm"));
  EXPECT_EQ(none.frames.size(), 30u);
  EXPECT_TRUE(none.vo.empty());
  expect_error("--map " + map_ + " --vo-dropout-burst 5,2", 2, "--vo-dropout-burst");
}

TEST_F(Sim, DeterministicForASeedAndAnyThreadCount) {
  run_ok(kSmall + " --frames 20 --seed 9 --threads 1 --out-log " + path("a.lcm"));
  run_ok(kSmall + " --frames 20 --seed 9 --threads 2 --out-log " + path("b.lcm"));
  run_ok(kSmall + " --frames 20 --seed 10 --out-log " + path("c.lcm"));
  const std::string a = read_file(path("a.lcm")), b = read_file(path("b.lcm")),
                    c = read_file(path("c.lcm"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "same seed, different thread counts: logs differ";
  EXPECT_FALSE(a == c) << "different seeds: identical logs";
}

// Frames overlap in a pipeline (several rendered at once, written in order): a log with every
// kind of message (frames of a rig, VO with dropouts, ground truth, wheel odometry between the
// frames) and a TUM folder are the same bytes for one thread, two, and more threads than cores.
TEST_F(Sim, PipelinedFramesAreTheSameBytesForAnyThreadCount) {
  const std::string args = kSmall +
                           " --frames 24 --seed 4 --rate 30 --rig front-back --vo-dropout 0.2 "
                           "--wheel-odometry POSE_BODY --wheel-slip 2";
  std::string first_log, first_depth, first_rgb, first_png;
  for (const int threads : {1, 2, 5}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    const std::string name = "t" + std::to_string(threads);
    run_ok(args + " --threads " + std::to_string(threads) + " --out-log " + path(name + ".lcm") +
           " --tum-dir " + path(name));
    const std::string log = read_file(path(name + ".lcm"));
    const std::string depth_list = read_file(path(name + "/depth.txt"));
    const std::string rgb_list = read_file(path(name + "/rgb.txt"));
    ASSERT_FALSE(log.empty());
    ASSERT_EQ(data_lines(path(name + "/depth.txt")).size(), 24u);
    // One frame's images, the one in the middle.
    const std::string png = data_lines(path(name + "/depth.txt"))[12];
    const std::string png_bytes = read_file(path(name + "/" + png.substr(png.find(' ') + 1)));
    ASSERT_FALSE(png_bytes.empty());
    if (threads == 1) {
      first_log = log, first_depth = depth_list, first_rgb = rgb_list, first_png = png_bytes;
      continue;
    }
    EXPECT_TRUE(log == first_log) << "the log differs from the one-thread log";
    EXPECT_EQ(depth_list, first_depth);
    EXPECT_EQ(rgb_list, first_rgb);
    EXPECT_TRUE(png_bytes == first_png) << "frame 12's depth PNG differs";
  }
}

// --publish paces the frames at their stamps: the run takes at least the frames' time span, and
// the log written alongside is the log written without publishing (same messages, same order).
TEST_F(Sim, PublishingPacesTheFramesAndWritesTheSameLog) {
  const std::string args = kSmall + " --frames 12 --rate 30 --seed 3 --out-log ";
  run_ok(args + path("plain.lcm"));
  const auto start = std::chrono::steady_clock::now();
  const ProgramResult r =
      run("--map " + map_ + " " + args + path("live.lcm") + " --publish --lcm-url memq://");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(seconds, 11.0 / 30.0) << "11 frame periods at 30 Hz";
  EXPECT_NE(r.out.find("published at the frame stamps"), std::string::npos) << r.out;
  EXPECT_TRUE(read_file(path("live.lcm")) == read_file(path("plain.lcm")));
}

// Live over UDP multicast (a private network namespace, Debian's lcm-logger receiving): every
// frame arrives, in order, and none before its stamp's time after the first.
TEST_F(Sim, PublishedFramesArriveInOrderAtTheirStamps) {
  if (test::run_command("unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo'")
          .exit_code != 0)
    RAYMCL_SKIP_UNLESS_CI("cannot create a network namespace here (needs root or user namespaces)");
  if (test::run_command("command -v lcm-logger").exit_code != 0)
    RAYMCL_SKIP_UNLESS_CI("lcm-logger not installed (liblcm-bin)");
  const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";
  const int frames = 30;
  const std::string script = path("live.sh");
  std::ofstream(script) << "set -e; ip link set lo up; ip route add 224.0.0.0/4 dev lo; "
                        << "sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true; "
                        << "lcm-logger -q -f --lcm-url='" << url << "' " << path("received.lcm")
                        << " & LOGGER=$!; sleep 0.5; " << tool_ << " --map " << map_ << " --quiet "
                        << kSmall << " --frames " << frames << " --rate 30 --publish --lcm-url '"
                        << url << "'; sleep 0.5; kill -INT $LOGGER; wait $LOGGER || true\n";
  const test::CommandResult r = test::run_command("unshare -n sh " + script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // lcm-logger stamps each event with its reception time.
  std::vector<std::int64_t> frame_utime, received_us;
  lcm::LogFile file(path("received.lcm"), "r");
  ASSERT_TRUE(file.good());
  for (const lcm::LogEvent* e = file.readNextEvent(); e != nullptr; e = file.readNextEvent()) {
    if (e->channel != "KINECT_FRAME") continue;
    kinect::frame_msg_t m;
    ASSERT_GT(m.decode(e->data, 0, e->datalen), 0);
    frame_utime.push_back(m.timestamp);
    received_us.push_back(e->timestamp);
  }
  ASSERT_EQ(frame_utime.size(), static_cast<std::size_t>(frames)) << r.output;
  for (int k = 1; k < frames; ++k) {
    EXPECT_NEAR(frame_utime[k] - frame_utime[k - 1], 33'333, 1) << "frame " << k << " out of order";
    // Not early: a frame period of slack for when the logger itself read the first frame late
    // (unpaced, all 30 frames would arrive within a few milliseconds); how late a frame may be
    // depends on the machine's load, which is raymcl-bench's business, not a test's.
    EXPECT_GE(received_us[k] - received_us[0], frame_utime[k] - frame_utime[0] - 33'333)
        << "frame " << k << " went out before its time";
  }
}

TEST_F(Sim, BadArgumentsAndFilesGiveOneLineAndAnExitCode) {
  expect_error("--map " + map_ + " --bogus", 2, "bogus");
  expect_error("--map " + map_ + " --length -3", 2, "--length");
  expect_error("--map " + map_ + " --noise gaussian", 2, "--noise");
  expect_error("--map " + map_ + " --intrinsics 1,2,3", 2, "--intrinsics");
  expect_error("--map " + map_ + " --camera-height 1.8,1.0", 2, "--camera-height");
  expect_error("--map " + map_ + " --vo-dropout 2", 2, "--vo-dropout");
  expect_error("--map " + map_ + " --path spiral", 2, "--path");
  expect_error("--map " + map_ + " --texture marble", 2, "--texture");
  expect_error("--map " + map_ + " --texture-contrast 1.5", 2, "--texture-contrast");
  expect_error("--frames 3", 2, "--map");
  expect_error("--map " + path("missing.ply") + " --frames 3", 1, "missing.ply");
  expect_error("--map " + map_ + " --trajectory " + path("missing.tum"), 1, "missing.tum");
  expect_error(
      "--map " + map_ + " " + kSmall + " --frames 2 --out-log " + path("no/such/dir/x.lcm"), 1,
      "no/such/dir/x.lcm");
  // A camera that cannot fit: no free space.
  expect_error("--map " + map_ + " --camera-height 5,6 --frames 3", 1, "free space");
  const ProgramResult help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--vo-drift"), std::string::npos);
}
