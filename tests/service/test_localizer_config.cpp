#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <fstream>

#include "raymcl/service/localizer_cli.hpp"
#include "raymcl/service/localizer_config.hpp"

using namespace raymcl;
using namespace raymcl::service;
namespace po = boost::program_options;

namespace {
std::string error_of(const std::string& yaml) {
  LocalizerConfig c;
  try {
    apply_localizer_yaml(yaml, "test.yaml", "/base", c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

po::variables_map parse(std::vector<std::string> args) {
  po::options_description options;
  add_localizer_options(options);
  std::vector<const char*> argv = {"prog"};
  for (auto& a : args) argv.push_back(a.c_str());
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), options), vm);
  return vm;
}
}  // namespace

TEST(LocalizerConfig, BundledConfigsLoadWithDocumentedDefaults) {
  for (const std::string name : {"office", "room"}) {
    const auto c =
        load_localizer_config(std::string(RAYMCL_SOURCE_DIR) + "/maps/" + name + "/raymcl.yaml");
    EXPECT_EQ(c.map_file, std::string(RAYMCL_SOURCE_DIR) + "/maps/" + name + "/" + name + ".ply");
    EXPECT_TRUE(c.T_body_cam.linear().isApprox(R_body_optical(), 1e-12)) << name;
    // The file documents the defaults: it must agree with the structs.
    const LocalizerConfig d;
    EXPECT_EQ(c.filter.likelihood.sigma2, d.filter.likelihood.sigma2);
    EXPECT_EQ(c.filter.likelihood.beta, d.filter.likelihood.beta);
    EXPECT_EQ(c.filter.resampling.kld.n_max, d.filter.resampling.kld.n_max);
    EXPECT_EQ(c.filter.global_search.rounds, d.filter.global_search.rounds);
    EXPECT_EQ(c.filter.global_search.ess_fraction, d.filter.global_search.ess_fraction);
    EXPECT_EQ(c.filter.global_search.sigma_xy, d.filter.global_search.sigma_xy);
    EXPECT_EQ(c.filter.global_search.sigma_z, d.filter.global_search.sigma_z);
    EXPECT_EQ(c.filter.global_search.sigma_yaw, d.filter.global_search.sigma_yaw);
    EXPECT_EQ(c.filter.global_search.sigma_tilt, d.filter.global_search.sigma_tilt);
    EXPECT_EQ(c.filter.global_search.shrink, d.filter.global_search.shrink);
    EXPECT_EQ(c.decimation.width, 20);
    EXPECT_EQ(c.decimation.height, 15);
    EXPECT_EQ(c.intrinsics.width, 640);
    EXPECT_NEAR(c.init.sigma[5], 5.0 * M_PI / 180.0, 1e-12);
    EXPECT_EQ(c.publish.odometry_absent_s, d.publish.odometry_absent_s);
    EXPECT_EQ(c.publish.queue_capacity, d.publish.queue_capacity);
    EXPECT_EQ(c.budget.enabled, d.budget.enabled);
    EXPECT_EQ(c.budget.margin, d.budget.margin);
    EXPECT_EQ(c.budget.window, d.budget.window);
    EXPECT_EQ(c.budget.rise, d.budget.rise);
    EXPECT_EQ(c.budget.probe_particles, d.budget.probe_particles);
    EXPECT_EQ(c.budget.assumed_rate_hz, d.budget.assumed_rate_hz);
    EXPECT_EQ(c.filter.scoring.particle_packets, d.filter.scoring.particle_packets);
    EXPECT_EQ(c.filter.monitor.fit_sigma2, d.filter.monitor.fit_sigma2) << name;
    const MotionNoiseParams &motion = c.filter.motion, &default_motion = d.filter.motion;
    EXPECT_EQ(motion.accel_trans, default_motion.accel_trans) << name;
    EXPECT_EQ(motion.accel_rot, default_motion.accel_rot) << name;
    EXPECT_EQ(motion.accel_trans_no_odometry, default_motion.accel_trans_no_odometry) << name;
    EXPECT_EQ(motion.accel_rot_no_odometry, default_motion.accel_rot_no_odometry) << name;
    EXPECT_EQ(motion.odometry_memory, default_motion.odometry_memory) << name;
  }
}

