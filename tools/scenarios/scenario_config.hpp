#pragma once
/// \file scenario_config.hpp
/// The localizer config of one scenario: the suite's config with the recording's camera mount
/// (camera.T_body_cam) when the scenario has its own, e.g. the tilted robot.
#include <array>
#include <string>

namespace raymcl::scenarios {

/// Writes `out_path`: the YAML of `base_config` ("" = an empty config) with camera.T_body_cam set
/// to {xyz, rpy_deg} of `mount` and a relative map.file made absolute (the new file lives
/// elsewhere). Throws std::runtime_error naming the file it cannot read or write.
void write_config_with_mount(const std::string& base_config, const std::array<double, 6>& mount,
                             const std::string& out_path);

}  // namespace raymcl::scenarios
