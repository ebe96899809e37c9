#include "raymcl/service/frame_scheduler.hpp"

namespace raymcl::service {

FrameScheduler::FrameScheduler(Localizer& localizer, OutputHandler on_output)
    : localizer_(localizer),
      decoder_(localizer.config().channels, localizer.config().decode),
      on_output_(std::move(on_output)) {}

void FrameScheduler::on_message(const std::string& channel, const void* data, std::size_t size,
                                std::int64_t event_utime) {
  if (!decoder_.subscribed(channel)) return;
  auto frame = route_input(decoder_.decode(channel, data, size), channel,
                           localizer_.config().channels, localizer_);
  if (frame) {
    process_pending();  // The next frame came: the waiting one goes without its VO.
    pending_ = std::move(*frame);
    pending_event_utime_ = event_utime;
  }
  if (pending_ && localizer_.odometry_ready(pending_->utime)) process_pending();
}

void FrameScheduler::finish() { process_pending(); }

void FrameScheduler::process_pending() {
  if (!pending_) return;
  const DepthImage image = std::move(*pending_);
  pending_.reset();
  if (auto out = localizer_.process_frame(image)) on_output_(*out, pending_event_utime_);
}

}  // namespace raymcl::service
