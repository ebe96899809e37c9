#pragma once
/// \file step_statistics.hpp
/// Recent filter step times and input frame intervals, for RAYMCL_STATUS and the daemon's time
/// budget: a fixed window of the latest samples (no allocation after construction).
#include <cstddef>
#include <vector>

namespace raymcl::service {

class RecentSamples {
 public:
  /// Keeps the latest `capacity` samples (at least 1).
  explicit RecentSamples(std::size_t capacity = 64);
  void add(double value);
  std::size_t size() const { return count_; }
  /// Median of the window (the lower one for an even count); 0 when empty.
  double median() const;
  /// Largest sample of the window; 0 when empty.
  double max() const;
  void clear() { count_ = next_ = 0; }

 private:
  std::vector<double> values_;
  std::size_t count_ = 0, next_ = 0;
};

}  // namespace raymcl::service
