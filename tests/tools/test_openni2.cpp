// Runs the built raymcl-openni2 against OpenNI2's built-in test device "Dummy" (Debian's
// libopenni2-0 ships it as OpenNI2/Drivers/libDummyDevice.so: 320×240 depth in mm and RGB888 at
// 30 Hz, frame i stamped i·33 ms, depth zero but for a 2000 mm top row and a moving disc around
// 1000 mm, colour black but for a moving coloured disc and a blue first pixel) and checks what it
// writes: frames decode with the project's decoders, timestamps increase at the device's rate,
// --rate/--zlib/--jpeg do what they say, a --record'ed .oni plays back, and a missing device, a
// bad URI or a recording that delivers nothing end with one line and exit 1, never a hang.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "kinect/frame_msg_t.hpp"
#include "pipeline_test_support.hpp"
#include "raymcl/service/depth_decoder.hpp"
#include "raymcl/service/rgb_decoder.hpp"
#include "raymcl/service/wire_guard.hpp"

namespace {

using namespace raymcl;
using namespace raymcl::test;

const std::string kTool = bin("raymcl-openni2");

struct Frame {
  std::int64_t event_utime = 0;
  kinect::frame_msg_t msg;
  service::DepthImage depth;
  bool has_colour = false;
  service::RgbImage colour;
};

service::JpegDecoder jpeg_decoder() {
  return [](const std::uint8_t* data, std::size_t size, service::RgbImage& out) {
    const cv::Mat buf(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    const cv::Mat bgr = cv::imdecode(buf, cv::IMREAD_COLOR);
    if (bgr.empty()) return false;
    out.width = bgr.cols;
    out.height = bgr.rows;
    out.rgb.resize(3 * bgr.total());
    for (int v = 0; v < bgr.rows; ++v)
      for (int u = 0; u < bgr.cols; ++u) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
        std::uint8_t* q = &out.rgb[3 * (static_cast<std::size_t>(v) * bgr.cols + u)];
        q[0] = p[2];
        q[1] = p[1];
        q[2] = p[0];
      }
    return true;
  };
}

/// Every KINECT_FRAME of a log, decoded; a frame that does not decode fails the test.
std::vector<Frame> read_frames(const std::string& path) {
  std::vector<Frame> frames;
  for (const auto& e : read_log(path)) {
    EXPECT_EQ(e.channel, "KINECT_FRAME");
    Frame f;
    f.msg = kinect::frame_msg_t{};
    f.event_utime = e.timestamp;
    service::Rejection why;
    if (!service::safe_decode(e.data.data(), e.data.size(), f.msg, why)) {
      ADD_FAILURE() << "wire: " << why.message;
      continue;
    }
    EXPECT_TRUE(service::decode_depth(f.msg, f.depth, why)) << why.message;
    f.has_colour = f.msg.image.image_data_format != kinect::image_msg_t::VIDEO_NONE;
    if (f.has_colour) {
      EXPECT_TRUE(service::decode_rgb(f.msg, f.colour, why, jpeg_decoder())) << why.message;
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

class Openni2Test : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kTool))
      RAYMCL_SKIP_UNLESS_CI("raymcl-openni2 not built (OpenNI2 not found at configure time)");
    dir_ = fresh_dir(unique_test_dir_name("openni2"));
  }
  /// Runs the tool on the Dummy device; skips the test when this OpenNI2 has no Dummy driver.
  CommandResult run_dummy(const std::string& args) {
    const CommandResult r = run(kTool + " --device Dummy " + args);
    if (r.exit_code != 0 &&
        r.output.find("cannot open OpenNI2 device 'Dummy'") != std::string::npos)
      skip_ = true;
    return r;
  }
  std::string dir_;
  bool skip_ = false;
};