TEST(LocalizerConfig, ParticlePacketsKeys) {
  LocalizerConfig c;
  EXPECT_EQ(c.filter.scoring.particle_packets, ParticlePackets::kOff);
  apply_localizer_yaml(
      "filter:\n  particle_packets: auto\n  particle_packets_max_spread_ratio: 0.5\n", "t.yaml",
      "/base", c);
  EXPECT_EQ(c.filter.scoring.particle_packets, ParticlePackets::kAuto);
  EXPECT_EQ(c.filter.scoring.auto_max_spread_ratio, 0.5);
  apply_localizer_yaml("filter:\n  particle_packets: on\n", "t.yaml", "/base", c);
  EXPECT_EQ(c.filter.scoring.particle_packets, ParticlePackets::kOn);
  EXPECT_EQ(error_of("filter:\n  particle_packets: yes\n"),
            "test.yaml: filter.particle_packets: expected auto, on or off, got 'yes'");
  EXPECT_EQ(error_of("filter:\n  particle_packets_max_spread_ratio: -1\n"),
            "test.yaml: filter.particle_packets_max_spread_ratio: must be in [0, 1000000]");
}

TEST(LocalizerConfig, TheMonitorsFitSigmaKey) {
  LocalizerConfig c;
  EXPECT_EQ(c.filter.monitor.fit_sigma2, 0.01);
  apply_localizer_yaml("likelihood:\n  sigma2: 0.003\nrecovery:\n  fit_sigma2: 0.02\n", "t.yaml",
                       "/base", c);
  EXPECT_EQ(c.filter.likelihood.sigma2, 0.003);
  EXPECT_EQ(c.filter.monitor.fit_sigma2, 0.02);
  EXPECT_EQ(error_of("recovery:\n  fit_sigma2: 0\n"),
            "test.yaml: recovery.fit_sigma2: must be a positive number");
}

TEST(LocalizerConfig, DaemonTimingKeys) {
  LocalizerConfig c;
  apply_localizer_yaml(
      "lcm:\n  odometry_absent_s: 2.5\n  queue_capacity: 60\nbudget:\n  enabled: false\n"
      "  margin: 0.5\n  window: 8\n  rise: 0.5\n  probe_particles: 0\n  assumed_rate_hz: 15\n",
      "t.yaml", "/base", c);
  EXPECT_EQ(c.publish.odometry_absent_s, 2.5);
  EXPECT_EQ(c.publish.queue_capacity, 60);
  EXPECT_FALSE(c.budget.enabled);
  EXPECT_EQ(c.budget.margin, 0.5);
  EXPECT_EQ(c.budget.window, 8);
  EXPECT_EQ(c.budget.rise, 0.5);
  EXPECT_EQ(c.budget.probe_particles, 0);
  EXPECT_EQ(c.budget.assumed_rate_hz, 15.0);
  EXPECT_EQ(error_of("budget:\n  probe_particles: -1\n"),
            "test.yaml: budget.probe_particles: must be in [0, 10000]");
  EXPECT_NE(error_of("budget:\n  assumed_rate_hz: 0\n").find("budget.assumed_rate_hz"),
            std::string::npos);
  EXPECT_EQ(error_of("lcm:\n  queue_capacity: 0\n"),
            "test.yaml: lcm.queue_capacity: must be in [1, 100000]");
  EXPECT_EQ(error_of("lcm:\n  odometry_wait_s: -1\n"),
            "test.yaml: lcm.odometry_wait_s: must be in [0, 10]");
  EXPECT_NE(error_of("lcm:\n  odometry_absent_s: 0\n").find("lcm.odometry_absent_s"),
            std::string::npos);
  EXPECT_NE(error_of("budget:\n  margin: 0\n").find("budget.margin"), std::string::npos);
  EXPECT_EQ(error_of("budget:\n  marginn: 0.5\n"), "test.yaml: budget.marginn: unknown key");
}

TEST(LocalizerConfig, StateFileKeys) {
  const LocalizerConfig d;
  EXPECT_EQ(d.state.file, "");  // No state file unless one is configured.
  EXPECT_EQ(d.state.save_rate_hz, 1.0);
  EXPECT_EQ(d.state.max_age_s, 30.0);
  LocalizerConfig c;
  apply_localizer_yaml("state:\n  file: run/raymcl.state\n  save_rate_hz: 4\n  max_age_s: 5.5\n",
                       "t.yaml", "/base", c);
  EXPECT_EQ(c.state.file, "/base/run/raymcl.state");  // Relative to the config file.
  EXPECT_EQ(c.state.save_rate_hz, 4.0);
  EXPECT_EQ(c.state.max_age_s, 5.5);
  EXPECT_EQ(error_of("state:\n  save_rate_hz: 0\n"),
            "test.yaml: state.save_rate_hz: must be a positive number");
  EXPECT_EQ(error_of("state:\n  save_rate_hz: 2000\n"),
            "test.yaml: state.save_rate_hz: at most 1000");
  EXPECT_EQ(error_of("state:\n  max_age_s: -1\n"),
            "test.yaml: state.max_age_s: must be a positive number");
  EXPECT_EQ(error_of("state:\n  path: x\n"), "test.yaml: state.path: unknown key");
}

