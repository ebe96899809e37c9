// Fuzz target: the daemon's whole message-handling path. The input is a sequence of records
// [channel selector u8][length u16 little-endian][message bytes]; the selector picks the
// channel (KINECT_FRAME, OPENNI_FRAME, KINECT_REL_ODOMETRY — VO or wheel poses, by fingerprint —,
// RAYMCL_INIT or one the daemon does not listen to), the last record takes what is left. Each
// message goes through BusDecoder::decode and Localizer::accept into a real Localizer on
// maps/room/room.ply; decoded frames go through process_frame (or drop_frame past the first four),
// and the outputs are encoded as the daemon publishes them.
#include <cmath>
#include <memory>
#include <string>

#include "fuzz_common.hpp"
#include "raymcl/service/bus_decoder.hpp"
#include "raymcl/service/bus_messages.hpp"
#include "raymcl/service/output_publisher.hpp"

using namespace raymcl;
using namespace raymcl::service;

namespace {

LocalizerConfig fuzz_config() {
  LocalizerConfig c;
  c.map_file = std::string(RAYMCL_SOURCE_DIR) + "/maps/room/room.ply";
  // Small frames (40×30, a 640×480 Kinect scaled by 1/16) keep an execution cheap; the decimated
  // likelihood image is the default 20×15.
  c.intrinsics = Intrinsics{40, 30, 525.0 / 16, 525.0 / 16, 19.5, 14.5};
  c.filter.initial_particles = 32;
  c.filter.global_particles = 64;
  c.filter.resampling.kld.n_min = 16;
  c.filter.resampling.kld.n_max = 64;
  c.init.mode = InitMode::kGlobal;
  c.decode.max_width = 256;
  c.decode.max_height = 256;
  // The odometry channel takes fovis.update_t and bot_core.pose_t alike (by fingerprint).
  OdometryInputConfig odometry;
  odometry.channel = c.channels.odometry;
  c.odometry_inputs = {odometry};
  return c;
}

Localizer& localizer() {
  static const std::unique_ptr<Localizer> instance = std::make_unique<Localizer>(fuzz_config());
  return *instance;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  localizer();  // Map load and free-space scan once, before the first input.
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Localizer& loc = localizer();
  loc.initialize_from_config();  // Same start for every input (counters accumulate).
  const LocalizerConfig& config = loc.config();
  const ChannelConfig& ch = config.channels;
  static const BusDecoder decoder(config);
  const std::string channels[] = {ch.kinect_frame, ch.openni_frame, ch.odometry, ch.init,
                                  "GROUND_TRUTH"};
  OutputPublisher publisher(
      ch, config.publish,
      [](const std::string&, const std::vector<std::uint8_t>& bytes, std::int64_t) {
        raymcl::fuzz::require(!bytes.empty(), "empty output message");
      });
  std::size_t pos = 0;
  int frames = 0;
  while (pos + 3 <= size) {
    const std::string& channel = channels[data[pos] % 5];
    std::size_t len =
        static_cast<std::size_t>(data[pos + 1]) | (static_cast<std::size_t>(data[pos + 2]) << 8);
    pos += 3;
    len = std::min(len, size - pos);
    BusInput input = decoder.decode(channel, data + pos, len);
    pos += len;
    if (auto* why = std::get_if<Rejection>(&input))
      raymcl::fuzz::require(why->reason != Reason::kNone, "rejection without a reason");
    auto frame = loc.accept(channel, std::move(input), static_cast<std::int64_t>(pos));
    if (!frame) continue;
    if (++frames > 4) {  // Bound the work per input; the rest is only decoded, and dropped.
      loc.drop_frame(Reason::kSuperseded, frame->utime);
      continue;
    }
    if (auto out = loc.process_frame(*frame)) {
      raymcl::fuzz::require(out->estimate.pose.T_map_body.matrix().allFinite(),
                            "estimate is not finite");
      raymcl::fuzz::require(out->estimate.pose.covariance.allFinite(), "covariance is not finite");
      publisher.publish_frame(*out, loc.filter(), 1.0, out->utime);
    }
  }
  const ServiceStats& s = loc.stats();
  raymcl::fuzz::require(
      s.frames_received == s.frames_processed + s.frames_dropped + s.frames_rejected,
      "frames_received != processed + dropped + rejected");
  raymcl::fuzz::require(s.reasons.size() <= kReasonCount, "reason counter beyond the table");
  publisher.publish_status(s, loc.filter(), 0, 0.0);
  if (std::getenv("RAYMCL_FUZZ_VERBOSE"))
    std::fprintf(
        stderr,
        "  frames received %lld processed %lld rejected %lld, VO %lld (%lld rejected), "
        "init %lld, last error: %s\n",
        static_cast<long long>(s.frames_received), static_cast<long long>(s.frames_processed),
        static_cast<long long>(s.frames_rejected), static_cast<long long>(s.odometry_received),
        static_cast<long long>(s.odometry_rejected), static_cast<long long>(s.init_received),
        s.last_error.c_str());
  return 0;
}
