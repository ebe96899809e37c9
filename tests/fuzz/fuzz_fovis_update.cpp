// Fuzz target: a stream of raw KINECT_REL_ODOMETRY messages (fovis.update_t, fixed size) through
// the wire guard and LCM's decoder into an OdometryAccumulator, then composing and consuming
// frame intervals chosen by the input (timestamps, NaNs, quaternions, covariances, order).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fovis/update_t.hpp"
#include "fuzz_common.hpp"
#include "raymcl/service/odometry_accumulator.hpp"
#include "raymcl/service/wire_guard.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  OdometryAccumulatorConfig config;
  config.max_updates = 8;  // Small, so that eviction is reached.
  OdometryAccumulator acc(config);
  const std::size_t record = static_cast<std::size_t>(fovis::update_t{}.getEncodedSize());
  std::vector<std::int64_t> stamps;
  std::size_t pos = 0;
  while (pos < size) {
    const std::size_t len = std::min(record, size - pos);
    fovis::update_t msg;
    Rejection why;
    if (safe_decode(data + pos, len, msg, why)) {
      const OdometryAddResult r = acc.add(msg, &why);
      if (r == OdometryAddResult::kRejected)
        raymcl::fuzz::require(why.reason != Reason::kNone, "odometry rejected without a reason");
      stamps.push_back(msg.prev_timestamp);
      stamps.push_back(msg.timestamp);
    } else {
      raymcl::fuzz::require(why.reason != Reason::kNone, "safe_decode failed without a reason");
    }
    raymcl::fuzz::require(acc.size() <= config.max_updates, "accumulator beyond max_updates");
    pos += len;
  }
  // Compose over every pair of seen stamps (bounded: at most a few hundred pairs).
  if (stamps.size() > 24) stamps.resize(24);
  for (std::int64_t a : stamps) {
    for (std::int64_t b : stamps) {
      const auto delta = acc.compose(a, b);
      if (!delta) continue;
      raymcl::fuzz::require(b > a, "composed a delta over an empty interval");
      raymcl::fuzz::require(delta->T_prev_curr.matrix().allFinite(), "composed delta not finite");
      const double det = delta->T_prev_curr.linear().determinant();
      raymcl::fuzz::require(std::abs(det - 1.0) < 1e-3, "composed rotation not orthonormal");
    }
  }
  for (std::int64_t t : stamps) {
    acc.take(t == INT64_MIN ? t : t - 1, t);
    acc.consume(t);
  }
  return 0;
}
