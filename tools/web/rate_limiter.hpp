#pragma once
/// \file rate_limiter.hpp
/// A token bucket: at most `rate` events per second on average, with bursts of up to `burst`
/// events after a quiet spell. Caps what each browser gets (slow links), what a client may send
/// (floods) and how often RAYMCL_INIT goes out. Time is passed in, so tests need no clock.
namespace raymcl::web {

/// Seconds on the monotonic clock: the time every rate limit and timeout here runs on.
double steady_seconds();

class TokenBucket {
 public:
  /// rate_hz <= 0 (or not finite) means unlimited; burst >= 1 token.
  TokenBucket(double rate_hz = 0.0, double burst = 1.0);

  /// Takes one token at time now_s (seconds, non-decreasing) if there is one.
  bool take(double now_s);
  /// Changes the rate, keeping the tokens already there (up to the new burst).
  void set_rate(double rate_hz, double burst);
  double rate_hz() const { return rate_hz_; }

 private:
  double rate_hz_;
  double burst_;
  double tokens_;
  double last_s_ = -1.0;
};

}  // namespace raymcl::web
