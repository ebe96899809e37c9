// Status rules (status_classifier.hpp), including a fit that is not known.
#include <gtest/gtest.h>

#include <limits>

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
