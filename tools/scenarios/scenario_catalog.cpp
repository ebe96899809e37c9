#include "scenario_catalog.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "text_format.hpp"

namespace raymcl::scenarios {

namespace {

using tools::format;

/// Flags every recording shares: rate, frames for `seconds`, seed, no colour (the VO is
/// simulated, so colour only costs time and disk).
std::vector<std::string> base(const CatalogOptions& o, double seconds, int seed) {
  std::vector<std::string> args{
      "--rate",
      format("%g", o.rate_hz),
      "--frames",
      format("%d", static_cast<int>(std::lround(seconds * o.duration_scale * o.rate_hz))),
      "--seed",
      format("%d", seed),
      "--no-rgb"};
  if (!o.intrinsics.empty()) args.insert(args.end(), {"--intrinsics", o.intrinsics});
  return args;
}

/// A count for a recording `scale` times the usual length (at least one).
std::string scaled(int count, double scale) {
  return format("%d", std::max(1, static_cast<int>(std::lround(count * scale))));
}

void add(std::vector<std::string>& args, std::initializer_list<std::string> more) {
  args.insert(args.end(), more);
}

/// A VO like a real one: noisier than the default, with a slow bias and a few dropouts.
const std::initializer_list<std::string> kRealisticVo{
    "--vo-noise-trans", "0.02",     "--vo-noise-rot", "0.8",
    "--vo-drift",       "0.01,0.5", "--vo-dropout",   "0.02"};

std::string mount_flag(const std::array<double, 6>& m) {
  return format("%g,%g,%g,%g,%g,%g", m[0], m[1], m[2], m[3], m[4], m[5]);
}

/// Kidnap times: a third and two thirds through a recording of `seconds`.
std::string kidnap_times(const CatalogOptions& o, double seconds) {
  const double s = seconds * o.duration_scale;
  return format("%g,%g", std::round(s / 3.0 * 10) / 10, std::round(2.0 * s / 3.0 * 10) / 10);
}

}  // namespace

std::vector<ScenarioSpec> scenario_catalog(const CatalogOptions& o) {
  std::vector<ScenarioSpec> all;
  // `scenario` returns a reference into `all`: used at once, before the next call.
  // One recording of `seconds` with `seed` and these flags after the shared ones.
  const auto scenario = [&](std::string name, char group, std::string summary, double seconds,
                            int seed, std::initializer_list<std::string> flags) -> ScenarioSpec& {
    ScenarioSpec s;
    s.name = std::move(name);
    s.group = group;
    s.summary = std::move(summary);
    s.sim_args = base(o, seconds, seed);
    add(s.sim_args, flags);
    all.push_back(std::move(s));
    return all.back();
  };
  const std::string mount = mount_flag(kTiltedMount);
  const double k = o.duration_scale;

  // About one person per 2 m of walk and one piece of furniture per 3.5 m, within 4 m of it.
  ScenarioSpec& world =
      scenario("handheld30-world", 'a',
               "hand-held 30 Hz, people and furniture the map lacks, moved furniture, realistic VO",
               45, 11, kRealisticVo);
  add(world.sim_args,
      {"--clutter", scaled(15, k), "--furniture", scaled(8, k), "--obstacle-clearance", "0.6,4"});
  if (!o.boxes.empty())
    add(world.sim_args, {"--move-furniture", o.boxes, "--move-count", scaled(6, k),
                         "--remove-count", scaled(4, k)});

  ScenarioSpec& robot =
      scenario("robot-tilted", 'b', "robot, camera 0.6 m up, 20 deg down, 5 deg roll, realistic VO",
               45, 12, {"--platform", "robot", "--mount", mount, "--speed", "0.5"});
  add(robot.sim_args, kRealisticVo);
  robot.mount = kTiltedMount;
  ScenarioSpec& robot_global = scenario(
      "robot-tilted-global", 'b', "the tilted robot from a cold start (--init-height 0.4,1.2)", 30,
      13, {"--platform", "robot", "--mount", mount, "--speed", "0.5"});
  add(robot_global.sim_args, kRealisticVo);
  robot_global.mount = kTiltedMount;
  robot_global.init = InitKind::kGlobal;
  robot_global.init_height = kRobotInitHeight;
  scenario("robot-tilted-kidnap", 'b', "the tilted robot kidnapped twice, >= 10 m, any heading", 40,
           14,
           {"--platform", "robot", "--mount", mount, "--speed", "0.5", "--kidnap",
            kidnap_times(o, 40), "--kidnap-distance", "10"})
      .mount = kTiltedMount;

  for (int seed = 1; seed <= o.kidnap_seeds; ++seed)
    scenario(format("kidnap-s%d", seed), 'c',
             "hand-held 30 Hz kidnapped twice, >= 10 m, any heading, VO blind to it", 40, 20 + seed,
             {"--kidnap", kidnap_times(o, 40), "--kidnap-distance", "10"});
  scenario("no-vo", 'd', "hand-held 30 Hz, a camera alone: no VO at all", 30, 31, {"--no-vo"});
  scenario("vo-bursts", 'e', "hand-held 30 Hz, a 2 s VO dropout in every 10 s", 45, 41,
           {"--vo-dropout-burst", "2,10", "--vo-dropout-status", "missing"});
  if (o.fuse_available)
    scenario("fused-map", 'f', "hand-held 30 Hz on a map TSDF-fused from another noisy recording",
             30, 51, {})
        .fused_map = true;
  for (int seed = 1; seed <= o.global_seeds; ++seed)
    scenario(format("global-s%d", seed), 'g',
             "hand-held 30 Hz from a cold start, the default height range", 30, 60 + seed, {})
        .init = InitKind::kGlobal;
  return all;
}

ScenarioSpec fusion_source(const CatalogOptions& o) {
  ScenarioSpec s;
  s.name = "fusion-source";
  s.group = 'f';
  s.summary = "the recording the fused map is made from";
  CatalogOptions ten = o;
  ten.rate_hz = 10.0;
  s.sim_args = base(ten, 120, 1001);
  add(s.sim_args, {"--path", "tour", "--wobble", "0.5"});
  return s;
}

std::vector<ScenarioSpec> select_scenarios(const std::vector<ScenarioSpec>& all,
                                           const std::string& names) {
  if (names.empty()) return all;
  std::vector<std::string> wanted;
  std::stringstream ss(names);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) wanted.push_back(item);
  std::vector<ScenarioSpec> chosen;
  for (const std::string& w : wanted) {
    bool found = false;
    for (const ScenarioSpec& s : all) {
      const bool match = s.name == w || (w.size() == 1 && s.group == w[0]);
      if (match && std::none_of(chosen.begin(), chosen.end(),
                                [&](const ScenarioSpec& c) { return c.name == s.name; }))
        chosen.push_back(s);
      found = found || match;
    }
    if (!found) throw std::invalid_argument("no scenario '" + w + "'");
  }
  // Table order, whatever the order asked in.
  std::vector<ScenarioSpec> ordered;
  for (const ScenarioSpec& s : all)
    if (std::any_of(chosen.begin(), chosen.end(),
                    [&](const ScenarioSpec& c) { return c.name == s.name; }))
      ordered.push_back(s);
  return ordered;
}

}  // namespace raymcl::scenarios
