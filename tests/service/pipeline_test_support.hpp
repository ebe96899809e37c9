#pragma once
/// \file pipeline_test_support.hpp
/// Helpers for tests that run the programs: shell commands, simulated logs, LCM log reading.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "raymcl/service/tum_trajectory.hpp"

namespace raymcl::test {

inline std::string bin(const std::string& program) {
  return std::string(RAYMCL_BINARY_DIR) + "/bin/" + program;
}
inline std::string source(const std::string& path) { return std::string(RAYMCL_SOURCE_DIR) + "/" + path; }

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr.
};

/// Runs a shell command, capturing its output.
inline CommandResult run(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) result.output.append(buf, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// ctest runs every test case as its own process, in parallel: each gets its own directory.
inline std::string unique_test_dir_name(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return prefix + "_" + (info ? std::string(info->test_suite_name()) + "_" + info->name() : "main");
}

inline std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("raymcl_" + name);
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

}  // namespace raymcl::test
