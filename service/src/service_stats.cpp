#include "raymcl/service/service_stats.hpp"

namespace raymcl::service {

std::string frames_summary(const ServiceStats& s) {
  return std::to_string(s.frames_processed) + " frames processed (" +
         std::to_string(s.frames_received) + " received, " + std::to_string(s.frames_rejected) +
         " rejected, " + std::to_string(s.frames_dropped) + " dropped)";
}

std::optional<std::string> nothing_processed(const ServiceStats& s) {
  if (s.frames_processed > 0 || s.frames_received == 0) return std::nullopt;
  std::string line = "0 frames processed: " + std::to_string(s.frames_received) + " received";
  if (s.frames_rejected > 0) line += ", " + std::to_string(s.frames_rejected) + " rejected";
  if (s.frames_dropped > 0) line += ", " + std::to_string(s.frames_dropped) + " dropped";
  const Reason why = s.reasons.most_frequent([](Reason r) {
    const FrameOutcome o = info(r).frame_outcome;
    return o == FrameOutcome::kRejected || o == FrameOutcome::kDropped;
  });
  if (why != Reason::kNone) {
    line += ": ";
    line += name(why);
    const std::string& message = s.last_message[static_cast<std::size_t>(why)];
    if (!message.empty()) line += ": " + message;
  }
  return line;
}

}  // namespace raymcl::service
