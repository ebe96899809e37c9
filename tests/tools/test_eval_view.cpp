// Runs the built raymcl-eval and raymcl-view on a short simulated log of the bundled room:
// per-run JSON with every key and values in range, PNG plots and pictures of the stated size,
// one-line errors with exit 2 for bad arguments and 1 for bad files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "program_runner.hpp"
#include "raymcl/depth_renderer.hpp"
#include "raymcl/map.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace raymcl;

const std::string kBin = RAYMCL_BINARY_DIR "/bin/";
const std::string kSource = RAYMCL_SOURCE_DIR;
const std::string kRoom = kSource + "/maps/room/room.ply";
const std::string kConfig = kSource + "/maps/room/raymcl.yaml";
constexpr int kFrames = 30;

using test::ProgramResult;
using test::read_file;

// Without raymcl-sim: the same kind of log made here, noise-free — a straight walk through the
// room's free space with exact VO (kinect.frame_msg_t DEPTH_MM, fovis.update_t).
void write_synthetic_log(const std::string& log_path, const std::string& gt_path) {
  Map map(load_mesh(kRoom));
  const Intrinsics intrinsics;
  DepthRendererOptions render_options;
  render_options.colors = false;
  render_options.normals = false;
  const DepthRenderer renderer(map, intrinsics, render_options);
  lcm::LogFile log(log_path, "w");
  ASSERT_TRUE(log.good());
  std::vector<service::StampedPose> truth;
  std::int64_t event = 0;
  const auto write = [&](const std::string& channel, const auto& msg, std::int64_t utime) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent e;
    e.eventnum = event++;
    e.timestamp = utime;
    e.channel = channel;
    e.datalen = static_cast<int32_t>(bytes.size());
    e.data = bytes.data();
    log.writeEvent(&e);
  };
  RenderedImage rendered;
  for (int i = 0; i < kFrames; ++i) {
    const std::int64_t utime = 1'000'000'000 + i * 100'000;
    Pose3d T = Pose3d::Identity();
    T.linear() = rpy_to_rotation(0.0, 0.0, 0.02 * i) * R_body_optical();
    T.translation() = Eigen::Vector3d(1.0 + 0.05 * i, 1.0, 1.4);
    truth.push_back({utime, T});
    renderer.render(T, rendered);
    kinect::frame_msg_t frame{};
    frame.timestamp = utime;
    frame.image.timestamp = utime;
    frame.image.image_data_format = kinect::image_msg_t::VIDEO_NONE;
    frame.depth.timestamp = utime;
    frame.depth.width = static_cast<int16_t>(intrinsics.width);
    frame.depth.height = static_cast<int16_t>(intrinsics.height);
    frame.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
    frame.depth.compression = kinect::depth_msg_t::COMPRESSION_NONE;
    for (const float d : rendered.depth_m) {
      const auto mm =
          static_cast<std::uint16_t>(std::isfinite(d) && d < 8.0f ? std::lround(d * 1000.0f) : 0);
      frame.depth.depth_data.push_back(static_cast<std::uint8_t>(mm & 0xff));
      frame.depth.depth_data.push_back(static_cast<std::uint8_t>(mm >> 8));
    }
    frame.depth.depth_data_nbytes = static_cast<int32_t>(frame.depth.depth_data.size());
    frame.depth.uncompressed_size = frame.depth.depth_data_nbytes;
    write("KINECT_FRAME", frame, utime);
    if (i > 0) {
      const Pose3d delta = truth[i - 1].T_map_cam.inverse() * T;  // T_prev_curr
      const Eigen::Quaterniond q(delta.linear());
      fovis::update_t vo{};
      vo.timestamp = utime;
      vo.prev_timestamp = truth[i - 1].utime;
      for (int k = 0; k < 3; ++k) vo.translation[k] = delta.translation()[k];
      vo.rotation[0] = q.w(), vo.rotation[1] = q.x(), vo.rotation[2] = q.y(),
      vo.rotation[3] = q.z();
      for (int r = 0; r < 6; ++r) vo.covariance[r][r] = r < 3 ? 1e-4 : 1e-5;
      vo.estimate_status = fovis::update_t::ESTIMATE_VALID;
      write("KINECT_REL_ODOMETRY", vo, utime);
    }
  }
  service::write_tum(gt_path, truth);
}

