#include "paced_writer.hpp"

#include <utility>

namespace raymcl::sim {

PacedWriter::PacedWriter(std::vector<std::unique_ptr<LcmOutput>>& outputs, bool pace,
                         std::size_t capacity)
    : outputs_(outputs), pace_(pace), capacity_(capacity > 0 ? capacity : 1) {
  thread_ = std::thread([this] { run(); });
}

PacedWriter::~PacedWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    abandoning_ = true;
  }
  stop();
}

void PacedWriter::push(std::int64_t offset_us, std::vector<EncodedMessage> batch) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < capacity_ || failure_; });
  if (failure_) std::rethrow_exception(failure_);
  queue_.push_back({offset_us, std::move(batch)});
  changed_.notify_all();
}

void PacedWriter::finish() {
  stop();
  if (failure_) std::rethrow_exception(failure_);
}

void PacedWriter::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PacedWriter::run() {
  bool first = true;
  std::chrono::steady_clock::time_point start;
  for (;;) {
    Batch batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || closing_ || abandoning_; });
      if (abandoning_ || queue_.empty()) return;  // abandoned, or closed with nothing left
      batch = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();  // room for push()
    try {
      if (pace_) {
        if (first) start = std::chrono::steady_clock::now();
        const auto due = start + std::chrono::microseconds(batch.offset_us);
        {
          // A sleep the destructor can cut short.
          std::unique_lock<std::mutex> lock(mutex_);
          if (changed_.wait_until(lock, due, [&] { return abandoning_; })) return;
        }
        late_ms_.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due)
                .count());
      }
      first = false;
      for (const EncodedMessage& m : batch.messages)
        for (auto& output : outputs_) output->write(m.channel, m.utime, m.bytes);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      failure_ = std::current_exception();
      changed_.notify_all();
      return;
    }
  }
}

}  // namespace raymcl::sim
