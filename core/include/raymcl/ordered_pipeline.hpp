#pragma once
/// \file ordered_pipeline.hpp
/// The other half of the TBB seam (parallel.hpp): a stream of items whose expensive part runs in
/// parallel, several items at once, and whose results are consumed one at a time in item order.
#include <cstddef>
#include <functional>

namespace raymcl {

/// Runs items k = 0 … n − 1 through two stages, at most `in_flight` items at once
/// (tbb::parallel_pipeline: a serial in-order source, a parallel stage, a serial in-order sink):
///  - work(k, slot): in parallel with other items' work and with finish(), on any thread;
///  - finish(k, slot): one call at a time, in the order k = 0, 1, …, after work(k, slot).
/// `slot` = k mod in_flight names the per-item buffers: item k owns slot k mod in_flight from the
/// start of its work to the end of its finish, and no other live item has it (an item enters
/// only after the item in_flight before it has finished). With one thread (ThreadLimit) both stages
/// run on the calling thread. An exception from either stage stops the pipeline and is rethrown
/// here. in_flight 0 counts as 1.
void ordered_pipeline(std::size_t n, std::size_t in_flight,
                      const std::function<void(std::size_t item, std::size_t slot)>& work,
                      const std::function<void(std::size_t item, std::size_t slot)>& finish);

}  // namespace raymcl
