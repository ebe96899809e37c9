#pragma once
/// \file pending_frames.hpp
/// The rule for depth frames waiting for their VO, one copy for replay (FrameScheduler) and the
/// daemon (FilterWorker), so that the two cannot disagree: waiting frames are kept in time
/// order; when a camera's next frame comes, its waiting frame goes at once, without its VO,
/// after every older waiting frame of the other cameras. Dropping it instead would lose every
/// frame while VO is late or not yet known to be absent, since odometry_wait_s (50 ms) outlasts
/// a 30 Hz frame period.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace raymcl::service {

/// Adds `item` to `pending` (sorted by frame time, as this keeps it). `image_of(item)` is the
/// item's DepthImage (camera, utime); `process_front()` must process and remove pending's front.
template <class Item, class ImageOf, class ProcessFront>
void add_pending_frame(std::vector<Item>& pending, Item&& item, ImageOf image_of,
                       ProcessFront process_front) {
  const int camera = image_of(item).camera;
  const std::int64_t utime = image_of(item).utime;
  const auto same_camera = std::find_if(
      pending.begin(), pending.end(), [&](const Item& p) { return image_of(p).camera == camera; });
  if (same_camera != pending.end()) {
    const std::int64_t until = image_of(*same_camera).utime;
    while (!pending.empty() && image_of(pending.front()).utime <= until) process_front();
  }
  const auto at = std::find_if(pending.begin(), pending.end(),
                               [&](const Item& p) { return image_of(p).utime > utime; });
  pending.insert(at, std::move(item));
}

}  // namespace raymcl::service
