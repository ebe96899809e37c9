#include "raymcl/parallel.hpp"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

namespace raymcl {

void parallel_for(std::size_t n, std::size_t grain,
                  const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  if (grain == 0) grain = 1;
  if (n <= grain) {
    body(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

struct ThreadLimit::Impl {
  explicit Impl(int threads)
      : control(tbb::global_control::max_allowed_parallelism,
                static_cast<std::size_t>(threads > 0 ? threads : hardware_threads())) {}
  tbb::global_control control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>(threads)) {}
ThreadLimit::~ThreadLimit() = default;

int hardware_threads() { return tbb::info::default_concurrency(); }

FlushDenormalsScope::FlushDenormalsScope() : saved_mxcsr_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

FlushDenormalsScope::~FlushDenormalsScope() {
  // Only the two mode bits go back: exception flags raised meanwhile stay as they are.
  constexpr unsigned int kModes = _MM_FLUSH_ZERO_MASK | _MM_DENORMALS_ZERO_MASK;
  _mm_setcsr((_mm_getcsr() & ~kModes) | (saved_mxcsr_ & kModes));
}

}  // namespace raymcl
