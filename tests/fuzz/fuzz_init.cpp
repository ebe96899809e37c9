// Fuzz target: a raw RAYMCL_INIT message (raymcl.init_t) through the wire guard and LCM's
// decoder (its handling by a real filter is fuzzed by fuzz_bus_pipeline).
#include "fuzz_common.hpp"
#include "raymcl/init_t.hpp"
#include "raymcl/service/wire_guard.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  raymcl::init_t msg;
  Rejection why;
  const bool ok = safe_decode(data, size, msg, why);
  raymcl::fuzz::require(ok || why.reason != Reason::kNone, "safe_decode failed without a reason");
  if (ok) {
    // A decoded message re-encodes to what was read (trailing bytes aside).
    raymcl::fuzz::require(static_cast<std::size_t>(msg.getEncodedSize()) <= size,
                          "decoded init_t longer than its input");
  }
  return 0;
}