class EvalView : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test of the suite as its own process, possibly in parallel: one dir each.
    dir_ = test::temp_dir("eval_view_" + std::to_string(::getpid()));
    log_ = dir_ + "/room.lcm";
    gt_ = dir_ + "/room_gt.txt";
    if (fs::exists(kBin + "raymcl-sim")) {
      const std::string cmd = kBin + "raymcl-sim --map " + kRoom + " --path tour --frames " +
                              std::to_string(kFrames) + " --no-rgb --seed 5 --quiet --out-log " +
                              log_ + " --gt-tum " + gt_ + " >" + dir_ + "/sim.txt 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir_ + "/sim.txt");
    } else {
      write_synthetic_log(log_, gt_);
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    for (const char* tool : {"raymcl-eval", "raymcl-view", "raymcl-replay"})
      ASSERT_TRUE(fs::exists(kBin + tool)) << tool << " not built";
    ASSERT_TRUE(fs::exists(log_));
  }

  static std::string path(const std::string& name) { return dir_ + "/" + name; }

  static ProgramResult run(const std::string& tool, const std::string& args) {
    return test::run_program(tool, args, dir_);
  }

  // A failing run: the exit code and exactly one stderr line naming the tool.
  static void expect_error(const std::string& tool, const std::string& args, int code,
                           const std::string& needle = "") {
    test::expect_one_line_error(run(tool, args), tool, code, needle, tool + " " + args);
  }

  static void expect_png(const std::string& file, int width, int height) {
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_GT(fs::file_size(file), 1000u) << file;
    const cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << file;
    if (width > 0) {
      EXPECT_EQ(image.cols, width) << file;
    }
    if (height > 0) {
      EXPECT_EQ(image.rows, height) << file;
    }
    // Not blank: some pixels differ from the background.
    cv::Scalar mean, stddev;
    cv::meanStdDev(image, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 5.0) << file;
  }

  static inline std::string dir_, log_, gt_;
};

TEST_F(EvalView, EvalWritesTableJsonAndPlots) {
  const std::string json = path("runs.json"), plots = path("plots");
  const ProgramResult r =
      run("raymcl-eval", "--log " + log_ + " --gt " + gt_ + " --config " + kConfig +
                             " --particles 25,50 --runs 2 --jobs 2 --seed 7 --json " + json +
                             " --plot-dir " + plots + " --plot-size 800,500 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  // The table: a header, a rule and one row per count.
  EXPECT_NE(r.out.find("| particles |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n| 25 | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n| 50 | 2 |"), std::string::npos) << r.out;

  // One object per run, every key, values in range.
  const std::string text = read_file(json);
  const std::regex object(R"(\{[^{}]*\})");
  std::vector<std::string> runs;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), object);
       it != std::sregex_iterator(); ++it)
    runs.push_back(it->str());
  ASSERT_EQ(runs.size(), 4u) << text;
  const auto number = [](const std::string& obj, const std::string& key) {
    const std::regex re("\"" + key + R"(": (-?[0-9.eE+-]+))");
    std::smatch m;
    if (!std::regex_search(obj, m, re)) return std::nan("");
    return std::stod(m[1]);
  };
  std::vector<std::pair<int, int>> seen;
  for (const std::string& obj : runs) {
    for (const char* key : {"particles", "seed", "median_error_m", "rms_error_m", "median_rot_deg",
                            "within_3sigma", "ms_per_frame"})
      EXPECT_TRUE(std::isfinite(number(obj, key))) << key << " in " << obj;
    EXPECT_TRUE(std::regex_search(obj, std::regex(R"("lost": (true|false))"))) << obj;
    EXPECT_NE(obj.find("\"ok\": true"), std::string::npos) << obj;
    seen.emplace_back(static_cast<int>(number(obj, "particles")),
                      static_cast<int>(number(obj, "seed")));
    EXPECT_GE(number(obj, "median_error_m"), 0.0);
    EXPECT_LT(number(obj, "median_error_m"), 0.5) << obj;  // tracking from the true start pose
    EXPECT_GE(number(obj, "rms_error_m"), 0.0);
    EXPECT_GE(number(obj, "median_rot_deg"), 0.0);
    EXPECT_LT(number(obj, "median_rot_deg"), 30.0);
    EXPECT_GE(number(obj, "within_3sigma"), 0.0);
    EXPECT_LE(number(obj, "within_3sigma"), 1.0);
    EXPECT_GT(number(obj, "ms_per_frame"), 0.0);
    EXPECT_EQ(number(obj, "frames"), kFrames);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::pair<int, int>>{{25, 7}, {25, 8}, {50, 7}, {50, 8}}));

  expect_png(plots + "/accuracy.png", 800, 500);
  expect_png(plots + "/timing.png", 800, 500);
}

