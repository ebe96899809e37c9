#pragma once
/// \file parallel.hpp
/// The one seam between raymcl and TBB: every parallel loop goes through here (and every pipeline
/// through ordered_pipeline.hpp).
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

/// Flush-to-zero and denormals-are-zero on the calling thread while this object lives (Embree's
/// advice for tracing threads), then the thread's previous MXCSR modes again: FTZ/DAZ set for
/// tracing must not change later maths on the same thread (a TBB worker, or the caller's own
/// thread, which runs tasks too). Cheap; one at the start of every tracing task.
class FlushDenormalsScope {
 public:
  FlushDenormalsScope();
  ~FlushDenormalsScope();
  FlushDenormalsScope(const FlushDenormalsScope&) = delete;
  FlushDenormalsScope& operator=(const FlushDenormalsScope&) = delete;

 private:
  unsigned int saved_mxcsr_;
};

}  // namespace raymcl
