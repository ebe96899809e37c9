#pragma once
/// \file pipeline_test_support.hpp
/// Helpers for tests that run the programs: shell commands, simulated logs, LCM log reading.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fovis/update_t.hpp"
#include "kinect/frame_msg_t.hpp"
#include "program_runner.hpp"
#include "raymcl/service/tum_trajectory.hpp"
#include "test_support.hpp"

namespace raymcl::test {

inline std::string bin(const std::string& program) { return program_path(program); }
inline std::string source(const std::string& path) { return source_path(path); }
/// Runs a shell command, capturing its output (stdout and stderr together).
inline CommandResult run(const std::string& command) { return run_command(command); }

/// ctest runs every test case as its own process, in parallel: each gets its own directory.
inline std::string unique_test_dir_name(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return prefix + "_" + (info ? std::string(info->test_suite_name()) + "_" + info->name() : "main");
}

inline std::string fresh_dir(const std::string& name) {
  // The pid keeps concurrent runs of the same test (two build trees) apart.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("raymcl_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Small-image intrinsics used by pipeline tests (fast, and frames fit a UDP burst).
inline const char* kTestIntrinsics = "320,240,262.5,262.5,159.5,119.5";

/// Simulates `frames` frames of a tour through the office map into dir/sim.lcm and dir/gt.txt.
inline CommandResult simulate_office(const std::string& dir, int frames, int seed = 3,
                                     const std::string& extra = "") {
  return run(bin("raymcl-sim") + " --map " + source("maps/office/office.ply") +
             " --path tour --frames " + std::to_string(frames) + " --rate 10 --seed " +
             std::to_string(seed) + " --intrinsics " + kTestIntrinsics + " --no-rgb --quiet" +
             " --out-log " + dir + "/sim.lcm --gt-tum " + dir + "/gt.txt " + extra);
}

struct LoggedEvent {
  std::int64_t timestamp;
  std::string channel;
  std::vector<std::uint8_t> data;
};

inline std::vector<LoggedEvent> read_log(const std::string& path) {
  std::vector<LoggedEvent> events;
  lcm::LogFile log(path, "r");
  if (!log.good()) return events;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* p = static_cast<const std::uint8_t*>(e->data);
    events.push_back({e->timestamp, e->channel, std::vector<std::uint8_t>(p, p + e->datalen)});
  }
  return events;
}

inline void write_log(const std::string& path, const std::vector<LoggedEvent>& events) {
  lcm::LogFile log(path, "w");
  std::int64_t n = 0;
  for (const auto& e : events) {
    lcm::LogEvent event;
    event.eventnum = n++;
    event.timestamp = e.timestamp;
    event.channel = e.channel;
    event.datalen = static_cast<std::int32_t>(e.data.size());
    event.data = const_cast<std::uint8_t*>(e.data.data());
    log.writeEvent(&event);
  }
}

template <class T>
std::vector<T> decode_channel(const std::vector<LoggedEvent>& events, const std::string& channel) {
  std::vector<T> out;
  for (const auto& e : events) {
    if (e.channel != channel) continue;
    T msg;
    if (msg.decode(e.data.data(), 0, static_cast<int>(e.data.size())) >= 0) out.push_back(msg);
  }
  return out;
}

/// Position errors of estimates against ground truth (interpolated at the estimate times).
inline std::vector<double> position_errors(const std::vector<service::StampedPose>& estimates,
                                           const std::vector<service::StampedPose>& truth) {
  std::vector<double> errors;
  for (const auto& e : estimates) {
    Pose3d T_true;
    if (service::interpolate_pose(truth, e.utime, 60000, T_true))
      errors.push_back((e.T_map_cam.translation() - T_true.translation()).norm());
  }
  return errors;
}

inline double median_of(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

inline std::vector<std::uint8_t> encode(const auto& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

inline kinect::frame_msg_t depth_frame(std::int64_t utime, int w, int h,
                                       std::vector<std::uint8_t> payload, std::int8_t compression,
                                       std::int32_t uncompressed) {
  kinect::frame_msg_t f{};
  f.timestamp = utime;
  f.image.timestamp = utime;
  f.image.image_data_nbytes = 0;
  f.image.image_data_format = kinect::image_msg_t::VIDEO_NONE;
  f.depth.timestamp = utime;
  f.depth.width = static_cast<std::int16_t>(w);
  f.depth.height = static_cast<std::int16_t>(h);
  f.depth.depth_data_nbytes = static_cast<std::int32_t>(payload.size());
  f.depth.depth_data = std::move(payload);
  f.depth.depth_data_format = kinect::depth_msg_t::DEPTH_MM;
  f.depth.compression = compression;
  f.depth.uncompressed_size = uncompressed;
  return f;
}

/// Copies a log, adding after every 10th depth frame (5th, 15th, ...) six bad messages: a
/// truncated frame, a wrong fingerprint, a payload claiming 2^31-1 bytes, a zlib bomb, a frame of
/// the wrong size (for 320x240 intrinsics) and a NaN VO update. Returns how many frames got them.
inline int write_corrupted_log(const std::string& in_path, const std::string& out_path) {
  const auto events = read_log(in_path);
  std::vector<LoggedEvent> corrupted;
  int frame_no = 0;
  for (const auto& e : events) {
    corrupted.push_back(e);
    if (e.channel != "KINECT_FRAME") continue;
    ++frame_no;
    if (frame_no % 10 != 5) continue;
    const std::int64_t t = e.timestamp + 1;
    // Truncated frame.
    corrupted.push_back({t, "KINECT_FRAME", {e.data.begin(), e.data.begin() + e.data.size() / 2}});
    // Wrong fingerprint.
    auto wrong_hash = e.data;
    wrong_hash[0] ^= 0x5a;
    corrupted.push_back({t, "KINECT_FRAME", wrong_hash});
    // A depth payload claiming 2^31-1 bytes in a tiny message.
    auto claim =
        encode(depth_frame(t, 320, 240, std::vector<std::uint8_t>(16, 0), 0, 320 * 240 * 2));
    const std::size_t nbytes_offset = 8 + 8 + (8 + 2 + 2 + 4 + 0 + 1) + (8 + 2 + 2);
    claim[nbytes_offset] = 0x7f;
    claim[nbytes_offset + 1] = claim[nbytes_offset + 2] = claim[nbytes_offset + 3] = 0xff;
    corrupted.push_back({t, "KINECT_FRAME", claim});
    // A zlib bomb: 4 MiB of zeros where 150 KiB are claimed.
    std::vector<std::uint8_t> zeros(4u << 20, 0), packed(compressBound(zeros.size()));
    uLongf packed_size = packed.size();
    compress(packed.data(), &packed_size, zeros.data(), zeros.size());
    packed.resize(packed_size);
    corrupted.push_back(
        {t, "KINECT_FRAME",
         encode(depth_frame(t, 320, 240, packed, kinect::depth_msg_t::COMPRESSION_ZLIB,
                            320 * 240 * 2))});
    // A frame of the wrong size for the intrinsics.
    corrupted.push_back(
        {t, "KINECT_FRAME",
         encode(depth_frame(t, 100, 100, std::vector<std::uint8_t>(100 * 100 * 2, 1), 0,
                            100 * 100 * 2))});
    // NaN visual odometry.
    fovis::update_t vo{};
    vo.timestamp = t + 5;
    vo.prev_timestamp = t + 4;
    vo.translation[0] = NAN;
    vo.rotation[0] = 1.0;
    vo.estimate_status = fovis::update_t::ESTIMATE_VALID;
    corrupted.push_back({t, "KINECT_REL_ODOMETRY", encode(vo)});
  }
  write_log(out_path, corrupted);
  return frame_no / 10 + (frame_no % 10 >= 5 ? 1 : 0);
}

}  // namespace raymcl::test
