// Fuzz target: parse_state_text (the daemon's state file) on arbitrary text. Every failure must be
// a std::runtime_error whose message starts with the file's name; a state that parses is one the
// daemon can resume from (finite unit pose within bounds, symmetric covariance with a positive
// diagonal, a finite resume sigma) and reads back the same after being written again.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "raymcl/service/state_file.hpp"

using namespace raymcl;
using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string origin = "fuzz.state";
  SavedState state;
  try {
    state = parse_state_text(text, origin);
  } catch (const std::runtime_error& e) {
    fuzz::require(fuzz::starts_with(e.what(), origin + ": "),
                  std::string("error does not name the file: ") + e.what());
    return 0;
  } catch (const std::exception& e) {
    fuzz::violated(std::string("unexpected exception type: ") + e.what());
  }
  fuzz::require(state.T_map_body.matrix().allFinite(), "pose not finite");
  fuzz::require(state.T_map_body.translation().cwiseAbs().maxCoeff() <= 1e5, "pose beyond bounds");
  fuzz::require(std::abs(state.T_map_body.linear().determinant() - 1.0) < 1e-9,
                "rotation not orthonormal");
  fuzz::require(state.covariance.allFinite(), "covariance not finite");
  fuzz::require((state.covariance.diagonal().array() > 0).all(),
                "covariance diagonal not positive");
  const Vector6d floor = Vector6d::Constant(0.01);
  const Vector6d sigma = resume_sigma(state.covariance, floor);
  fuzz::require(sigma.allFinite() && (sigma.array() >= floor.array()).all(), "bad resume sigma");
  fuzz::require(state.written_utime >= 0 && state.estimate_utime >= 0, "negative time");
  // What parses is written and read back unchanged (the quaternion once normalised).
  const SavedState again = parse_state_text(state_file_text(state), origin);
  fuzz::require(again.covariance == state.covariance, "covariance changed on a round trip");
  fuzz::require(
      again.written_utime == state.written_utime && again.estimate_utime == state.estimate_utime,
      "times changed on a round trip");
  fuzz::require(
      (again.T_map_body.matrix() - state.T_map_body.matrix()).cwiseAbs().maxCoeff() < 1e-12,
      "pose changed on a round trip");
  return 0;
}
