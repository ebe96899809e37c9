#include "box_list_io.hpp"

#include <stdexcept>

#include "yaml_fields.hpp"

namespace raymcl::map_tool {

std::vector<NamedBox> read_box_list(const std::string& path) {
  const YAML::Node root = load_yaml_mapping(path);
  const YAML::Node list = root["boxes"];
  if (!list.IsDefined()) throw std::runtime_error(path + ": missing key 'boxes'");
  if (list.IsNull()) return {};
  if (!list.IsSequence()) throw std::runtime_error(path + ": key 'boxes': expected a list");

  std::vector<NamedBox> boxes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "boxes[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) throw std::runtime_error(path + ": " + where + ": expected a mapping");
    const YamlFields f(path, list[i], where);
    NamedBox named;
    named.name = f.optional_string("name", where);
    Eigen::Vector3d lo, hi;
    const bool corners = f.has("min") || f.has("max");
    const bool centred = f.has("center") || f.has("size");
    if (corners == centred)
      throw std::runtime_error(path + ": " + where +
                               ": give either min and max or center and size");
    if (corners) {
      const auto a = f.required_numbers("min", 3), b = f.required_numbers("max", 3);
      lo = {a[0], a[1], a[2]};
      hi = {b[0], b[1], b[2]};
      if (!(lo.array() < hi.array()).all()) f.fail("max", "must exceed min on every axis");
    } else {
      const auto c = f.required_numbers("center", 3), s = f.required_numbers("size", 3);
      const Eigen::Vector3d centre(c[0], c[1], c[2]), size(s[0], s[1], s[2]);
      if (!(size.array() > 0.0).all()) f.fail("size", "must be positive on every axis");
      lo = centre - 0.5 * size;
      hi = centre + 0.5 * size;
    }
    named.box = Eigen::AlignedBox3f(lo.cast<float>(), hi.cast<float>());
    boxes.push_back(std::move(named));
  }
  return boxes;
}

}  // namespace raymcl::map_tool
