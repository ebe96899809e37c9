#include "frame_pairer.hpp"

#include <utility>

namespace raymcl::openni2 {

FramePairer::FramePairer(bool expect_colour, std::uint64_t max_skew_us, std::size_t max_pending)
    : expect_colour_(expect_colour),
      max_skew_us_(max_skew_us),
      max_pending_(max_pending < 1 ? 1 : max_pending) {}

std::vector<PairedFrame> FramePairer::add_depth(DepthFrame frame) {
  std::vector<PairedFrame> out;
  if (!expect_colour_) {
    out.push_back(PairedFrame{std::move(frame), false, {}});
    return out;
  }
  depth_.push_back(std::move(frame));
  drain(out);
  while (depth_.size() > max_pending_) {  // colour lags too far: give up on the oldest
    out.push_back(PairedFrame{std::move(depth_.front()), false, {}});
    depth_.pop_front();
  }
  return out;
}

std::vector<PairedFrame> FramePairer::add_colour(ColourFrame frame) {
  std::vector<PairedFrame> out;
  if (!expect_colour_) return out;
  colour_.push_back(std::move(frame));
  while (colour_.size() > max_pending_ + 1) colour_.pop_front();
  drain(out);
  return out;
}

void FramePairer::drain(std::vector<PairedFrame>& out) {
  while (!depth_.empty()) {
    const std::uint64_t t = depth_.front().device_us;
    std::size_t best = colour_.size();
    for (std::size_t i = 0; i < colour_.size(); ++i) {
      const std::uint64_t d = distance(colour_[i].device_us, t);
      if (d <= max_skew_us_ && (best == colour_.size() || d < distance(colour_[best].device_us, t)))
        best = i;
    }
    if (best < colour_.size()) {
      PairedFrame pair{std::move(depth_.front()), true, std::move(colour_[best])};
      depth_.pop_front();
      colour_.erase(colour_.begin(), colour_.begin() + static_cast<std::ptrdiff_t>(best) + 1);
      out.push_back(std::move(pair));
      continue;
    }
    // The colour stream has moved past this depth frame: no match will come.
    if (!colour_.empty() && colour_.back().device_us > t + max_skew_us_) {
      out.push_back(PairedFrame{std::move(depth_.front()), false, {}});
      depth_.pop_front();
      continue;
    }
    break;
  }
}

std::vector<PairedFrame> FramePairer::flush() {
  std::vector<PairedFrame> out;
  drain(out);
  for (auto& d : depth_) out.push_back(PairedFrame{std::move(d), false, {}});
  depth_.clear();
  return out;
}

}  // namespace raymcl::openni2
