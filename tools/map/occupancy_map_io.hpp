#pragma once
/// \file occupancy_map_io.hpp
/// Reading ROS map_server maps: the YAML description and its 8-bit PGM image (P5 binary or P2
/// ascii), classified into an OccupancyGrid with map_server's trinary semantics.
/// Every error is a std::runtime_error whose message starts with the offending file's path.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/mesh_builder.hpp"

namespace raymcl::map_tool {

/// A greyscale image as stored: row 0 is the top row of the file.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< Row-major, values scaled to 0..255 when maxval < 255.
};

/// Reads a P5 (binary) or P2 (ascii) PGM with maxval ≤ 255, header comments allowed.
GrayImage read_pgm(const std::string& path);

/// The map_server YAML fields.
struct MapYaml {
  std::string image;        ///< Image path, resolved relative to the YAML's directory.
  double resolution = 0.0;  ///< Metres per pixel (required).
  /// x, y, yaw of the lower-left pixel's outer corner (required).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  bool negate = false;            ///< Swap black and white (default 0).
  double occupied_thresh = 0.65;  ///< Occupied when p > this (default 0.65).
  double free_thresh = 0.196;     ///< Free when p < this (default 0.196).
};

/// Parses a map_server YAML. Required keys: image, resolution, origin; optional: negate,
/// occupied_thresh, free_thresh, mode (only "trinary" and "scale", which classify alike).
MapYaml read_map_yaml(const std::string& path);

/// Classifies pixels: p = (255 − v)/255 (or v/255 with negate); occupied if p > occupied_thresh,
/// free if p < free_thresh, else unknown. Flips rows so grid row 0 is the image's bottom row.
OccupancyGrid to_occupancy_grid(const GrayImage& image, const MapYaml& yaml);

/// read_map_yaml + read_pgm + to_occupancy_grid.
OccupancyGrid load_occupancy_map(const std::string& yaml_path);

}  // namespace raymcl::map_tool
