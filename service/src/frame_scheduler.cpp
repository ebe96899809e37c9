#include "raymcl/service/frame_scheduler.hpp"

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
  if (auto frame = localizer_.accept(channel, std::move(input), event_utime)) {
    process_pending();  // The next frame came: the waiting one goes without its VO.
    pending_ = std::move(*frame);
    pending_event_utime_ = event_utime;
  }
  if (pending_ && localizer_.ready_to_process(*pending_, event_utime)) process_pending();
}

void FrameScheduler::finish() { process_pending(); }

void FrameScheduler::process_pending() {
  if (!pending_) return;
  const DepthImage image = std::move(*pending_);
  pending_.reset();
  if (auto out = localizer_.process_frame(image)) on_output_(*out, pending_event_utime_);
}

}  // namespace raymcl::service
