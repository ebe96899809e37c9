// Refusal and drop counters reported on RAYMCL_STATUS (docs/lcm_interface.md), and the reason
// table they count by.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "raymcl/service/reason_counter.hpp"

namespace {

using raymcl::service::FrameOutcome;
using raymcl::service::info;
using raymcl::service::kReasonCount;
using raymcl::service::Layer;
using raymcl::service::parse_reason;
using raymcl::service::Reason;
using raymcl::service::ReasonCounter;

TEST(ReasonCounter, CountsMergesAndListsInTableOrder) {
  ReasonCounter a;
  a.add(Reason::kZlib);
  a.add(Reason::kZlib);
  a.add(Reason::kStale, 3);
  a.add(Reason::kNone, 5);       // Nothing refused: not counted.
  a.add(Reason::kTruncated, 0);  // Zero and negative counts add nothing.
  a.add(Reason::kTruncated, -2);
  EXPECT_EQ(a.count(Reason::kZlib), 2);
  EXPECT_EQ(a.count(Reason::kStale), 3);
  EXPECT_EQ(a.count(Reason::kNone), 0);
  EXPECT_EQ(a.count(Reason::kTruncated), 0);
  EXPECT_EQ(a.total(), 5);
  EXPECT_EQ(a.size(), 2u);
  ReasonCounter b;
  b.add(Reason::kZlib, 5);
  b.merge(a);
  EXPECT_EQ(b.count(Reason::kZlib), 7);
  const auto counts = b.counts();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0].first, Reason::kZlib);  // Table order: decode before validation.
  EXPECT_EQ(counts[1].first, Reason::kStale);
  EXPECT_EQ(counts[1].second, 3);
  b.clear();
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.total(), 0);
}

TEST(ReasonCounter, MostFrequentAmongSelected) {
  ReasonCounter c;
  c.add(Reason::kStale, 9);
  c.add(Reason::kWrongSize, 4);
  c.add(Reason::kNoValidDepth, 4);
  const auto frame_reason = [](Reason r) {
    return info(r).frame_outcome == FrameOutcome::kRejected;
  };
  // stale is not a frame reason; a tie goes to the first in table order.
  EXPECT_EQ(c.most_frequent(frame_reason), Reason::kWrongSize);
  EXPECT_EQ(c.most_frequent([](Reason) { return true; }), Reason::kStale);
  EXPECT_EQ(ReasonCounter().most_frequent(frame_reason), Reason::kNone);
}

TEST(ReasonTable, NamesAreUniqueStableAndParse) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kReasonCount; ++i) {
    const auto r = static_cast<Reason>(i);
    EXPECT_EQ(info(r).reason, r);
    const std::string name(info(r).name);
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(parse_reason(name), r) << name;
    for (char ch : name) EXPECT_TRUE((ch >= 'a' && ch <= 'z') || ch == '_') << name;
  }
  EXPECT_FALSE(parse_reason("no_such_reason").has_value());
  // Names are a wire format (raymcl.status_t reason[]): spot checks of ones users match on.
  EXPECT_EQ(info(Reason::kWrongSize).name, "wrong_size");
  EXPECT_EQ(info(Reason::kSuperseded).name, "superseded");
  EXPECT_EQ(info(Reason::kOversized).name, "oversized");
  EXPECT_EQ(info(Reason::kFilterException).name, "filter_exception");
  EXPECT_EQ(info(Reason::kStateFile).name, "state_file");
  EXPECT_EQ(info(Reason::kStateResumed).name, "state_resumed");
}

TEST(ReasonTable, LayersAndFrameOutcomes) {
  // Wire refusals are undecodable messages, never frames.
  for (Reason r : {Reason::kTruncated, Reason::kBadHash, Reason::kClaimedSize, Reason::kTooLarge,
                   Reason::kDecode}) {
    EXPECT_EQ(info(r).layer, Layer::kWire);
    EXPECT_EQ(info(r).frame_outcome, FrameOutcome::kUndecodable);
  }
  // An oversized frame is a frame rejected for its size, not an undecodable message.
  EXPECT_EQ(info(Reason::kOversized).layer, Layer::kDecode);
  EXPECT_EQ(info(Reason::kOversized).frame_outcome, FrameOutcome::kRejected);
  EXPECT_EQ(info(Reason::kWrongSize).layer, Layer::kValidation);
  EXPECT_EQ(info(Reason::kNotInitialized).layer, Layer::kPipeline);
  EXPECT_EQ(info(Reason::kNotInitialized).frame_outcome, FrameOutcome::kDropped);
  for (Reason r :
       {Reason::kSuperseded, Reason::kInboxOverflow, Reason::kShutdown, Reason::kFilterException}) {
    EXPECT_EQ(info(r).layer, Layer::kDaemon);
    EXPECT_EQ(info(r).frame_outcome, FrameOutcome::kDropped);
  }
  // The daemon's state file concerns no input: an unusable file is a fault, a resume is not.
  for (Reason r : {Reason::kStateFile, Reason::kStateResumed}) {
    EXPECT_EQ(info(r).layer, Layer::kDaemon);
    EXPECT_EQ(info(r).frame_outcome, FrameOutcome::kNotAFrame);
  }
  EXPECT_TRUE(info(Reason::kStateFile).error);
  EXPECT_FALSE(info(Reason::kStateResumed).error);
  // Routine scheduling is no error; faults are.
  EXPECT_FALSE(info(Reason::kSuperseded).error);
  EXPECT_TRUE(info(Reason::kFilterException).error);
  EXPECT_TRUE(info(Reason::kZlib).error);
}

}  // namespace