TEST_F(EvalView, EvalRunsAreDeterministicPerSeed) {
  // Same seed, jobs 1 vs 2 (single- vs multi-threaded runs): the same accuracy numbers.
  const auto errors = [&](const std::string& jobs) {
    const ProgramResult r =
        run("raymcl-eval", "--log " + log_ + " --gt " + gt_ + " --config " + kConfig +
                               " --particles 20 --runs 2 --jobs " + jobs + " --quiet --json " +
                               path("det" + jobs + ".json"));
    EXPECT_EQ(r.code, 0) << r.err;
    std::string text = read_file(path("det" + jobs + ".json"));
    // Drop the timing fields, which differ run to run.
    text = std::regex_replace(text, std::regex(R"re("(ms_per_frame|wall_ms_per_frame)": [^,}]*)re"),
                              "");
    return text;
  };
  EXPECT_EQ(errors("1"), errors("2"));
}

TEST_F(EvalView, EvalErrors) {
  const std::string base = "--log " + log_ + " --gt " + gt_ + " --map " + kRoom;
  expect_error("raymcl-eval", "--gt " + gt_ + " --map " + kRoom, 2, "--log");
  expect_error("raymcl-eval", "--log " + log_ + " --map " + kRoom, 2, "--gt");
  expect_error("raymcl-eval", base + " --particles 0", 2, "--particles");
  expect_error("raymcl-eval", base + " --particles 10,x", 2, "--particles");
  expect_error("raymcl-eval", base + " --runs 0", 2, "--runs");
  expect_error("raymcl-eval", base + " --jobs -1", 2, "--jobs");
  expect_error("raymcl-eval", base + " --plot-size 10", 2, "--plot-size");
  expect_error("raymcl-eval", base + " --init-pose 1,2", 2, "--init-pose");
  expect_error("raymcl-eval", base + " --no-such-flag", 2);
  expect_error("raymcl-eval", "--log " + log_ + " --gt " + gt_, 2, "map");
  expect_error("raymcl-eval", "--log " + path("missing.lcm") + " --gt " + gt_ + " --map " + kRoom,
               1, "missing.lcm");
  expect_error("raymcl-eval", "--log " + log_ + " --gt " + path("missing.txt") + " --map " + kRoom,
               1, "missing.txt");
  expect_error("raymcl-eval", "--log " + log_ + " --gt " + gt_ + " --map " + path("missing.ply"), 1,
               "missing.ply");
  expect_error("raymcl-eval", "--log " + gt_ + " --gt " + gt_ + " --map " + kRoom, 1,
               "room_gt.txt");
  EXPECT_EQ(run("raymcl-eval", "--help").code, 0);
}

