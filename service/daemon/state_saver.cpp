#include "state_saver.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

namespace raymcl::service {
namespace {
std::chrono::steady_clock::duration period_of(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("state saver: save rate must be positive");
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
}
}  // namespace

StateSaver::StateSaver(std::string path, double save_rate_hz, Clock clock)
    : path_(std::move(path)),
      period_(period_of(save_rate_hz)),
      clock_(std::move(clock)),
      thread_(&StateSaver::loop, this) {}

StateSaver::~StateSaver() { stop(); }

void StateSaver::offer(const SavedState& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    offered_ = state;
  }
  wake_.notify_one();
}

void StateSaver::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

std::optional<StateSaver::Failures> StateSaver::take_failures() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failures_.count == 0) return std::nullopt;
  Failures taken = std::move(failures_);
  failures_ = {};
  return taken;
}

std::int64_t StateSaver::writes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writes_;
}

void StateSaver::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next_write = std::chrono::steady_clock::now();
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || offered_.has_value(); });
    // At most one write per period; stopping writes at once.
    wake_.wait_until(lock, next_write, [&] { return stopping_; });
    if (!offered_) break;  // Stopping with nothing left to write.
    SavedState state = *offered_;
    offered_.reset();
    // The disk is touched without the lock: offer() never waits for it.
    lock.unlock();
    state.written_utime = clock_();
    std::string failure;
    try {
      write_state_file(path_, state);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    next_write = std::chrono::steady_clock::now() + period_;
    lock.lock();
    if (failure.empty()) {
      ++writes_;
    } else {
      ++failures_.count;
      failures_.message = failure;
    }
  }
}

}  // namespace raymcl::service
