#include "lcm_output.hpp"

#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

namespace raymcl::sim {

LcmLogOutput::LcmLogOutput(const std::string& path)
    : path_(path), log_(std::make_unique<lcm::LogFile>(path, "w")) {
  if (!log_->good()) throw std::runtime_error(path + ": cannot open the LCM log for writing");
}

LcmLogOutput::~LcmLogOutput() = default;

void LcmLogOutput::write(const std::string& channel, std::int64_t utime,
                         const std::vector<std::uint8_t>& bytes) {
  lcm::LogEvent event{};
  event.timestamp = utime;
  event.channel = channel;
  event.datalen = static_cast<std::int32_t>(bytes.size());
  event.data = const_cast<std::uint8_t*>(bytes.data());  // LogFile only reads it.
  if (log_->writeEvent(&event) != 0)
    throw std::runtime_error(path_ + ": writing the LCM log failed");
}

LcmBusOutput::LcmBusOutput(const std::string& url)
    : url_(url), lcm_(std::make_unique<lcm::LCM>(url)) {
  if (!lcm_->good()) throw std::runtime_error("cannot open LCM provider '" + url + "'");
}

LcmBusOutput::~LcmBusOutput() = default;

void LcmBusOutput::write(const std::string& channel, std::int64_t,
                         const std::vector<std::uint8_t>& bytes) {
  if (lcm_->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0)
    throw std::runtime_error("publishing on " + channel + " (LCM provider '" + url_ + "') failed");
}

}  // namespace raymcl::sim
