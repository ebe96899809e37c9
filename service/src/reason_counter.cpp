#include "raymcl/service/reason_counter.hpp"

#include <utility>

namespace raymcl::service {

void ReasonCounter::add(Reason reason, std::int64_t n) {
  if (n <= 0 || reason == Reason::kNone) return;
  counts_[static_cast<std::size_t>(reason)] += n;
  total_ += n;
}

void ReasonCounter::refuse(Reason reason, std::string message, Rejection* why) {
  add(reason);
  if (why) {
    why->reason = reason;
    why->message = std::move(message);
  }
}

void ReasonCounter::merge(const ReasonCounter& other) {
  for (const auto& [reason, n] : other.counts()) add(reason, n);
}

std::size_t ReasonCounter::size() const {
  std::size_t n = 0;
  for (std::int64_t c : counts_) n += c > 0;
  return n;
}

std::vector<std::pair<Reason, std::int64_t>> ReasonCounter::counts() const {
  std::vector<std::pair<Reason, std::int64_t>> out;
  for (std::size_t i = 0; i < counts_.size(); ++i)
    if (counts_[i] > 0) out.emplace_back(static_cast<Reason>(i), counts_[i]);
  return out;
}

void ReasonCounter::clear() {
  counts_.fill(0);
  total_ = 0;
}

}  // namespace raymcl::service
