#pragma once
/// \file scenario_catalog.hpp
/// The named test worlds of issue 14 (realistic simulation: the world is not the map, 30 Hz
/// hand-held motion, tilted robot mounts, kidnaps, no VO, VO dropout bursts, a fused map, cold
/// starts), as raymcl-sim flags and the way raymcl-replay starts on them. A fixed list: the same
/// names always mean the same recordings, so runs of the filter can be compared.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace raymcl::scenarios {

/// How the localizer starts.
enum class InitKind {
  kPose,    ///< Around the first ground-truth camera pose (--init-tum, the config's spread).
  kGlobal,  ///< Over the whole free space (--init-global).
};

struct ScenarioSpec {
  std::string name;                   ///< e.g. "kidnap-s2".
  char group = 'a';                   ///< Letter of the scenario list (tools/scenarios/README.md).
  std::string summary;                ///< One line for the table and the JSON.
  std::vector<std::string> sim_args;  ///< raymcl-sim flags besides --map and the outputs.
  InitKind init = InitKind::kPose;    ///< How the replay starts.
  std::string init_height;            ///< --init-height for a global start ("" = the config's).
  std::optional<std::array<double, 6>> mount;  ///< camera.T_body_cam {xyz, rpy_deg} for the
                                               ///< localizer (none = the config's).
  bool fused_map = false;  ///< Localize on a map fused from another recording (raymcl-map fuse).
};

struct CatalogOptions {
  double rate_hz = 30.0;        ///< --rate of every recording but the fusion source (30).
  double duration_scale = 1.0;  ///< Multiplies every duration (--quick: 0.25).
  int kidnap_seeds = 3;         ///< --kidnap-seeds: hand-held kidnap recordings (3).
  int global_seeds = 3;         ///< --global-seeds: cold-start recordings (3).
  std::string boxes;            ///< The map's furniture list for --move-furniture ("" = none).
  bool fuse_available = false;  ///< raymcl-map has `fuse`: include the fused-map scenario.
  std::string intrinsics;       ///< --intrinsics for sim and replay ("" = 640×480 Kinect).
};

/// The robot of the tilted-mount scenarios: camera 0.6 m up, pitched 20° down, rolled 5°.
inline constexpr std::array<double, 6> kTiltedMount{0.0, 0.0, 0.6, -110.0, 5.0, -90.0};
/// Height range of a global start for that robot (camera 0.4–1.2 m, issue 14).
inline constexpr const char* kRobotInitHeight = "0.4,1.2";

/// Every scenario, in table order.
std::vector<ScenarioSpec> scenario_catalog(const CatalogOptions& options);

/// The recording the fused map is made from: another seed, a tour at 10 Hz, the true world.
ScenarioSpec fusion_source(const CatalogOptions& options);

/// Scenarios whose name is in `names` (comma-separated names or group letters, "" = all);
/// throws std::invalid_argument naming an unknown one.
std::vector<ScenarioSpec> select_scenarios(const std::vector<ScenarioSpec>& all,
                                           const std::string& names);

}  // namespace raymcl::scenarios
