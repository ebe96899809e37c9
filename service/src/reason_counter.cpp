#include "raymcl/service/reason_counter.hpp"

namespace raymcl::service {

ReasonCounter::ReasonCounter(std::size_t max_reasons)
    : max_reasons_(max_reasons < 1 ? 1 : max_reasons) {}

void ReasonCounter::add(std::string_view reason, std::int64_t n) {
  if (n <= 0) return;
  if (reason.empty()) reason = "unknown";
  auto it = counts_.find(reason);
  if (it == counts_.end()) {
    // Keep one slot for "other" so that the map never grows past max_reasons_.
    if (counts_.size() + 1 >= max_reasons_ && reason != "other") reason = "other";
    it = counts_.try_emplace(std::string(reason), 0).first;
  }
  it->second += n;
  total_ += n;
}

void ReasonCounter::merge(const ReasonCounter& other) {
  for (const auto& [reason, n] : other.counts_) add(reason, n);
}

std::int64_t ReasonCounter::count(std::string_view reason) const {
  const auto it = counts_.find(reason);
  return it == counts_.end() ? 0 : it->second;
}

void ReasonCounter::clear() {
  counts_.clear();
  total_ = 0;
}

}  // namespace raymcl::service
