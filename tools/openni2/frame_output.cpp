#include "frame_output.hpp"

#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

namespace raymcl::openni2 {

FrameOutput::FrameOutput(const std::string& log_path, const std::string& lcm_url) {
  if (!log_path.empty()) {
    description_ = "log " + log_path;
    log_ = std::make_unique<lcm::LogFile>(log_path, "w");
    if (!log_->good()) throw std::runtime_error(log_path + ": cannot write LCM log");
  } else {
    description_ = "LCM " + (lcm_url.empty() ? std::string("(default URL)") : lcm_url);
    lcm_ = std::make_unique<lcm::LCM>(lcm_url);
    if (!lcm_->good())
      throw std::runtime_error("cannot open LCM " +
                               (lcm_url.empty() ? std::string("(default URL)") : lcm_url));
  }
}

FrameOutput::~FrameOutput() = default;

void FrameOutput::write(const std::string& channel, std::int64_t utime,
                        const std::vector<std::uint8_t>& bytes) {
  if (log_) {
    lcm::LogEvent event;
    event.eventnum = events_++;
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(bytes.size());
    event.data = const_cast<std::uint8_t*>(bytes.data());
    if (log_->writeEvent(&event) != 0) throw std::runtime_error(description_ + ": write failed");
    return;
  }
  if (lcm_->publish(channel, bytes.data(), static_cast<unsigned int>(bytes.size())) != 0)
    throw std::runtime_error(description_ + ": publishing on " + channel + " failed");
}

}  // namespace raymcl::openni2
