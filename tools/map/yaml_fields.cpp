#include "yaml_fields.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace raymcl::map_tool {

YAML::Node load_yaml_mapping(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": expected a YAML mapping of keys");
  return root;
}

YamlFields::YamlFields(std::string path, YAML::Node node, std::string where)
    : path_(std::move(path)), node_(std::move(node)), where_(std::move(where)) {}

std::string YamlFields::name(const std::string& key) const {
  return where_.empty() ? key : where_ + "." + key;
}

void YamlFields::fail(const std::string& key, const std::string& what) const {
  throw std::runtime_error(path_ + ": key '" + name(key) + "': " + what);
}

bool YamlFields::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlFields::get(const std::string& key) const {
  if (!has(key)) throw std::runtime_error(path_ + ": missing key '" + name(key) + "'");
  return node_[key];
}

std::string YamlFields::required_string(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string");
  return n.Scalar();
}

std::string YamlFields::optional_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? required_string(key) : fallback;
}

double YamlFields::to_number(const YAML::Node& n, const std::string& key) const {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    fail(key, "expected a number" + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : std::string()));
  return v;
}

double YamlFields::required_number(const std::string& key) const {
  return to_number(get(key), key);
}

double YamlFields::optional_number(const std::string& key, double fallback) const {
  return has(key) ? required_number(key) : fallback;
}

std::vector<double> YamlFields::required_numbers(const std::string& key, std::size_t count) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence() || n.size() != count)
    fail(key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(to_number(n[i], key));
  return out;
}

bool YamlFields::optional_flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  int i = 0;
  bool b = false;
  if (n.IsScalar() && YAML::convert<int>::decode(n, i) && (i == 0 || i == 1)) return i == 1;
  if (n.IsScalar() && YAML::convert<bool>::decode(n, b)) return b;
  fail(key, "expected 0, 1, true or false" +
                (n.IsScalar() ? ", got '" + n.Scalar() + "'" : std::string()));
}

}  // namespace raymcl::map_tool
