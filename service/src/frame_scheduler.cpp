#include "raymcl/service/frame_scheduler.hpp"

#include "raymcl/service/pending_frames.hpp"

namespace raymcl::service {

FrameScheduler::FrameScheduler(Localizer& localizer, OutputHandler on_output)
    : localizer_(localizer), decoder_(localizer.config()), on_output_(std::move(on_output)) {}

void FrameScheduler::on_message(const std::string& channel, const void* data, std::size_t size,
                                std::int64_t event_utime) {
  if (!decoder_.subscribed(channel)) return;
  on_input(channel, decoder_.decode(channel, data, size), event_utime);
}

void FrameScheduler::on_input(const std::string& channel, BusInput&& input,
                              std::int64_t event_utime) {
  if (auto frame = localizer_.accept(channel, std::move(input), event_utime))
    add_pending_frame(
        pending_, Pending{std::move(*frame), event_utime},
        [](const Pending& p) -> const DepthImage& { return p.image; }, [&] { process_front(); });
  while (!pending_.empty() && localizer_.ready_to_process(pending_.front().image, event_utime))
    process_front();
}

void FrameScheduler::finish() { process_pending(); }

void FrameScheduler::process_pending() {
  while (!pending_.empty()) process_front();
}

void FrameScheduler::process_front() {
  Pending front = std::move(pending_.front());
  pending_.erase(pending_.begin());
  if (auto out = localizer_.process_frame(front.image)) on_output_(*out, front.event_utime);
}

}  // namespace raymcl::service
