#include "frame_replay.hpp"

#include <lcm/lcm-cpp.hpp>
#include <sys/stat.h>

#include <deque>
#include <stdexcept>

#include "raymcl/service/bus_messages.hpp"
#include "raymcl/service/frame_scheduler.hpp"

namespace raymcl::view {

ReplayedFrame replay_to_frame(service::Localizer& localizer, const std::string& log_path, std::int64_t frame) {
  struct stat st {};
  if (stat(log_path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(log_path + ": no such log file");
  lcm::LogFile log(log_path, "r");
  if (!log.good()) throw std::runtime_error(log_path + ": cannot open LCM log");

  const service::ChannelConfig& channels = localizer.config().channels;
  // The scheduler decodes frames for the filter; a second decoder keeps the last few images so
  // the processed one can be shown (the scheduler holds at most one frame back).
  const service::BusDecoder decoder(channels, localizer.config().decode);
  std::deque<service::DepthImage> recent;
  std::optional<ReplayedFrame> found;
  std::int64_t processed = 0;
  bool done = false;
  service::FrameScheduler scheduler(localizer, [&](const service::LocalizerOutput& out, std::int64_t) {
    ++processed;
    if (done || (frame >= 0 && out.frame_index != frame)) return;
    for (const service::DepthImage& image : recent)
      if (image.utime == out.utime) {
        found = ReplayedFrame{out.frame_index, processed, image, out};
        break;
      }
    if (frame >= 0) done = true;
  });
  while (!done) {
    const lcm::LogEvent* event = log.readNextEvent();
    if (!event) break;
    if (event->channel == channels.kinect_frame || event->channel == channels.openni_frame) {
      auto input = decoder.decode(event->channel, event->data, static_cast<std::size_t>(event->datalen));
      if (auto* image = std::get_if<service::DepthImage>(&input)) {
        recent.push_back(std::move(*image));
        if (recent.size() > 4) recent.pop_front();
      }
    }
    scheduler.on_message(event->channel, event->data, static_cast<std::size_t>(event->datalen), event->timestamp);
  }
  if (!done) scheduler.finish();
  if (!found) {
    if (processed == 0)
      throw std::runtime_error(log_path + ": no frame was localized (no depth frames, or no initial pose: give "
                                          "--init-pose, --init-tum or --init-global)");
    throw std::runtime_error(log_path + ": --frame " + std::to_string(frame) + " is past the last frame (" +
                             std::to_string(processed) + " frames, 0.." + std::to_string(processed - 1) + ")");
  }
  return *found;
}

}  // namespace raymcl::view
