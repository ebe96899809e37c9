#pragma once
/// \file reason_counter.hpp
/// Counts of rejections by machine-stable reason, reported by raymcl.status_t
/// (reason[], reason_count[]; SPEC §4).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace raymcl::service {

/// A small map reason → count. Reasons come from this code (short constants), but the number of
/// distinct keys is capped anyway so that the status message stays bounded; further new reasons
/// are counted under "other". Not thread-safe (the daemon updates it from the LCM thread).
class ReasonCounter {
 public:
  static constexpr std::size_t kDefaultMaxReasons = 64;  ///< Distinct reasons kept.

  explicit ReasonCounter(std::size_t max_reasons = kDefaultMaxReasons);

  /// Adds `n` (≥ 0) occurrences of `reason` (an empty reason counts as "unknown").
  void add(std::string_view reason, std::int64_t n = 1);

  /// Adds every count of `other`.
  void merge(const ReasonCounter& other);

  /// Occurrences of `reason` so far (0 if never seen).
  std::int64_t count(std::string_view reason) const;

  /// Sum over all reasons.
  std::int64_t total() const { return total_; }

  /// Number of distinct reasons.
  std::size_t size() const { return counts_.size(); }
  bool empty() const { return counts_.empty(); }

  /// All counts, sorted by reason (stable order for the status message).
  const std::map<std::string, std::int64_t, std::less<>>& counts() const { return counts_; }

  void clear();

 private:
  std::size_t max_reasons_;
  std::map<std::string, std::int64_t, std::less<>> counts_;
  std::int64_t total_ = 0;
};

}  // namespace raymcl::service
