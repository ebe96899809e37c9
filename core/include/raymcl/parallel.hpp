#pragma once
/// \file parallel.hpp
/// The one seam between raymcl and TBB: every parallel loop goes through here.
#include <cstddef>
#include <functional>
#include <memory>

namespace raymcl {

/// Runs body(begin, end) over [0, n) in chunks of at least `grain` items, in parallel on the
/// current thread limit. Bodies must write disjoint outputs; the result must not depend on
/// the split (that is what keeps runs identical for any thread count).
void parallel_for(std::size_t n, std::size_t grain,
                  const std::function<void(std::size_t, std::size_t)>& body);

/// Limits the threads raymcl's parallel loops use while this object lives (0 = all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Number of hardware threads.
int hardware_threads();

/// Sets flush-to-zero and denormals-are-zero on the calling thread (Embree's advice for
/// tracing threads). Cheap; called at the start of every tracing task.
void set_flush_denormals();

}  // namespace raymcl
