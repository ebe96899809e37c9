// The daemon's state-file writer (service/daemon/state_saver.hpp), in process: the newest offered
// state is what ends up on disk, at most at the configured rate, stamped by the wall clock given;
// failures are counted for RAYMCL_STATUS, never thrown at the filter thread.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "state_saver.hpp"
#include "test_support.hpp"

using namespace raymcl;
using namespace raymcl::service;

namespace {

SavedState state_at(double x) {
  SavedState s;
  s.T_map_body = make_pose_rpy(x, 1.0, 0.0, 0.0, 0.0, 0.5);
  s.covariance = 0.01 * Matrix6d::Identity();
  s.estimate_utime = static_cast<std::int64_t>(x * 1e6);
  return s;
}

std::string test_dir() {
  return test::temp_dir(std::string("state_saver_") +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

TEST(StateSaver, TheNewestOfferedStateIsOnDiskAfterStop) {
  const std::string path = test_dir() + "/raymcl.state";
  StateSaver saver(path, 1.0, [] { return std::int64_t{1765000000000000}; });
  for (int i = 1; i <= 200; ++i) saver.offer(state_at(i));
  saver.stop();
  const SavedState saved = read_state_file(path);
  EXPECT_EQ(saved.T_map_body.translation().x(), 200.0);
  EXPECT_EQ(saved.estimate_utime, 200000000);
  EXPECT_EQ(saved.written_utime, 1765000000000000);  // The clock given, at write time.
  // At 1 Hz: the first offer at once, then the newest one at stop; not one file per offer.
  EXPECT_GE(saver.writes(), 1);
  EXPECT_LE(saver.writes(), 3);
  EXPECT_FALSE(saver.take_failures());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(StateSaver, NothingOfferedNothingWritten) {
  const std::string path = test_dir() + "/raymcl.state";
  {
    StateSaver saver(path, 5.0, [] { return std::int64_t{1}; });
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(StateSaver, WritesAgainAfterEachPeriod) {
  const std::string path = test_dir() + "/raymcl.state";
  StateSaver saver(path, 200.0, [] { return std::int64_t{7}; });
  // Offers until a second file is written (5 ms apart at 200 Hz); no wall-clock limit asserted,
  // the test's own timeout is the bound.
  for (int i = 1; saver.writes() < 2; ++i) {
    saver.offer(state_at(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  saver.stop();
  EXPECT_GE(read_state_file(path).T_map_body.translation().x(), 2.0);
}

TEST(StateSaver, AFailedWriteIsCountedNotThrown) {
  const std::string path = test_dir() + "/gone/raymcl.state";
  StateSaver saver(path, 1000.0, [] { return std::int64_t{1}; });
  saver.offer(state_at(1));
  saver.stop();
  const auto failures = saver.take_failures();
  ASSERT_TRUE(failures);
  EXPECT_EQ(failures->count, 1);
  EXPECT_EQ(failures->message.rfind(path + ": cannot create", 0), 0u) << failures->message;
  EXPECT_FALSE(saver.take_failures());  // Taken once.
  EXPECT_EQ(saver.writes(), 0);
}

TEST(StateSaver, RateMustBePositive) {
  EXPECT_THROW(StateSaver("x", 0.0, [] { return std::int64_t{1}; }), std::invalid_argument);
}

}  // namespace
