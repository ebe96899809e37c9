#include "map_command_line.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;

namespace raymcl::map_tool {

bool parse_command(const std::string& command, const std::string& synopsis,
                   po::options_description& options,
                   const std::vector<std::string>& positional_names,
                   const std::vector<std::string>& args, po::variables_map& vm) {
  options.add_options()("help,h", "show this help");
  po::options_description hidden;
  po::positional_options_description positional;
  for (const auto& name : positional_names) {
    hidden.add_options()(name.c_str(), po::value<std::string>());
    positional.add(name.c_str(), 1);
  }
  po::options_description all;
  all.add(options).add(hidden);
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(command + ": " + e.what());
  }
  if (vm.count("help")) {
    std::cout << "usage: raymcl-map " << command << " " << synopsis << "\n\n" << options;
    return false;
  }
  for (const auto& name : positional_names)
    if (!vm.count(name)) throw UsageError(command + ": missing argument " + name + " (try --help)");
  return true;
}

void add_mesh_options(po::options_description& options) {
  options.add_options()("scale", po::value<double>()->default_value(1.0),
                        "multiply coordinates (e.g. 0.0254 for inches)")(
      "up-axis", po::value<std::string>()->default_value("z"), "the file's up axis: x, y or z");
}

MeshLoadOptions mesh_options(const po::variables_map& vm, const std::string& command) {
  MeshLoadOptions options;
  options.scale = vm["scale"].as<double>();
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw UsageError(command + ": --scale must be a positive number");
  try {
    options.up_axis = parse_up_axis(vm["up-axis"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(command + ": --up-axis: " + e.what());
  }
  return options;
}

std::string fixed(double v, int digits) {
  std::ostringstream ss;
  ss.setf(std::ios::fixed);
  ss.precision(digits);
  ss << v;
  return ss.str();
}

double positive(const po::variables_map& vm, const std::string& flag, const std::string& command,
                bool allow_zero) {
  const double v = vm[flag].as<double>();
  if (!std::isfinite(v) || v < 0.0 || (v == 0.0 && !allow_zero))
    throw UsageError(command + ": --" + flag + " must be a " +
                     (allow_zero ? "non-negative" : "positive") + " number");
  return v;
}

}  // namespace raymcl::map_tool
