#pragma once
/// \file box_list_io.hpp
/// Furniture for `raymcl-map extrude --boxes`: a YAML list of axis-aligned boxes in the map frame
/// (metres, Z up). Each entry gives either its corners or its centre and size:
///
///     boxes:
///       - {name: desk_1, min: [1.0, 2.0, 0.0], max: [2.6, 2.8, 0.75]}
///       - {name: pillar, center: [5.0, 3.0, 1.25], size: [0.4, 0.4, 2.5]}
///
/// `name` is optional and only used in error messages. Errors are std::runtime_error naming the
/// file and entry ("office_boxes.yaml: key 'boxes[3].max': expected a list of 3 numbers").
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace raymcl::map_tool {

struct NamedBox {
  std::string name;         ///< From the file, or "boxes[i]" when absent.
  Eigen::AlignedBox3f box;  ///< min < max on every axis.
};

std::vector<NamedBox> read_box_list(const std::string& path);

}  // namespace raymcl::map_tool