TEST(LocalizerConfig, ErrorsNameFileAndKey) {
  EXPECT_EQ(error_of("filter:\n  particlez: 10\n"), "test.yaml: filter.particlez: unknown key");
  EXPECT_EQ(error_of("filter:\n  particles: many\n"),
            "test.yaml: filter.particles: bad value 'many'");
  EXPECT_EQ(error_of("filter:\n  particles: -3\n"),
            "test.yaml: filter.particles: must be a positive integer");
  EXPECT_EQ(error_of("filter:\n  global_particles: 2000000\n"),
            "test.yaml: filter.global_particles: at most 1000000");
  EXPECT_EQ(error_of("kld:\n  n_max: 1000001\n"), "test.yaml: kld.n_max: at most 1000000");
  EXPECT_EQ(error_of("likelihood:\n  window: 4\n"), "test.yaml: likelihood.window: must be odd");
  EXPECT_EQ(error_of("global_search:\n  rounds: 101\n"),
            "test.yaml: global_search.rounds: must be in [0, 100]");
  EXPECT_EQ(error_of("global_search:\n  ess_fraction: 0\n"),
            "test.yaml: global_search.ess_fraction: must be in (0, 1]");
  EXPECT_EQ(error_of("global_search:\n  sigma_yaw: -1\n"),
            "test.yaml: global_search.sigma_yaw: must be in [0, 100]");
  EXPECT_EQ(error_of("global_search:\n  shrink: 2\n"),
            "test.yaml: global_search.shrink: must be in [0, 1]");
  EXPECT_EQ(error_of("global_search:\n  roundz: 2\n"),
            "test.yaml: global_search.roundz: unknown key");
  EXPECT_EQ(error_of("init:\n  mode: lost\n"),
            "test.yaml: init.mode: expected none, pose or global, got 'lost'");
  EXPECT_EQ(error_of("camera:\n  intrinsics: [1, 2]\n"),
            "test.yaml: camera.intrinsics: expected 6 numbers");
  EXPECT_NE(error_of("filter: [1, 2\n").find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(error_of(""), "");
}

TEST(LocalizerConfig, MissingFileIsNamed) {
  try {
    load_localizer_config("/nonexistent/raymcl.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/raymcl.yaml: cannot open config file");
  }
}

TEST(LocalizerConfig, RelativePathsResolveAgainstTheFile) {
  LocalizerConfig c;
  apply_localizer_yaml("map:\n  file: a/b.ply\ninit:\n  tum: gt.txt\n", "x", "/base", c);
  EXPECT_EQ(c.map_file, "/base/a/b.ply");
  EXPECT_EQ(c.init.tum_file, "/base/gt.txt");
}

TEST(LocalizerCli, FlagsOverrideTheConfig) {
  const auto vm =
      parse({"--config", std::string(RAYMCL_SOURCE_DIR) + "/maps/room/raymcl.yaml", "--particles",
             "321", "--seed", "9", "--init-pose", "1,2,1.5,1,0,0,0", "--init-sigma",
             "0.1,0.2,0.3,1,2,3", "--intrinsics", "320,240,262.5,262.5,159.5,119.5"});
  const auto c = localizer_config_from(vm);
  EXPECT_EQ(c.filter.initial_particles, 321);
  EXPECT_EQ(c.filter.seed, 9u);
  EXPECT_EQ(c.init.mode, InitMode::kPose);
  EXPECT_NEAR(c.init.T_map_cam.translation().y(), 2.0, 1e-12);
  EXPECT_NEAR(c.init.sigma[1], 0.2, 1e-12);
  EXPECT_NEAR(c.init.sigma[4], 2.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(c.intrinsics.width, 320);
  EXPECT_NE(c.map_file.find("room.ply"), std::string::npos);
}

TEST(LocalizerCli, BadFlagsAreOneLineErrors) {
  EXPECT_THROW(localizer_config_from(parse({"--init-pose", "1,2,3"})), std::invalid_argument);
  EXPECT_THROW(localizer_config_from(parse({"--init-sigma", "a,b,c,d,e,f"})),
               std::invalid_argument);
  EXPECT_THROW(localizer_config_from(parse({"--init-height", "2,1"})), std::invalid_argument);
  EXPECT_THROW(localizer_config_from(parse({"--init-global", "--init-pose", "0,0,0,1,0,0,0"})),
               std::invalid_argument);
  try {
    localizer_config_from(parse({"--init-height", "1,x"}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--init-height: 'x' is not a number");
  }
  try {
    localizer_config_from(parse({"--particles", "5000000"}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--particles: must be in [1, 1000000]");
  }
  const auto c = localizer_config_from(parse({"--init-global", "--init-height", "1.2,1.6"}));
  EXPECT_EQ(c.init.mode, InitMode::kGlobal);
  EXPECT_EQ(c.init.height_min, 1.2);
  EXPECT_EQ(c.init.height_max, 1.6);
}

TEST(LocalizerConfig, OdometryInputsList) {
  LocalizerConfig c;
  apply_localizer_yaml(R"(
odometry:
  - {channel: POSE_BODY, type: pose, trans_per_metre: 0.1, max_speed: 2.5}
  - channel: KINECT_REL_ODOMETRY
)",
                       "test.yaml", "/base", c);
  ASSERT_EQ(c.odometry_inputs.size(), 2u);
  EXPECT_EQ(c.odometry_inputs[0].channel, "POSE_BODY");
  EXPECT_EQ(c.odometry_inputs[0].type, OdometryType::kPose);
  EXPECT_EQ(c.odometry_inputs[0].pose.noise.trans_per_metre, 0.1);
  EXPECT_EQ(c.odometry_inputs[0].pose.noise.rot_per_metre, PoseOdometryNoise{}.rot_per_metre);
  EXPECT_EQ(c.odometry_inputs[0].pose.max_speed, 2.5);
  EXPECT_EQ(c.odometry_inputs[1].type, OdometryType::kAuto);
  // Without a list: VO on lcm.channels.odometry, as before.
  const auto legacy = effective_odometry_inputs({}, "VO_CHANNEL");
  ASSERT_EQ(legacy.size(), 1u);
  EXPECT_EQ(legacy[0].channel, "VO_CHANNEL");
  EXPECT_EQ(legacy[0].type, OdometryType::kFovis);

  EXPECT_EQ(error_of("odometry: {channel: X}"), "test.yaml: odometry: expected a list");
  EXPECT_EQ(error_of("odometry: [{type: pose}]"),
            "test.yaml: odometry[0].channel: required (an LCM channel name)");
  EXPECT_EQ(error_of("odometry: [{channel: X, type: wheel}]"),
            "test.yaml: odometry[0].type: expected auto, fovis or pose, got 'wheel'");
  EXPECT_EQ(error_of("odometry: [{channel: X, slip: 1}]"),
            "test.yaml: odometry[0].slip: unknown key");
  EXPECT_EQ(error_of("odometry: [{channel: X}, {channel: X}]"),
            "test.yaml: odometry[1].channel: 'X' twice");
  EXPECT_EQ(error_of("odometry: [{channel: X, max_speed: -1}]"),
            "test.yaml: odometry[0].max_speed: must be in (0, 10000]");
  EXPECT_EQ(error_of("odometry: [{channel: X, trans_per_metre: .nan}]"),
            "test.yaml: odometry[0].trans_per_metre: must be in [0, 1000]");
  EXPECT_EQ(error_of("odometry: [3]"), "test.yaml: odometry[0]: expected a mapping");
}

TEST(LocalizerCli, OdometryChannelFlagsGiveTheListInOrder) {
  const std::string dir = ::testing::TempDir();
  const std::string file = dir + "/odometry.yaml";
  std::ofstream(file) << "odometry:\n  - {channel: ODOMETRY, type: pose, max_speed: 1.5}\n";
  const auto c =
      localizer_config_from(parse({"--config", file, "--odometry-channel", "KINECT_REL_ODOMETRY",
                                   "--odometry-channel", "ODOMETRY"}));
  ASSERT_EQ(c.odometry_inputs.size(), 2u);
  EXPECT_EQ(c.odometry_inputs[0].channel, "KINECT_REL_ODOMETRY");
  EXPECT_EQ(c.odometry_inputs[0].type, OdometryType::kAuto);
  // A channel the file lists keeps its settings there.
  EXPECT_EQ(c.odometry_inputs[1].channel, "ODOMETRY");
  EXPECT_EQ(c.odometry_inputs[1].type, OdometryType::kPose);
  EXPECT_EQ(c.odometry_inputs[1].pose.max_speed, 1.5);
  try {
    localizer_config_from(parse({"--odometry-channel", "A", "--odometry-channel", "A"}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--odometry-channel: 'A' given twice");
  }
}
