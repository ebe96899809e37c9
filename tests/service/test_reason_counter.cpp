// Rejection counters reported on RAYMCL_STATUS (SPEC §4).
#include <gtest/gtest.h>

#include <string>

#include "raymcl/service/reason_counter.hpp"

namespace {

using raymcl::service::ReasonCounter;

TEST(ReasonCounter, CountsAndMerges) {
  ReasonCounter a;
  a.add("zlib");
  a.add("zlib");
  a.add("stale", 3);
  a.add("", 1);
  a.add("ignored", 0);
  EXPECT_EQ(a.count("zlib"), 2);
  EXPECT_EQ(a.count("stale"), 3);
  EXPECT_EQ(a.count("unknown"), 1);
  EXPECT_EQ(a.count("ignored"), 0);
  EXPECT_EQ(a.total(), 6);
  EXPECT_EQ(a.size(), 3u);
  ReasonCounter b;
  b.add("zlib", 5);
  b.merge(a);
  EXPECT_EQ(b.count("zlib"), 7);
  EXPECT_EQ(b.counts().begin()->first, "stale");  // sorted
  b.clear();
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.total(), 0);
}

TEST(ReasonCounter, DistinctReasonsCapped) {
  ReasonCounter c(4);
  for (int i = 0; i < 10; ++i) {
    std::string reason = "r";  // (not "r" + to_string: GCC 12 -Wrestrict false positive)
    reason += std::to_string(i);
    c.add(reason);
  }
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.count("other"), 7);
  EXPECT_EQ(c.total(), 10);
  c.add("r0");
  EXPECT_EQ(c.count("r0"), 2);  // existing reasons keep counting
}

}  // namespace
