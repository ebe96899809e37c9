#include "particles_log.hpp"

#include <sys/stat.h>

#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <optional>
#include <stdexcept>

#include "raymcl/estimate_t.hpp"

namespace raymcl::view {

LoggedCloud read_logged_cloud(const std::string& path, const service::ChannelConfig& channels,
                              std::int64_t frame) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open LCM log");

  std::map<std::int64_t, std::int64_t> frame_of_utime;  // from RAYMCL_ESTIMATE
  std::optional<std::int64_t> frame_utime;              // utime of the requested frame
  std::map<std::int64_t, raymcl::particles_t> clouds;   // by utime
  int bad = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel == channels.estimate) {
      raymcl::estimate_t e;
      if (e.decode(event->data, 0, event->datalen) < 0) {
        ++bad;
        continue;
      }
      frame_of_utime[e.utime] = e.frame_index;
      if (e.frame_index == frame) frame_utime = e.utime;
    } else if (event->channel == channels.particles) {
      raymcl::particles_t p;
      if (p.decode(event->data, 0, event->datalen) < 0) {
        ++bad;
        continue;
      }
      clouds[p.utime] = std::move(p);
    }
  }
  if (clouds.empty())
    throw std::runtime_error(path + ": no " + channels.particles + " messages" +
                             (bad ? " (" + std::to_string(bad) + " undecodable)" : std::string()) +
                             " (write one with raymcl-replay --out-log)");
  LoggedCloud cloud;
  cloud.requested_frame = frame;
  auto it = std::prev(clouds.end());
  if (frame >= 0) {
    if (!frame_utime)
      throw std::runtime_error(path + ": no " + channels.estimate + " for frame " +
                               std::to_string(frame));
    it = clouds.upper_bound(*frame_utime);
    if (it == clouds.begin())
      throw std::runtime_error(path + ": no " + channels.particles + " at or before frame " +
                               std::to_string(frame));
    --it;
  }
  cloud.particles = it->second;
  const auto f = frame_of_utime.find(it->first);
  cloud.frame_index = f == frame_of_utime.end() ? -1 : f->second;
  return cloud;
}

}  // namespace raymcl::view
