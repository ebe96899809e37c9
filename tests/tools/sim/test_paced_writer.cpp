// PacedWriter: batches are written in the order queued, to every output, message by message;
// paced, none before its offset after the first; a failing output stops it and its exception
// reaches push() or finish(); a writer dropped without finish() ends without writing the rest.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "paced_writer.hpp"

using namespace raymcl::sim;

namespace {

using Clock = std::chrono::steady_clock;

/// Records what it is given and when; throws on the `fail_at`-th write (0 = never).
class RecordingOutput : public LcmOutput {
 public:
  explicit RecordingOutput(int fail_at = 0) : fail_at_(fail_at) {}
  void write(const std::string& channel, std::int64_t utime,
             const std::vector<std::uint8_t>& bytes) override {
    if (++writes_ == fail_at_) throw std::runtime_error("out.lcm: writing the LCM log failed");
    channels.push_back(channel);
    utimes.push_back(utime);
    sizes.push_back(bytes.size());
    times.push_back(Clock::now());
  }
  std::vector<std::string> channels;
  std::vector<std::int64_t> utimes;
  std::vector<std::size_t> sizes;
  std::vector<Clock::time_point> times;

 private:
  int fail_at_;
  int writes_ = 0;
};

std::vector<EncodedMessage> frame_batch(std::int64_t utime) {
  return {{"KINECT_FRAME", utime, std::vector<std::uint8_t>(100 + utime % 7)},
          {"GROUND_TRUTH", utime, std::vector<std::uint8_t>(8)}};
}

TEST(PacedWriter, WritesEveryBatchInOrderToEveryOutput) {
  std::vector<std::unique_ptr<LcmOutput>> outputs;
  outputs.push_back(std::make_unique<RecordingOutput>());
  outputs.push_back(std::make_unique<RecordingOutput>());
  PacedWriter writer(outputs, false, 2);
  for (int k = 0; k < 50; ++k) writer.push(0, frame_batch(1000 + k));
  writer.finish();
  EXPECT_TRUE(writer.late_ms().empty()) << "not paced: no lateness";
  for (const auto& output : outputs) {
    const auto& r = static_cast<const RecordingOutput&>(*output);
    ASSERT_EQ(r.channels.size(), 100u);
    for (int k = 0; k < 50; ++k) {
      EXPECT_EQ(r.channels[2 * k], "KINECT_FRAME");
      EXPECT_EQ(r.channels[2 * k + 1], "GROUND_TRUTH");
      EXPECT_EQ(r.utimes[2 * k], 1000 + k);
      EXPECT_EQ(r.sizes[2 * k], 100u + (1000 + k) % 7);
    }
  }
}

TEST(PacedWriter, PacedBatchesGoOutNoEarlierThanTheirOffsets) {
  std::vector<std::unique_ptr<LcmOutput>> outputs;
  outputs.push_back(std::make_unique<RecordingOutput>());
  PacedWriter writer(outputs, true, 3);
  const std::int64_t period_us = 20'000;
  for (int k = 0; k < 6; ++k) writer.push(k * period_us, frame_batch(k));
  writer.finish();
  const auto& r = static_cast<const RecordingOutput&>(*outputs[0]);
  ASSERT_EQ(r.times.size(), 12u);
  ASSERT_EQ(writer.late_ms().size(), 6u);
  // Each batch is due at the writer's start + its offset, measured on the writer's own clock.
  for (const double late : writer.late_ms()) EXPECT_GE(late, 0.0);
  // Seen from the output, the first batch goes out after the start by its own lateness and the
  // write (microseconds; more under the sanitizers: CI once saw batch 3 at 59,997 µs), so batch
  // k may follow it by that much less than k periods, and no more.
  const double first_after_start_us = writer.late_ms()[0] * 1e3 + 1000.0;
  for (int k = 1; k < 6; ++k) {
    const auto since_first =
        std::chrono::duration_cast<std::chrono::microseconds>(r.times[2 * k] - r.times[0]).count();
    EXPECT_GE(static_cast<double>(since_first), k * period_us - first_after_start_us)
        << "batch " << k << " went out early";
  }
}

TEST(PacedWriter, AFailingOutputStopsItAndTheErrorReachesTheCaller) {
  std::vector<std::unique_ptr<LcmOutput>> outputs;
  outputs.push_back(std::make_unique<RecordingOutput>(3));  // the second batch's first message
  PacedWriter writer(outputs, false, 1);
  bool thrown = false;
  try {
    for (int k = 0; k < 100; ++k) writer.push(0, frame_batch(k));
    writer.finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("out.lcm"), std::string::npos);
  }
  EXPECT_TRUE(thrown);
  const auto& r = static_cast<const RecordingOutput&>(*outputs[0]);
  EXPECT_EQ(r.channels.size(), 2u) << "nothing written after the failure";
}

TEST(PacedWriter, DroppedWithoutFinishItEnds) {
  std::vector<std::unique_ptr<LcmOutput>> outputs;
  outputs.push_back(std::make_unique<RecordingOutput>());
  const auto start = Clock::now();
  {
    PacedWriter writer(outputs, true, 4);
    for (int k = 0; k < 4; ++k) writer.push(k * 1'000'000, frame_batch(k));  // 1 s apart
  }
  // Not the 3 s the batches were due in, nor the 1 s of the next one: the rest is dropped.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 0.9);
  EXPECT_LE(static_cast<const RecordingOutput&>(*outputs[0]).channels.size(), 2u);
}

}  // namespace
