#include "inbox.hpp"

#include <algorithm>
#include <utility>

namespace raymcl::service {

Inbox::Inbox(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 2)) {}

void Inbox::post(Posted&& item) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto* image = std::get_if<DepthImage>(&item.input);
    const auto live = [&](int camera) {
      return std::find_if(live_frames_.begin(), live_frames_.end(),
                          [&](const auto& l) { return l.first == camera; });
    };
    if (image != nullptr) {
      if (auto it = live(image->camera); it != live_frames_.end()) {
        Posted& older = items_[it->second];
        older.superseded_utime = std::get<DepthImage>(older.input).utime;
        older.input = Ignored{};
        live_frames_.erase(it);
      }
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
      std::erase_if(live_frames_, [](const auto& l) { return l.second == 0; });
      for (auto& l : live_frames_) --l.second;
    }
    if (image != nullptr) live_frames_.emplace_back(image->camera, items_.size());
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
  live_frames_.clear();
  return batch;
}

void Inbox::wait_until(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_until(lock, deadline, [&] { return closed_ || !items_.empty(); });
}

}  // namespace raymcl::service
