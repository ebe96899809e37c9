#pragma once
/// \file reason_counter.hpp
/// Counts of refusals and drops by reason (reason.hpp), reported by raymcl.status_t as
/// reason[] / reason_count[] (docs/lcm_interface.md). The reasons are a closed table, so the
/// counter is a fixed array: the status message stays bounded by construction.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "raymcl/service/reason.hpp"
#include "raymcl/service/rejection.hpp"

namespace raymcl::service {

/// Not thread-safe.
class ReasonCounter {
 public:
  /// Adds `n` (≥ 0) occurrences of `reason`; kNone is not counted.
  void add(Reason reason, std::int64_t n = 1);
  /// Counts one refusal of `reason` and, when `why` is given, tells it there (the odometry
  /// stores' reject paths).
  void refuse(Reason reason, std::string message, Rejection* why);
  /// Adds every count of `other`.
  void merge(const ReasonCounter& other);
  /// Occurrences of `reason` so far.
  std::int64_t count(Reason reason) const { return counts_[static_cast<std::size_t>(reason)]; }
  /// Sum over all reasons.
  std::int64_t total() const { return total_; }
  /// Number of distinct reasons counted.
  std::size_t size() const;
  bool empty() const { return total_ == 0; }
  /// The reasons counted so far with their counts, in table order (stable for the status
  /// message).
  std::vector<std::pair<Reason, std::int64_t>> counts() const;
  /// The reason with the largest count among those `select` accepts (the first in table order
  /// on a tie), or kNone.
  template <class Select>
  Reason most_frequent(Select select) const {
    Reason best = Reason::kNone;
    for (std::size_t i = 0; i < counts_.size(); ++i) {
      const auto r = static_cast<Reason>(i);
      if (counts_[i] > 0 && select(r) && (best == Reason::kNone || counts_[i] > count(best)))
        best = r;
    }
    return best;
  }
  void clear();

 private:
  std::array<std::int64_t, kReasonCount> counts_{};
  std::int64_t total_ = 0;
};

}  // namespace raymcl::service
