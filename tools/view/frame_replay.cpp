#include "frame_replay.hpp"

#include <deque>
#include <stdexcept>

#include "raymcl/service/log_replay.hpp"

namespace raymcl::view {

ReplayedFrame replay_to_frame(service::Localizer& localizer, const std::string& log_path,
                              std::int64_t frame) {
  // The frames the pipeline decoded, the last few of them: the scheduler holds at most one back,
  // so the processed one is among them when its output comes.
  std::deque<service::DepthImage> recent;
  std::optional<ReplayedFrame> found;
  std::int64_t processed = 0;
  service::LogReplayHandlers handlers;
  handlers.on_event = [&](const service::LogEventView& event) {
    if (const auto* image = std::get_if<service::DepthImage>(&event.input)) {
      recent.push_back(*image);
      if (recent.size() > 4) recent.pop_front();
    }
  };
  handlers.on_output = [&](const service::LocalizerOutput& out, std::int64_t) {
    ++processed;
    if (frame >= 0 && out.frame_index != frame) return service::ReplayControl::kContinue;
    for (const service::DepthImage& image : recent)
      if (image.utime == out.utime) {
        found = ReplayedFrame{out.frame_index, processed, image, out};
        break;
      }
    return frame >= 0 ? service::ReplayControl::kStop : service::ReplayControl::kContinue;
  };
  service::replay_log(log_path, localizer, handlers);
  if (!found) {
    if (const auto why = service::nothing_processed(localizer.stats()))
      throw std::runtime_error(log_path + ": " + *why);
    if (processed == 0)
      throw std::runtime_error(log_path +
                               ": no frame was localized (no depth frames, or no initial pose: "
                               "give --init-pose, --init-tum or --init-global)");
    throw std::runtime_error(log_path + ": --frame " + std::to_string(frame) +
                             " is past the last frame (" + std::to_string(processed) +
                             " frames, 0.." + std::to_string(processed - 1) + ")");
  }
  return *found;
}

}  // namespace raymcl::view
