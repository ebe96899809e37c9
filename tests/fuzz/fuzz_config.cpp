// Fuzz target: apply_localizer_yaml (yaml-cpp) on arbitrary text. Every failure must be a
// std::runtime_error or std::invalid_argument whose message starts with the file's name; a
// config that parses has the invariants the pipeline relies on.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "raymcl/service/localizer_config.hpp"

using namespace raymcl::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string origin = "fuzz.yaml";
  LocalizerConfig c;
  try {
    apply_localizer_yaml(text, origin, "/nonexistent/base", c);
  } catch (const std::runtime_error& e) {
    raymcl::fuzz::require(raymcl::fuzz::starts_with(e.what(), origin),
                          std::string("error does not name the file: ") + e.what());
    return 0;
  } catch (const std::invalid_argument& e) {
    raymcl::fuzz::require(raymcl::fuzz::starts_with(e.what(), origin),
                          std::string("error does not name the file: ") + e.what());
    return 0;
  } catch (const std::exception& e) {
    raymcl::fuzz::violated(std::string("unexpected exception type: ") + e.what());
  }
  raymcl::fuzz::require(c.intrinsics.width >= 1 && c.intrinsics.height >= 1,
                        "intrinsics size not positive");
  raymcl::fuzz::require(c.decimation.width >= 1 && c.decimation.height >= 1 &&
                            c.decimation.window >= 1 && c.decimation.window % 2 == 1,
                        "decimation not positive/odd");
  raymcl::fuzz::require(
      c.filter.likelihood.d_min > 0 && c.filter.likelihood.d_min < c.filter.likelihood.d_max,
      "d_min/d_max out of order");
  raymcl::fuzz::require(c.filter.resampling.kld.n_min >= 1 &&
                            c.filter.resampling.kld.n_min <= c.filter.resampling.kld.n_max,
                        "kld bounds out of order");
  raymcl::fuzz::require(c.init.height_min <= c.init.height_max, "init height range empty");
  raymcl::fuzz::require(c.T_body_cam.matrix().allFinite(), "T_body_cam not finite");
  return 0;
}
