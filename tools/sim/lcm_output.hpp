#pragma once
/// \file lcm_output.hpp
/// Where raymcl-sim's encoded LCM messages go: an LCM log file (lcm::LogFile, event time = frame
/// time) or the live bus.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lcm {
class LCM;
class LogFile;
}  // namespace lcm

namespace raymcl::sim {

class LcmOutput {
 public:
  virtual ~LcmOutput() = default;
  /// Writes one encoded message; throws std::runtime_error naming the destination on failure.
  virtual void write(const std::string& channel, std::int64_t utime,
                     const std::vector<std::uint8_t>& bytes) = 0;
};

/// An LCM log file opened for writing (truncated). Throws std::runtime_error("<path>: ...").
class LcmLogOutput : public LcmOutput {
 public:
  explicit LcmLogOutput(const std::string& path);
  ~LcmLogOutput() override;
  void write(const std::string& channel, std::int64_t utime,
             const std::vector<std::uint8_t>& bytes) override;

 private:
  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
};

/// Publishes on an LCM provider ("" = LCM's default). Throws std::runtime_error naming the URL.
class LcmBusOutput : public LcmOutput {
 public:
  explicit LcmBusOutput(const std::string& url);
  ~LcmBusOutput() override;
  void write(const std::string& channel, std::int64_t utime,
             const std::vector<std::uint8_t>& bytes) override;

 private:
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
};

/// Encodes an LCM message into bytes.
template <typename Message>
std::vector<std::uint8_t> encode_message(const Message& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace raymcl::sim
