// VO dropout bursts: one of the given length in each window, inside it, seeded.
#include <gtest/gtest.h>

#include "vo_dropout_bursts.hpp"

using namespace raymcl::sim;

TEST(VoDropoutBursts, OneBurstOfTheLengthInEveryWindow) {
  const std::int64_t first = 1'000'000'000, last = first + 60'000'000;  // 60 s
  const VoBurstOptions options{2.0, 10.0};
  const auto bursts = schedule_vo_bursts(options, first, last, 7);
  ASSERT_EQ(bursts.size(), 6u);
  for (std::size_t w = 0; w < bursts.size(); ++w) {
    EXPECT_EQ(bursts[w].end_utime - bursts[w].start_utime, 2'000'000);
    EXPECT_GE(bursts[w].start_utime, first + static_cast<std::int64_t>(w) * 10'000'000);
    EXPECT_LE(bursts[w].end_utime, first + static_cast<std::int64_t>(w + 1) * 10'000'000);
  }
  EXPECT_TRUE(in_burst(bursts, bursts[3].start_utime));
  EXPECT_FALSE(in_burst(bursts, bursts[3].end_utime));
  // Seeded: the same seed, the same bursts; another seed, others.
  const auto again = schedule_vo_bursts(options, first, last, 7);
  const auto other = schedule_vo_bursts(options, first, last, 8);
  EXPECT_EQ(again[2].start_utime, bursts[2].start_utime);
  EXPECT_NE(other[2].start_utime, bursts[2].start_utime);
  // A run shorter than a window has none; no length, none.
  EXPECT_TRUE(schedule_vo_bursts(options, first, first + 9'000'000, 7).empty());
  EXPECT_TRUE(schedule_vo_bursts({0.0, 10.0}, first, last, 7).empty());
  EXPECT_THROW(schedule_vo_bursts({11.0, 10.0}, first, last, 7), std::invalid_argument);
}
