#include "scenario_config.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "text_format.hpp"

namespace raymcl::scenarios {

void write_config_with_mount(const std::string& base_config, const std::array<double, 6>& mount,
                             const std::string& out_path) {
  YAML::Node root;
  if (!base_config.empty()) {
    try {
      root = YAML::LoadFile(base_config);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(base_config + ": " + e.what());
    }
    if (root["map"] && root["map"]["file"]) {
      const std::filesystem::path file = root["map"]["file"].as<std::string>();
      if (file.is_relative())
        root["map"]["file"] = (std::filesystem::absolute(base_config).parent_path() / file)
                                  .lexically_normal()
                                  .string();
    }
  }
  // Numbers as the catalog gives them (0.6, not yaml-cpp's 0.59999999999999998).
  const auto list = [&](int from) {
    YAML::Node n;
    for (int i = from; i < from + 3; ++i) n.push_back(tools::format("%.12g", mount[i]));
    return n;
  };
  YAML::Node pose;
  pose["xyz"] = list(0);
  pose["rpy_deg"] = list(3);
  pose["xyz"].SetStyle(YAML::EmitterStyle::Flow);
  pose["rpy_deg"].SetStyle(YAML::EmitterStyle::Flow);
  root["camera"]["T_body_cam"] = pose;
  YAML::Emitter yaml;
  yaml << root;
  std::ofstream out(out_path);
  out << "# " << (base_config.empty() ? std::string("defaults") : base_config)
      << " with the scenario's camera mount (raymcl-scenarios)\n"
      << yaml.c_str() << "\n";
  if (!out) throw std::runtime_error(out_path + ": cannot write");
}

}  // namespace raymcl::scenarios
