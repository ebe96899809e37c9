#include "rate_limiter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace raymcl::web {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TokenBucket::TokenBucket(double rate_hz, double burst)
    : rate_hz_(rate_hz), burst_(std::max(1.0, burst)), tokens_(burst_) {}

void TokenBucket::set_rate(double rate_hz, double burst) {
  rate_hz_ = rate_hz;
  burst_ = std::max(1.0, burst);
  tokens_ = std::min(tokens_, burst_);
}

bool TokenBucket::take(double now_s) {
  if (!(rate_hz_ > 0.0) || !std::isfinite(rate_hz_)) return true;
  if (last_s_ >= 0.0 && now_s > last_s_)
    tokens_ = std::min(burst_, tokens_ + (now_s - last_s_) * rate_hz_);
  if (last_s_ < 0.0 || now_s > last_s_) last_s_ = now_s;
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace raymcl::web
