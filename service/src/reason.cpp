#include "raymcl/service/reason.hpp"

#include <array>

namespace raymcl::service {
namespace {

using L = Layer;
using F = FrameOutcome;

// In enum order (checked below). The names are a wire format: never rename one.
constexpr std::array<ReasonInfo, kReasonCount> kTable{{
    {Reason::kNone, "none", L::kValidation, F::kNotAFrame, false},
    {Reason::kTruncated, "truncated", L::kWire, F::kUndecodable, true},
    {Reason::kBadHash, "bad_hash", L::kWire, F::kUndecodable, true},
    {Reason::kClaimedSize, "claimed_size", L::kWire, F::kUndecodable, true},
    {Reason::kTooLarge, "too_large", L::kWire, F::kUndecodable, true},
    {Reason::kDecode, "decode", L::kWire, F::kUndecodable, true},
    {Reason::kBadSize, "bad_size", L::kDecode, F::kRejected, true},
    {Reason::kOversized, "oversized", L::kDecode, F::kRejected, true},
    {Reason::kBadFormat, "bad_format", L::kDecode, F::kRejected, true},
    {Reason::kBadCompression, "bad_compression", L::kDecode, F::kRejected, true},
    {Reason::kZlib, "zlib", L::kDecode, F::kRejected, true},
    {Reason::kNoDepthImage, "no_depth_image", L::kDecode, F::kRejected, true},
    {Reason::kNoImage, "no_image", L::kDecode, F::kRejected, true},
    {Reason::kJpeg, "jpeg", L::kDecode, F::kRejected, true},
    {Reason::kInternal, "internal", L::kDecode, F::kRejected, true},
    {Reason::kWrongSize, "wrong_size", L::kValidation, F::kRejected, true},
    {Reason::kNoValidDepth, "no_valid_depth", L::kValidation, F::kRejected, true},
    {Reason::kTimeBackwards, "time_backwards", L::kValidation, F::kRejected, true},
    {Reason::kDuplicateFrame, "duplicate_frame", L::kValidation, F::kRejected, true},
    {Reason::kNonFinite, "non_finite", L::kValidation, F::kNotAFrame, true},
    {Reason::kBadQuaternion, "bad_quaternion", L::kValidation, F::kNotAFrame, true},
    {Reason::kBackwards, "backwards", L::kValidation, F::kNotAFrame, true},
    {Reason::kDuplicate, "duplicate", L::kValidation, F::kNotAFrame, true},
    {Reason::kOutOfOrder, "out_of_order", L::kValidation, F::kNotAFrame, true},
    {Reason::kStale, "stale", L::kValidation, F::kNotAFrame, true},
    {Reason::kBadInit, "bad_init", L::kValidation, F::kNotAFrame, true},
    {Reason::kColourSize, "colour_size", L::kValidation, F::kRejected, true},
    {Reason::kBadPose, "bad_pose", L::kValidation, F::kNotAFrame, true},
    {Reason::kNotInitialized, "not_initialized", L::kPipeline, F::kDropped, false},
    {Reason::kImplausibleJump, "implausible_jump", L::kPipeline, F::kNotAFrame, true},
    {Reason::kInputGap, "input_gap", L::kPipeline, F::kNotAFrame, false},
    {Reason::kOdometryFailed, "odometry", L::kPipeline, F::kRejected, true},
    {Reason::kOdometryJump, "odometry_jump", L::kPipeline, F::kNotAFrame, true},
    {Reason::kSuperseded, "superseded", L::kDaemon, F::kDropped, false},
    {Reason::kInboxOverflow, "inbox_overflow", L::kDaemon, F::kDropped, false},
    {Reason::kShutdown, "shutdown", L::kDaemon, F::kDropped, false},
    {Reason::kFilterException, "filter_exception", L::kDaemon, F::kDropped, true},
    {Reason::kStateFile, "state_file", L::kDaemon, F::kNotAFrame, true},
    {Reason::kStateResumed, "state_resumed", L::kDaemon, F::kNotAFrame, false},
}};

constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < kTable.size(); ++i)
    if (static_cast<std::size_t>(kTable[i].reason) != i) return false;
  return true;
}
static_assert(table_in_enum_order(), "kTable rows must follow the Reason enum");

}  // namespace

const ReasonInfo& info(Reason reason) {
  const auto i = static_cast<std::size_t>(reason);
  return kTable[i < kTable.size() ? i : 0];
}

std::string_view name(Layer layer) {
  switch (layer) {
    case Layer::kWire:
      return "wire";
    case Layer::kDecode:
      return "decode";
    case Layer::kValidation:
      return "validation";
    case Layer::kPipeline:
      return "pipeline";
    case Layer::kDaemon:
      return "daemon";
  }
  return "unknown";
}

std::optional<Reason> parse_reason(std::string_view text) {
  for (const ReasonInfo& row : kTable)
    if (row.name == text) return row.reason;
  return std::nullopt;
}

}  // namespace raymcl::service
