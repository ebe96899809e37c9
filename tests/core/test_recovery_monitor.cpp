// The recovery monitor (recovery_monitor.hpp): which frames it judges.
#include <gtest/gtest.h>

#include "raymcl/recovery_monitor.hpp"

using namespace raymcl;

TEST(RecoveryMonitor, OnlyFramesWithEnoughPixelsAreJudged) {
  RecoveryMonitor monitor;
  EXPECT_FALSE(monitor.judged());
  const int few = monitor.params().min_valid_pixels - 1;
  monitor.observe(0.0, few, 0.1);
  EXPECT_FALSE(monitor.judged()) << "a view of floor alone says nothing";
  EXPECT_EQ(monitor.state().fit_fast, 0.0);
  monitor.observe(0.9, monitor.params().min_valid_pixels, 0.1);
  EXPECT_TRUE(monitor.judged());
  EXPECT_DOUBLE_EQ(monitor.state().fit_fast, 0.9);
  monitor.observe(0.0, few, 0.1);
  EXPECT_DOUBLE_EQ(monitor.state().fit_fast, 0.9) << "an unjudged frame leaves the averages";
  monitor.reset();
  EXPECT_FALSE(monitor.judged());
}
