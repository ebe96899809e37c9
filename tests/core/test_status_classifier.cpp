// Status rules (status_classifier.hpp) and the recovery monitor's notion of a judged frame
// (recovery_monitor.hpp), which feeds them.
#include <gtest/gtest.h>

#include <limits>

#include "raymcl/recovery_monitor.hpp"
#include "raymcl/status_classifier.hpp"

using namespace raymcl;

TEST(StatusClassifier, TheRulesInOrder) {
  const StatusParams params;
  StatusInputs in;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kInitializing);
  in.measured = true;
  in.sigma_xy = 0.1;
  in.cluster_mass = 0.95;
  in.fit_fast = 0.9;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kTracking);
  in.suspect = true;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kUncertain);
  in.suspect = false;
  in.cluster_mass = 0.5;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kUncertain);
  in.cluster_mass = 0.95;
  in.fit_fast = 0.5 * params.lost_fit;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kLost);
  in.fit_fast = 0.9;
  in.sigma_xy = 2.0 * params.lost_sigma_xy;
  EXPECT_EQ(classify_status(in, params), FilterStatus::kLost);
}

TEST(StatusClassifier, AnUnknownFitIsNotLost) {
  StatusInputs in;
  in.measured = true;
  in.sigma_xy = 0.1;
  in.cluster_mass = 0.95;
  in.fit_fast = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(classify_status(in, StatusParams{}), FilterStatus::kTracking);
}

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
