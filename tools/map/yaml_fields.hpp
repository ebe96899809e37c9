#pragma once
/// \file yaml_fields.hpp
/// Typed access to the keys of one YAML mapping with one-line errors naming the file and key
/// ("maps/x.yaml: missing key 'resolution'"), thrown as std::runtime_error.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace raymcl::map_tool {

/// Loads a YAML file whose top level must be a mapping; syntax errors name the line.
YAML::Node load_yaml_mapping(const std::string& path);

class YamlFields {
 public:
  /// `where` prefixes key names in messages, e.g. "boxes[2]" gives "key 'boxes[2].min'".
  YamlFields(std::string path, YAML::Node node, std::string where = {});

  bool has(const std::string& key) const;
  std::string required_string(const std::string& key) const;
  std::string optional_string(const std::string& key, const std::string& fallback) const;
  double required_number(const std::string& key) const;
  double optional_number(const std::string& key, double fallback) const;
  /// A sequence of exactly `count` finite numbers.
  std::vector<double> required_numbers(const std::string& key, std::size_t count) const;
  /// 0/1 or true/false.
  bool optional_flag(const std::string& key, bool fallback) const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  YAML::Node get(const std::string& key) const;
  std::string name(const std::string& key) const;
  double to_number(const YAML::Node& node, const std::string& key) const;

  std::string path_;
  YAML::Node node_;
  std::string where_;
};

}  // namespace raymcl::map_tool
