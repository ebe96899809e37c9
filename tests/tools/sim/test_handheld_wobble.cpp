// HandheldWobble: within its height range and amplitudes, smooth (a function of time, so the
// same motion at any frame rate), seeded, and still with scale 0.
#include <gtest/gtest.h>

#include <cmath>

#include "handheld_wobble.hpp"

using namespace raymcl::sim;

TEST(HandheldWobble, StaysInRangeAndIsSmooth) {
  WobbleOptions options;
  options.height_min_m = 1.2;
  options.height_max_m = 1.6;
  options.seed = 4;
  const HandheldWobble wobble(options);
  const double deg = M_PI / 180;
  Wobble previous = wobble.at(0.0);
  double low = 10, high = -10;
  for (double t = 0.001; t < 60.0; t += 0.001) {
    const Wobble w = wobble.at(t);
    EXPECT_GE(w.height_m, 1.2);
    EXPECT_LE(w.height_m, 1.6);
    EXPECT_LE(std::abs(w.roll), 2.0 * deg + 1e-12);
    EXPECT_LE(std::abs(w.pitch), 4.0 * deg + 1e-12);
    EXPECT_LE(std::abs(w.yaw), 3.0 * deg + 1e-12);
    // Smooth: at most ~0.3 m/s vertically and ~15 deg/s in any angle.
    EXPECT_LT(std::abs(w.height_m - previous.height_m), 0.3 * 0.001) << t;
    EXPECT_LT(std::abs(w.pitch - previous.pitch), 15 * deg * 0.001) << t;
    low = std::min(low, w.height_m), high = std::max(high, w.height_m);
    previous = w;
  }
  EXPECT_LT(low, 1.25);  // it uses the range
  EXPECT_GT(high, 1.55);
}

TEST(HandheldWobble, SeededAndStillWithScaleZero) {
  WobbleOptions a, b;
  a.seed = 1;
  b.seed = 2;
  EXPECT_EQ(HandheldWobble(a).at(3.3).roll, HandheldWobble(a).at(3.3).roll);
  EXPECT_NE(HandheldWobble(a).at(3.3).roll, HandheldWobble(b).at(3.3).roll);
  a.scale = 0.0;
  const Wobble w = HandheldWobble(a).at(7.7);
  EXPECT_DOUBLE_EQ(w.height_m, 1.4);
  EXPECT_EQ(w.roll, 0.0);
  EXPECT_EQ(w.pitch, 0.0);
  EXPECT_EQ(w.yaw, 0.0);
}
