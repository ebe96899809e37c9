// ordered_pipeline.hpp: every item is worked once and finished once, finishes come in item order
// after their own work, no two live items share a slot, at most in_flight items are live, and an
// exception from a stage reaches the caller; with one thread and with two.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "raymcl/ordered_pipeline.hpp"
#include "raymcl/parallel.hpp"

using namespace raymcl;

namespace {

struct Record {
  std::vector<int> worked;                ///< times work(k) ran, per item
  std::vector<std::size_t> finish_order;  ///< items in the order finish() saw them
  std::vector<std::size_t> value;         ///< what work(k) left in its slot, as finish() read it
  int max_live = 0;                       ///< most items between work start and finish end
  bool slot_shared = false;               ///< a live item's slot was taken by another
};

Record run(int threads, std::size_t n, std::size_t in_flight) {
  const ThreadLimit limit(threads);
  Record r;
  r.worked.assign(n, 0);
  std::vector<std::size_t> slot_value(in_flight == 0 ? 1 : in_flight);
  std::vector<std::atomic<int>> slot_users(slot_value.size());
  std::atomic<int> live{0}, max_live{0};
  std::atomic<bool> shared{false};
  ordered_pipeline(
      n, in_flight,
      [&](std::size_t k, std::size_t slot) {
        if (slot_users[slot].fetch_add(1) != 0) shared = true;
        const int now = live.fetch_add(1) + 1;
        for (int m = max_live.load(); now > m && !max_live.compare_exchange_weak(m, now);) {
        }
        ++r.worked[k];  // one writer per item
        // Uneven work, so that items overtake each other in the parallel stage.
        std::this_thread::sleep_for(std::chrono::microseconds(k % 3 == 0 ? 2000 : 100));
        slot_value[slot] = 1000 + k;
      },
      [&](std::size_t k, std::size_t slot) {
        r.finish_order.push_back(k);
        r.value.push_back(slot_value[slot]);
        slot_users[slot].fetch_sub(1);
        live.fetch_sub(1);
      });
  r.max_live = max_live.load();
  r.slot_shared = shared.load();
  return r;
}

TEST(OrderedPipeline, FinishesEveryItemOnceInOrderWithItsOwnSlot) {
  for (const int threads : {1, 2}) {
    for (const std::size_t in_flight : {std::size_t{1}, std::size_t{3}, std::size_t{5}}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, " << in_flight << " in flight");
      const std::size_t n = 40;
      const Record r = run(threads, n, in_flight);
      ASSERT_EQ(r.finish_order.size(), n);
      for (std::size_t k = 0; k < n; ++k) {
        EXPECT_EQ(r.worked[k], 1) << "item " << k;
        EXPECT_EQ(r.finish_order[k], k);
        EXPECT_EQ(r.value[k], 1000 + k) << "finish(" << k << ") read another item's slot";
      }
      EXPECT_FALSE(r.slot_shared);
      EXPECT_GE(r.max_live, 1);
      EXPECT_LE(r.max_live, static_cast<int>(in_flight));
    }
  }
}

TEST(OrderedPipeline, NoItemsAndZeroInFlight) {
  int calls = 0;
  ordered_pipeline(
      0, 4, [&](std::size_t, std::size_t) { ++calls; }, [&](std::size_t, std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
  const Record r = run(2, 6, 0);  // 0 counts as 1: one item at a time
  EXPECT_EQ(r.finish_order, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(r.max_live, 1);
}

TEST(OrderedPipeline, AStageExceptionReachesTheCaller) {
  const ThreadLimit limit(2);
  std::vector<std::size_t> finished;
  EXPECT_THROW(ordered_pipeline(
                   20, 3,
                   [](std::size_t k, std::size_t) {
                     if (k == 7) throw std::runtime_error("item 7");
                   },
                   [&](std::size_t k, std::size_t) { finished.push_back(k); }),
               std::runtime_error);
  for (const std::size_t k : finished) EXPECT_LT(k, 7u) << "an item after the failed one finished";
  EXPECT_THROW(ordered_pipeline(
                   20, 3, [](std::size_t, std::size_t) {},
                   [](std::size_t k, std::size_t) {
                     if (k == 4) throw std::invalid_argument("item 4");
                   }),
               std::invalid_argument);
}

}  // namespace