#define SKIP_WITHOUT_DUMMY(r) \
  if (skip_)                  \
  RAYMCL_SKIP_UNLESS_CI("this OpenNI2 installation has no Dummy device driver: " << (r).output)

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(Openni2Test, DummyFramesDecode) {
  const auto r = run_dummy("--frames 12 --zlib --quiet --out-log " + dir_ + "/d.lcm");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto frames = read_frames(dir_ + "/d.lcm");
  ASSERT_EQ(frames.size(), 12u);
  for (const Frame& f : frames) {
    EXPECT_EQ(f.msg.depth.compression, kinect::depth_msg_t::COMPRESSION_ZLIB);
    EXPECT_EQ(f.msg.depth.depth_data_format, kinect::depth_msg_t::DEPTH_MM);
    ASSERT_EQ(f.depth.width, 320);
    ASSERT_EQ(f.depth.height, 240);
    // Dummy's depth: the top row is 2000 mm; a disc of about 1000 mm moves diagonally.
    EXPECT_EQ(f.depth.at(0, 0), 2000);
    EXPECT_EQ(f.depth.at(319, 0), 2000);
    int disc = 0;
    for (std::uint16_t d : f.depth.depth_mm) disc += (d > 900 && d < 1100) ? 1 : 0;
    EXPECT_GT(disc, 10);
    ASSERT_TRUE(f.has_colour);
    EXPECT_EQ(f.msg.image.image_data_format, kinect::image_msg_t::VIDEO_RGB);
    EXPECT_EQ(f.colour.width, 320);
    EXPECT_EQ(f.colour.at(0, 0)[2], 255);  // Dummy's blue first pixel
    EXPECT_EQ(f.msg.timestamp, f.event_utime);
    EXPECT_EQ(f.depth.utime, f.msg.timestamp);
  }
  // Device time: frame i at i·33 ms, so utimes step by exactly 33 ms (a multiple if one was lost).
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const std::int64_t dt = frames[i].msg.timestamp - frames[i - 1].msg.timestamp;
    EXPECT_GT(dt, 0);
    EXPECT_EQ(dt % 33'000, 0) << dt;
  }
  // The disc moves: consecutive depth images differ.
  EXPECT_NE(frames.front().depth.depth_mm, frames.back().depth.depth_mm);
  // The base is the wall clock when the first frame arrived (epoch microseconds).
  const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  EXPECT_LT(std::abs(now - frames.front().msg.timestamp), 60'000'000);
}

TEST_F(Openni2Test, PublishesOnTheBus) {
  // LCM's file:// provider in write mode stands in for the bus: what is published lands in a log.
  const auto r = run_dummy("--frames 5 --quiet --channel CAMERA_X --lcm-url 'file://" + dir_ +
                           "/bus.lcm?mode=w'");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto events = read_log(dir_ + "/bus.lcm");
  ASSERT_EQ(events.size(), 5u);
  for (const auto& e : events) {
    EXPECT_EQ(e.channel, "CAMERA_X");
    kinect::frame_msg_t msg;
    service::Rejection why;
    ASSERT_TRUE(service::safe_decode(e.data.data(), e.data.size(), msg, why)) << why.message;
    EXPECT_EQ(msg.depth.width, 320);
  }
}

TEST_F(Openni2Test, JpegColourRawDepthAndRate) {
  const auto r = run_dummy("--frames 4 --rate 10 --jpeg 90 --out-log " + dir_ + "/j.lcm");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 frames"), std::string::npos) << r.output;
  const auto frames = read_frames(dir_ + "/j.lcm");
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].msg.depth.compression, kinect::depth_msg_t::COMPRESSION_NONE);
    EXPECT_EQ(frames[i].msg.image.image_data_format, kinect::image_msg_t::VIDEO_RGB_JPEG);
    EXPECT_EQ(frames[i].colour.width, 320);
    EXPECT_EQ(frames[i].colour.height, 240);
    EXPECT_LT(frames[i].msg.image.image_data.size(), 320u * 240u * 3u / 4u);
    if (i > 0) {
      EXPECT_EQ(frames[i].msg.timestamp - frames[i - 1].msg.timestamp, 99'000);  // 30 Hz → 10 Hz
    }
  }
}

TEST_F(Openni2Test, DepthOnly) {
  const auto r = run_dummy("--frames 3 --no-rgb --quiet --out-log " + dir_ + "/n.lcm");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto frames = read_frames(dir_ + "/n.lcm");
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_FALSE(frames[0].has_colour);
}

/// Undoes raymcl-openni2's repair of a recording (oni_cropping_repair.hpp): the file is then as
/// OpenNI2 2.2's recorder wrote it for a driver without cropping support.
void unrepair(const std::string& path) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::vector<char> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string name("xnCropping\0", 11);
  int restored = 0;
  for (auto it = std::search(data.begin(), data.end(), name.begin(), name.end()); it != data.end();
       it = std::search(it + 1, data.end(), name.begin(), name.end())) {
    const std::size_t at = static_cast<std::size_t>(it - data.begin());
    const std::size_t header = at - 4 - 28;
    data[header + 4] = 3;  // RECORD_INT_PROPERTY
    const char fields[] = {15,  0,   0,   0,   'x', 'n', 'I', 's', 'G', 'e', 'n',
                           'e', 'r', 'a', 't', 'i', 'n', 'g', 0,   8,   0,   0,
                           0,   1,   0,   0,   0,   0,   0,   0,   0};
    std::memcpy(&data[header + 28], fields, sizeof fields);
    ++restored;
  }
  ASSERT_GT(restored, 0);
  f.seekp(0);
  f.write(data.data(), static_cast<std::streamsize>(data.size()));
}

