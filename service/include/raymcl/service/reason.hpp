#pragma once
/// \file reason.hpp
/// Every reason the service refuses or drops an input, in one table: a stable wire name (what
/// raymcl.status_t reason[] carries, docs/lcm_interface.md), the layer that produces it, and
/// what it means for a depth frame's accounting (frames_received = processed + dropped +
/// rejected; undecodable messages are not frames). The Localizer counts by this table only.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace raymcl::service {

/// Where in the pipeline a reason is found.
enum class Layer : std::uint8_t {
  kWire,        ///< The raw LCM buffer: fingerprint, lengths, caps (wire_guard).
  kDecode,      ///< The payload of a decoded message: sizes, formats, zlib (depth_decoder).
  kValidation,  ///< A decoded input against the config and the stream (Localizer, odometry).
  kPipeline,    ///< The filter's state (not initialised, an implausible VO delta, lost frames).
  kDaemon,      ///< The live daemon's scheduling (superseded, inbox overflow, shutdown, faults).
};

/// What a reason does to a depth frame on the books.
enum class FrameOutcome : std::uint8_t {
  kUndecodable,  ///< Not a frame at all: counted in messages_undecodable only.
  kRejected,     ///< Received and refused: frames_received and frames_rejected.
  kDropped,      ///< Received and not processed: frames_received and frames_dropped.
  kNotAFrame,    ///< Never applies to a frame (VO and init reasons; frames lost in transit).
};

enum class Reason : std::uint8_t {
  kNone,  ///< Nothing refused (a default Rejection).
  // Wire.
  kTruncated,    ///< The buffer ends inside a field.
  kBadHash,      ///< The fingerprint is not the channel's type.
  kClaimedSize,  ///< A length is negative or longer than the rest of the buffer.
  kTooLarge,     ///< The message or an array is over a WireLimits cap.
  kDecode,       ///< LCM's decoder failed after the wire check passed.
  // Decode.
  kBadSize,         ///< A payload size disagrees with the image geometry.
  kOversized,       ///< The image is larger than decode.max_width × max_height.
  kBadFormat,       ///< An unsupported depth or pixel format.
  kBadCompression,  ///< An unsupported compression.
  kZlib,            ///< The zlib stream is corrupt, truncated, or inflates beyond its claim.
  kNoDepthImage,    ///< A bot_core.images_t without a depth image.
  kNoImage,         ///< A colour image is absent (raymcl-vo).
  kJpeg,            ///< An undecodable JPEG (raymcl-vo).
  kInternal,        ///< Decoding failed unexpectedly (e.g. out of memory).
  // Validation.
  kWrongSize,       ///< The frame's size does not match the intrinsics (another aspect ratio).
  kNoValidDepth,    ///< Not one pixel has a return.
  kTimeBackwards,   ///< The frame is older than the last processed one.
  kDuplicateFrame,  ///< The frame has the time of the last processed one.
  kNonFinite,       ///< Odometry translation or rotation is NaN or infinite.
  kBadQuaternion,   ///< Odometry rotation is far from a unit quaternion.
  kBackwards,       ///< VO timestamp is not after its prev_timestamp.
  kDuplicate,       ///< The same VO interval (or pose time) again.
  kOutOfOrder,      ///< VO starts before the newest stored one ends (a pose: older).
  kStale,           ///< VO ends at or before the last processed frame.
  kBadInit,         ///< A RAYMCL_INIT request with invalid fields.
  kColourSize,      ///< Colour and depth sizes differ (raymcl-vo needs registered RGB-D).
  kBadPose,         ///< A pose-stream odometry position beyond any building (pose_odometry).
  // Pipeline.
  kNotInitialized,   ///< A frame came before any initialisation.
  kImplausibleJump,  ///< An odometry delta beyond max_speed / max_turn_rate, ignored by the filter.
  kInputGap,         ///< Frames missing from the input, inferred from timestamp gaps.
  kOdometryFailed,   ///< raymcl-vo's odometry failed on a frame.
  kOdometryJump,     ///< A pose-stream step beyond its max speed / turn rate (wheel slip, an
                     ///< estimator reset): no delta is taken across it.
  // Daemon.
  kSuperseded,       ///< A newer frame came before this one was processed.
  kInboxOverflow,    ///< The filter thread's inbox was full; the oldest input was dropped.
  kShutdown,         ///< The daemon stopped with this frame unprocessed.
  kFilterException,  ///< Processing threw an unexpected exception (caught, the daemon goes on).
  kStateFile,        ///< The state file could not be resumed from (corrupt, stale) or written.
  kStateResumed,     ///< The daemon started from its state file (not a fault: how it began).
};

inline constexpr std::size_t kReasonCount = static_cast<std::size_t>(Reason::kStateResumed) + 1;

struct ReasonInfo {
  Reason reason;
  std::string_view name;  ///< Stable wire name, lower_snake_case.
  Layer layer;
  FrameOutcome frame_outcome;  ///< For a frame refused with this reason.
  bool error;                  ///< A fault (sets last_error), not routine scheduling.
};

/// The row of `reason`.
const ReasonInfo& info(Reason reason);
inline std::string_view name(Reason reason) { return info(reason).name; }
inline Layer layer(Reason reason) { return info(reason).layer; }
std::string_view name(Layer layer);
/// The reason with this wire name, if any.
std::optional<Reason> parse_reason(std::string_view name);

}  // namespace raymcl::service
