#include "raymcl/service/log_replay.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>

#include "raymcl/service/frame_scheduler.hpp"

namespace raymcl::service {

void check_lcm_log(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr)
    throw std::runtime_error(path + ": cannot open LCM log: " + std::strerror(errno));
  unsigned char sync[4] = {0, 0, 0, 0};
  const std::size_t n = std::fread(sync, 1, sizeof sync, f);
  std::fclose(f);
  if (n == 0) throw std::runtime_error(path + ": empty LCM log");
  // Every LCM log event starts with the sync word 0xEDA1DA01 (big-endian).
  if (n < 4 || sync[0] != 0xED || sync[1] != 0xA1 || sync[2] != 0xDA || sync[3] != 0x01)
    throw std::runtime_error(path + ": not an LCM log (no event sync word at the start)");
}

LogReplayResult replay_log(const std::string& path, Localizer& localizer,
                           const LogReplayHandlers& handlers) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": no such log file");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open LCM log");

  LogReplayResult result;
  result.file_bytes = static_cast<std::uint64_t>(st.st_size);
  FrameScheduler scheduler(localizer, [&](const LocalizerOutput& out, std::int64_t event_utime) {
    if (handlers.on_output && handlers.on_output(out, event_utime) == ReplayControl::kStop)
      result.stopped = true;
  });
  const BusDecoder& decoder = scheduler.decoder();
  while (!result.stopped) {
    const lcm::LogEvent* event = log.readNextEvent();
    if (event == nullptr) break;
    if (result.first_utime < 0) result.first_utime = event->timestamp;
    result.last_utime = event->timestamp;
    ++result.events;
    BusInput input =
        decoder.subscribed(event->channel)
            ? decoder.decode(event->channel, event->data, static_cast<std::size_t>(event->datalen))
            : BusInput{Ignored{}};
    if (handlers.on_event) {
      const long offset = std::ftell(log.getFilePtr());
      handlers.on_event({event->channel, event->timestamp, input,
                         offset > 0 ? static_cast<std::uint64_t>(offset) : 0});
    }
    if (!std::holds_alternative<Ignored>(input))
      scheduler.on_input(event->channel, std::move(input), event->timestamp);
  }
  if (!result.stopped) scheduler.finish();
  return result;
}

}  // namespace raymcl::service