TEST_F(EvalView, ViewMapWritesAPictureOfTheStatedSize) {
  const std::string est = path("est.txt"), out_log = path("out.lcm");
  const ProgramResult replay =
      run("raymcl-replay", "--log " + log_ + " --config " + kConfig + " --init-tum " + gt_ +
                               " --tum-out " + est + " --out-log " + out_log + " --quiet");
  ASSERT_EQ(replay.code, 0) << replay.err;

  const std::string png = path("map.png");
  ProgramResult r =
      run("raymcl-view", "map --config " + kConfig + " --tum " + est + " --gt " + gt_ +
                             " --particles-log " + out_log + " --out " + png + " --size 640");
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat image = cv::imread(png);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(std::max(image.cols, image.rows), 640);  // the room is wider than deep: 640 wide
  EXPECT_EQ(image.cols, 640);
  expect_png(png, 640, 0);

  // At a frame, with an explicit height, and the mesh alone.
  r = run("raymcl-view", "map --map " + kRoom + " --tum " + est + " --particles-log " + out_log +
                             " --frame 10 --height 1.2 --out " + png + " --size 400");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_png(png, 400, 0);
  r = run("raymcl-view", "map --map " + kRoom + " --out " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_png(png, 1000, 0);

  expect_error("raymcl-view",
               "map --map " + kRoom + " --particles-log " + out_log + " --frame 999 --out " + png,
               1, "999");
  expect_error("raymcl-view", "map --map " + kRoom + " --particles-log " + log_ + " --out " + png,
               1, "RAYMCL_PARTICLES");
  expect_error("raymcl-view", "map --map " + path("missing.ply") + " --out " + png, 1,
               "missing.ply");
}

TEST_F(EvalView, ViewDepthWritesAPictureOfTheStatedSize) {
  const std::string png = path("depth.png");
  ProgramResult r =
      run("raymcl-view", "depth --log " + log_ + " --config " + kConfig + " --init-tum " + gt_ +
                             " --frame 10 --out " + png + " --size 800");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_png(png, 800, 0);
  r = run("raymcl-view", "depth --log " + log_ + " --map " + kRoom + " --init-tum " + gt_ +
                             " --pose best --out " + png + " --size 500");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_png(png, 500, 0);
  expect_error("raymcl-view",
               "depth --log " + log_ + " --map " + kRoom + " --init-tum " + gt_ +
                   " --frame 500 --out " + png,
               1, "past the last frame");
}

TEST_F(EvalView, ViewErrors) {
  const std::string png = path("x.png");
  expect_error("raymcl-view", "", 2, "mode");
  expect_error("raymcl-view", "paint --out " + png, 2, "paint");
  expect_error("raymcl-view", "map --out " + png, 2, "map");
  expect_error("raymcl-view", "map --map " + kRoom, 2, "--out");
  expect_error("raymcl-view", "map --map " + kRoom + " --out x.jpg", 2, "png");
  expect_error("raymcl-view", "map --map " + kRoom + " --out " + png + " --size 5", 2, "--size");
  expect_error("raymcl-view", "map --map " + kRoom + " --out " + png + " --frame 3", 2, "--frame");
  expect_error("raymcl-view", "depth --map " + kRoom + " --out " + png, 2, "--log");
  expect_error("raymcl-view",
               "depth --log " + log_ + " --map " + kRoom + " --out " + png + " --pose foo", 2,
               "--pose");
  expect_error("raymcl-view",
               "depth --log " + log_ + " --map " + kRoom + " --out " + png + " --intrinsics 1,2", 2,
               "intrinsics");
  expect_error("raymcl-view",
               "map --map " + kRoom + " --tum " + path("missing.txt") + " --out " + png, 1,
               "missing.txt");
  expect_error("raymcl-view", "map --map " + kRoom + " --out /nonexistent/dir/x.png", 1, "x.png");
  EXPECT_EQ(run("raymcl-view", "--help").code, 0);
  EXPECT_EQ(run("raymcl-view", "map --help").code, 0);
}

}  // namespace

// Calibration (issue 15): the published covariance must cover the true error about as often as
// it claims. Over three simulated tours × eight filter seeds (200 particles, the room config),
// the share of estimates inside their own 3σ ellipsoid (claimed: 99.7 %) is measured; it was
// 0.86 pooled when this test was written (0.77–0.96 per tour). Real depth against a fused map
// gave 0.05 with the defaults (README "Tuning"), the overconfidence this guards against.
TEST_F(EvalView, PublishedCovarianceCoversTheErrorOverSeeds) {
  if (!fs::exists(kBin + "raymcl-sim")) GTEST_SKIP() << "raymcl-sim not built";
  double covered = 0.0;
  int runs = 0;
  for (const int tour : {5, 6, 7}) {
    const std::string log = path("cal" + std::to_string(tour) + ".lcm");
    const std::string gt = path("cal" + std::to_string(tour) + ".txt");
    const std::string json = path("cal" + std::to_string(tour) + ".json");
    const ProgramResult sim = run(
        "raymcl-sim", "--map " + kRoom + " --path tour --frames 60 --no-rgb --seed " +
                          std::to_string(tour) + " --quiet --out-log " + log + " --gt-tum " + gt);
    ASSERT_EQ(sim.code, 0) << sim.err;
    const ProgramResult r =
        run("raymcl-eval", "--log " + log + " --gt " + gt + " --config " + kConfig +
                               " --particles 200 --runs 8 --jobs 2 --seed 1 --json " + json +
                               " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string text = read_file(json);
    const std::regex share(R"("within_3sigma": ([0-9.eE+-]+))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), share);
         it != std::sregex_iterator(); ++it) {
      covered += std::stod((*it)[1]);
      ++runs;
    }
  }
  ASSERT_EQ(runs, 24);
  const double pooled = covered / runs;
  std::printf("published 3-sigma ellipsoid covers %.1f %% of estimates (24 runs)\n",
              100.0 * pooled);
  EXPECT_GE(pooled, 0.75);
}
