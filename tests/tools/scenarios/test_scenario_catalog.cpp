// The scenario list: unique names covering groups a–g, the flags each group promises, quick
// recordings a quarter as long, selection by name or letter, and one mount convention from the
// simulator's --mount to the localizer's camera.T_body_cam.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "raymcl/service/localizer_config.hpp"
#include "scenario_catalog.hpp"
#include "scenario_config.hpp"
#include "sim_options.hpp"

using namespace raymcl;
using namespace raymcl::scenarios;

namespace {

bool has(const ScenarioSpec& s, const std::string& flag, const std::string& value = "") {
  const auto it = std::find(s.sim_args.begin(), s.sim_args.end(), flag);
  return it != s.sim_args.end() &&
         (value.empty() || (it + 1 != s.sim_args.end() && *(it + 1) == value));
}

std::string value_of(const ScenarioSpec& s, const std::string& flag) {
  const auto it = std::find(s.sim_args.begin(), s.sim_args.end(), flag);
  return it == s.sim_args.end() || it + 1 == s.sim_args.end() ? "" : *(it + 1);
}

}  // namespace

TEST(ScenarioCatalog, CoversTheGroupsWithTheirFlags) {
  CatalogOptions options;
  options.boxes = "office_boxes.yaml";
  options.fuse_available = true;
  const auto all = scenario_catalog(options);
  std::set<std::string> names;
  std::set<char> groups;
  for (const ScenarioSpec& s : all) {
    EXPECT_TRUE(names.insert(s.name).second) << "duplicate " << s.name;
    groups.insert(s.group);
    EXPECT_TRUE(has(s, "--rate", "30")) << s.name;
    EXPECT_FALSE(value_of(s, "--frames").empty()) << s.name;
    EXPECT_FALSE(s.summary.empty());
    switch (s.group) {
      case 'a':
        EXPECT_TRUE(has(s, "--clutter") && has(s, "--furniture") &&
                    has(s, "--move-furniture", "office_boxes.yaml"));
        EXPECT_TRUE(has(s, "--vo-drift"));
        break;
      case 'b':
        EXPECT_TRUE(has(s, "--platform", "robot") && has(s, "--mount", "0,0,0.6,-110,5,-90"))
            << s.name;
        ASSERT_TRUE(s.mount.has_value()) << s.name;
        break;
      case 'c':
        EXPECT_TRUE(has(s, "--kidnap") && has(s, "--kidnap-distance", "10"));
        break;
      case 'd':
        EXPECT_TRUE(has(s, "--no-vo"));
        break;
      case 'e':
        EXPECT_TRUE(has(s, "--vo-dropout-burst") && has(s, "--vo-dropout-status", "missing"));
        break;
      case 'f':
        EXPECT_TRUE(s.fused_map);
        break;
      case 'g':
        EXPECT_EQ(s.init, InitKind::kGlobal);
        EXPECT_TRUE(s.init_height.empty());
        break;
      default:
        ADD_FAILURE() << "group " << s.group;
    }
  }
  EXPECT_EQ(groups, (std::set<char>{'a', 'b', 'c', 'd', 'e', 'f', 'g'}));
  EXPECT_EQ(
      std::count_if(all.begin(), all.end(), [](const ScenarioSpec& s) { return s.group == 'c'; }),
      3);
  // Without fuse or a box list those parts drop out.
  const auto plain = scenario_catalog(CatalogOptions{});
  EXPECT_TRUE(
      std::none_of(plain.begin(), plain.end(), [](const ScenarioSpec& s) { return s.fused_map; }));
  EXPECT_FALSE(has(plain.front(), "--move-furniture"));
}

TEST(ScenarioCatalog, QuickIsAQuarterAndSelectionKeepsTableOrder) {
  CatalogOptions quick;
  quick.duration_scale = 0.25;
  const auto full = scenario_catalog(CatalogOptions{}), short_ones = scenario_catalog(quick);
  ASSERT_EQ(full.size(), short_ones.size());
  for (std::size_t i = 0; i < full.size(); ++i)
    EXPECT_NEAR(std::stod(value_of(short_ones[i], "--frames")),
                0.25 * std::stod(value_of(full[i], "--frames")), 1.0);
  const auto chosen = select_scenarios(full, "no-vo,c,handheld30-world");
  ASSERT_EQ(chosen.size(), 5u);
  EXPECT_EQ(chosen.front().name, "handheld30-world");
  EXPECT_EQ(chosen.back().name, "no-vo");
  EXPECT_EQ(select_scenarios(full, "").size(), full.size());
  EXPECT_THROW(select_scenarios(full, "no-such"), std::invalid_argument);
}

TEST(ScenarioCatalog, TheRobotsMountMeansTheSameToSimulatorAndLocalizer) {
  const auto all = scenario_catalog(CatalogOptions{});
  const auto robot = std::find_if(all.begin(), all.end(),
                                  [](const ScenarioSpec& s) { return s.name == "robot-tilted"; });
  ASSERT_NE(robot, all.end());
  std::vector<std::string> args{"raymcl-sim", "--map", "office.ply"};
  args.insert(args.end(), robot->sim_args.begin(), robot->sim_args.end());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::string help;
  const auto sim = sim::parse_sim_options(static_cast<int>(argv.size()), argv.data(), help);
  ASSERT_TRUE(sim.has_value());
  const std::string config = (std::filesystem::temp_directory_path() /
                              ("raymcl_scenario_mount_" + std::to_string(::getpid()) + ".yaml"))
                                 .string();
  write_config_with_mount("", *robot->mount, config);
  const service::LocalizerConfig localizer = service::load_localizer_config(config);
  std::filesystem::remove(config);
  EXPECT_LT(
      (sim->platform.T_body_cam.matrix() - localizer.T_body_cam.matrix()).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_NEAR(sim->platform.T_body_cam.translation().z(), 0.6, 1e-12);
}
