#include "inbox.hpp"

#include <algorithm>
#include <utility>

namespace raymcl::service {

Inbox::Inbox(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 2)) {}

void Inbox::post(Posted&& item) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto* image = std::get_if<DepthImage>(&item.input);
    if (image != nullptr && live_frame_) {
      Posted& older = items_[live_frame_at_];
      older.superseded_utime = std::get<DepthImage>(older.input).utime;
      older.input = Ignored{};
      live_frame_ = false;
    }
    if (items_.size() >= capacity_) {
      Posted& oldest = items_.front();
      const Reason reason = oldest.superseded_utime ? Reason::kSuperseded : Reason::kInboxOverflow;
      auto it = std::find_if(overflow_.begin(), overflow_.end(), [&](const Overflow& o) {
        return o.channel == oldest.channel && o.reason == reason;
      });
      if (it == overflow_.end())
        it = overflow_.insert(overflow_.end(), {oldest.channel, reason, 0});
      ++it->count;
      items_.pop_front();
      if (live_frame_) {
        if (live_frame_at_ == 0)
          live_frame_ = false;
        else
          --live_frame_at_;
      }
    }
    if (image != nullptr) {
      live_frame_ = true;
      live_frame_at_ = items_.size();
    }
    items_.push_back(std::move(item));
  }
  wake_.notify_one();
}

void Inbox::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  wake_.notify_all();
}

Inbox::Batch Inbox::take() {
  Batch batch;
  std::lock_guard<std::mutex> lock(mutex_);
  batch.items.reserve(items_.size());
  for (Posted& item : items_) batch.items.push_back(std::move(item));
  items_.clear();
  batch.overflow.swap(overflow_);
  batch.closed = closed_;
  live_frame_ = false;
  return batch;
}

void Inbox::wait_until(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_until(lock, deadline, [&] { return closed_ || !items_.empty(); });
}

}  // namespace raymcl::service
