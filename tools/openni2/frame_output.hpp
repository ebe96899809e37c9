#pragma once
/// \file frame_output.hpp
/// Where raymcl-openni2's encoded frames go: the LCM bus, or an LCM log file (lcm::LogFile,
/// event time = frame utime).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lcm {
class LCM;
class LogFile;
}  // namespace lcm

namespace raymcl::openni2 {

class FrameOutput {
 public:
  /// A log file when `log_path` is set, else the bus at `lcm_url` ("" = LCM's default).
  /// Throws std::runtime_error naming the file or URL.
  FrameOutput(const std::string& log_path, const std::string& lcm_url);
  ~FrameOutput();
  FrameOutput(const FrameOutput&) = delete;
  FrameOutput& operator=(const FrameOutput&) = delete;

  /// Throws std::runtime_error naming the destination on failure.
  void write(const std::string& channel, std::int64_t utime,
             const std::vector<std::uint8_t>& bytes);

  /// "log FILE" or "LCM URL", for messages.
  const std::string& describe() const { return description_; }

 private:
  std::unique_ptr<lcm::LogFile> log_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::string description_;
  std::int64_t events_ = 0;
};

}  // namespace raymcl::openni2
