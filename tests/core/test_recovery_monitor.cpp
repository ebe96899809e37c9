// The recovery monitor (recovery_monitor.hpp): which frames it judges, what is a collapse.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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

namespace {

/// Feeds `seconds` of frames at 30 Hz whose fit goes linearly from `from` to `to`; returns the
/// time (s, from the start of this stretch) of the first suspected frame, or NaN.
double feed(RecoveryMonitor& monitor, double from, double to, double seconds) {
  const double dt = 1.0 / 30.0;
  const int frames = static_cast<int>(std::lround(seconds / dt));
  double first_suspect = std::nan("");
  for (int k = 1; k <= frames; ++k) {
    const double fit = from + (to - from) * k / frames;
    if (monitor.observe(fit, 300, dt).suspect && std::isnan(first_suspect)) first_suspect = k * dt;
  }
  return first_suspect;
}

}  // namespace

TEST(RecoveryMonitor, AJumpIsSuspectedAndStaysSuspectedUntilTheFitRecovers) {
  for (const double after : {0.45, 0.6, 0.65}) {
    RecoveryMonitor monitor;
    EXPECT_TRUE(std::isnan(feed(monitor, 0.95, 0.95, 5.0)));
    // A kidnapping: the fit drops from one frame to the next, and stays there.
    const double suspected_after = feed(monitor, after, after, 2.5);
    EXPECT_LT(suspected_after, 1.0) << "fit " << after;
    EXPECT_TRUE(monitor.state().suspect)
        << "fit " << after << ": still suspect long after the collapse_s window";
    feed(monitor, 0.95, 0.95, 1.0);
    EXPECT_FALSE(monitor.state().suspect) << "the fit came back";
  }
}

TEST(RecoveryMonitor, AFitSinkingOverSecondsIsNotAKidnapping) {
  // A scanned map's holes: as the view turns onto them the fit sinks from 0.95 to 0.5 over
  // 4 s (the real redkitchen frames: 0.95 to 0.6 over about 2.5 s). Above min_fit, no alarm.
  RecoveryMonitor monitor;
  feed(monitor, 0.95, 0.95, 2.0);
  EXPECT_TRUE(std::isnan(feed(monitor, 0.95, 0.5, 4.0)));
  EXPECT_TRUE(std::isnan(feed(monitor, 0.5, 0.5, 3.0)));
  // From there, a jump is still one (to a fit above min_fit: the drop alone is suspect).
  EXPECT_LT(feed(monitor, 0.36, 0.36, 2.0), 1.5);
  // The same sinking within half a second is a collapse.
  RecoveryMonitor fast;
  feed(fast, 0.95, 0.95, 2.0);
  double suspected_after = feed(fast, 0.95, 0.5, 0.5);
  if (std::isnan(suspected_after)) suspected_after = 0.5 + feed(fast, 0.5, 0.5, 1.0);
  EXPECT_LT(suspected_after, 1.5);
  // And below min_fit a sinking fit is suspect however slowly it got there.
  RecoveryMonitor slow;
  feed(slow, 0.95, 0.95, 2.0);
  EXPECT_FALSE(std::isnan(feed(slow, 0.95, 0.2, 8.0)));
}

TEST(RecoveryMonitor, AJumpThenASinkingFitIsAKidnapping) {
  // The office kidnap-s1 scenario: the camera jumps 24 m, the first frames of the wrong place
  // still fit 0.84, and the fit then sinks to 0.56 over 2.7 s as the views part.
  RecoveryMonitor monitor;
  feed(monitor, 0.98, 0.98, 5.0);
  EXPECT_TRUE(std::isnan(feed(monitor, 0.72, 0.72, 1.0 / 30)));
  EXPECT_TRUE(monitor.state().jumped);
  EXPECT_TRUE(std::isnan(feed(monitor, 0.84, 0.84, 0.3)));
  EXPECT_FALSE(std::isnan(feed(monitor, 0.84, 0.56, 2.7))) << "suspected while it sinks";
  // A person passing: the fit jumps down and comes back; the jump is forgotten, and a slow
  // sinking afterwards is the map's again.
  RecoveryMonitor passing;
  feed(passing, 0.95, 0.95, 5.0);
  feed(passing, 0.7, 0.7, 0.2);
  EXPECT_TRUE(passing.state().jumped);
  feed(passing, 0.95, 0.95, 1.0);
  EXPECT_FALSE(passing.state().jumped);
  EXPECT_TRUE(std::isnan(feed(passing, 0.95, 0.5, 4.0)));
}

TEST(RecoveryMonitor, WithoutOdometryASinkingFitIsSuspectAtAnyPace) {
  // Dead reckoning, the estimate itself drifts off the place slowly: the fit sinks with it.
  RecoveryMonitor monitor;
  const double dt = 1.0 / 30.0;
  double without_vo = 0.0;
  bool suspected = false;
  for (int k = 0; k < 150; ++k) monitor.observe(0.95, 300, dt, 0.0);
  for (int k = 1; k <= 120; ++k) {
    without_vo += dt;
    suspected = suspected || monitor.observe(0.95 - 0.45 * k / 120, 300, dt, without_vo).suspect;
  }
  EXPECT_TRUE(suspected) << "the same sinking with VO is not suspect (above)";
}

TEST(RecoveryMonitor, RejectsABadCollapseWindow) {
  RecoveryMonitorParams params;
  params.collapse_s = 0.0;
  EXPECT_THROW(RecoveryMonitor{params}, std::invalid_argument);
  params = RecoveryMonitorParams{};
  params.jump_ratio = 1.5;
  EXPECT_THROW(RecoveryMonitor{params}, std::invalid_argument);
  params = RecoveryMonitorParams{};
  params.fit_sigma2 = 0.0;
  EXPECT_THROW(RecoveryMonitor{params}, std::invalid_argument);
}
