#include "raymcl/service/step_statistics.hpp"

#include <algorithm>

namespace raymcl::service {

RecentSamples::RecentSamples(std::size_t capacity) : values_(std::max<std::size_t>(capacity, 1)) {}

void RecentSamples::add(double value) {
  values_[next_] = value;
  next_ = (next_ + 1) % values_.size();
  count_ = std::min(count_ + 1, values_.size());
}

double RecentSamples::median() const {
  if (count_ == 0) return 0.0;
  std::vector<double> sorted(values_.begin(),
                             values_.begin() + static_cast<std::ptrdiff_t>(count_));
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>((count_ - 1) / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle;
}

double RecentSamples::max() const {
  if (count_ == 0) return 0.0;
  return *std::max_element(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(count_));
}

}  // namespace raymcl::service