TEST_F(Openni2Test, RecordingPlaysBack) {
  const std::string oni = dir_ + "/rec.oni";
  const auto r = run_dummy("--frames 15 --record " + oni + " --out-log " + dir_ + "/live.lcm");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(oni));
  EXPECT_NE(r.output.find("added the cropping property"), std::string::npos) << r.output;

  const auto p = run(kTool + " --device " + oni + " --out-log " + dir_ + "/play.lcm");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_NE(p.output.find("recording of"), std::string::npos) << p.output;
  const auto live = read_frames(dir_ + "/live.lcm");
  const auto play = read_frames(dir_ + "/play.lcm");
  ASSERT_EQ(live.size(), 15u);
  // The frames published live are in the recording, in order and with the same spacing (the
  // recorder starts before the streams, but may miss the first frame or two under load).
  std::size_t skipped = 0;
  auto first = play.end();
  for (; skipped < live.size() && first == play.end(); ++skipped)
    first = std::find_if(play.begin(), play.end(), [&](const Frame& p) {
      return p.depth.depth_mm == live[skipped].depth.depth_mm;
    });
  --skipped;
  ASSERT_NE(first, play.end()) << "no live frame is in the recording";
  EXPECT_LE(skipped, 2u);
  const std::size_t offset = static_cast<std::size_t>(first - play.begin());
  EXPECT_EQ(offset, 0u);
  ASSERT_GE(play.size(), offset + live.size() - skipped);
  int colour_seen_live = 0;
  for (std::size_t i = skipped; i < live.size(); ++i) {
    const Frame& p = play[offset + i - skipped];
    EXPECT_EQ(p.depth.depth_mm, live[i].depth.depth_mm) << "frame " << i;
    if (i > skipped) {
      EXPECT_EQ(p.msg.timestamp - play[offset + i - skipped - 1].msg.timestamp,
                live[i].msg.timestamp - live[i - 1].msg.timestamp);
    }
    // The recorder restarts each stream's clock at its own first frame, so which colour frame goes
    // with which depth frame can differ by one between the live run and the playback, the colour
    // stream's recording may end a frame earlier, and under load a late colour frame goes out
    // unpaired: most, not all, colour images match.
    if (p.has_colour) {
      EXPECT_EQ(p.colour.width, 320);
      EXPECT_EQ(p.colour.at(0, 0)[2], 255);
      colour_seen_live += std::any_of(live.begin(), live.end(),
                                      [&](const Frame& l) { return l.colour.rgb == p.colour.rgb; });
    }
  }
  EXPECT_GE(colour_seen_live, static_cast<int>(live.size()) / 2);
}

TEST_F(Openni2Test, UnplayableRecordingTimesOut) {
  const std::string oni = dir_ + "/rec.oni";
  const auto r =
      run_dummy("--frames 3 --quiet --record " + oni + " --out-log " + dir_ + "/live.lcm");
  SKIP_WITHOUT_DUMMY(r);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  unrepair(oni);
  const auto start = std::chrono::steady_clock::now();
  const auto p =
      run(kTool + " --quiet --timeout 1 --device " + oni + " --out-log " + dir_ + "/play.lcm");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(p.exit_code, 1) << p.output;
  EXPECT_NE(p.output.find("no frame from " + oni + " for 1.0 s"), std::string::npos) << p.output;
  EXPECT_EQ(count_lines(p.output), 1) << p.output;
  EXPECT_LT(seconds, 10.0);
}

TEST_F(Openni2Test, NoDevice) {
  const auto r = run(kTool + " --out-log " + dir_ + "/x.lcm");
  if (r.exit_code == 0) RAYMCL_SKIP_ALLOWED("a real OpenNI2 device is connected");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("raymcl-openni2: no OpenNI2 device found"), std::string::npos)
      << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
}

TEST_F(Openni2Test, BadUriAndMissingRecording) {
  auto r = run(kTool + " --device NoSuchDevice --out-log " + dir_ + "/x.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("raymcl-openni2: cannot open OpenNI2 device 'NoSuchDevice'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  r = run(kTool + " --device " + dir_ + "/missing.oni --out-log " + dir_ + "/x.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.oni: no such recording"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  r = run(kTool + " --device Dummy --out-log /nonexistent/dir/x.lcm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/dir/x.lcm: cannot write LCM log"), std::string::npos)
      << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
}

TEST_F(Openni2Test, BadArguments) {
  for (const std::string args :
       {"--rate -1", "--jpeg 0", "--jpeg 101", "--frames -2", "--timeout 0", "--bogus",
        "--zlib-level 12", "--no-rgb --jpeg 50", "--out-log a.lcm --lcm-url udpm://"}) {
    const auto r = run(kTool + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("raymcl-openni2: ", 0), 0u) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << args << ": " << r.output;
  }
  const auto help = run(kTool + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--device"), std::string::npos);
}

}  // namespace
