#pragma once
/// \file world_builder.hpp
/// The world raymcl-sim renders when it is not the map (issue 14: realistic test worlds): the
/// map's mesh with some of its furniture boxes displaced or removed, plus people and furniture
/// the map does not have, at seeded random places of the free space, each standing on the floor
/// and kept at least a clearance away from the walk so that the walk stays possible. The
/// localizer is still given the unmodified map.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "raymcl/map.hpp"
#include "raymcl/triangle_mesh.hpp"
#include "world_object.hpp"

namespace raymcl::sim {

/// Uniform ranges of an object's width, depth and height (m).
struct SizeRange {
  Eigen::Vector3d min = Eigen::Vector3d::Ones();  ///< Smallest width, depth, height (m).
  Eigen::Vector3d max = Eigen::Vector3d::Ones();  ///< Largest (m).
};

struct WorldOptions {
  int clutter = 0;    ///< --clutter N: people, person-sized prisms (0).
  int furniture = 0;  ///< --furniture N: tables, cabinets and shelves, one kind in three each (0).
  double min_path_distance_m = 0.6;  ///< --obstacle-clearance MIN[,MAX]: every added or moved
                                     ///< object's footprint stays at least MIN from the walk
                                     ///< (m; 0.6, and never less than --margin) ...
  double max_path_distance_m = 0.0;  ///< ... and its centre within MAX of it, where the camera
                                     ///< sees it (m; 0 = anywhere in the free space).
  SizeRange person{{0.40, 0.25, 1.55}, {0.55, 0.35, 1.90}};   ///< Shoulder width, chest depth,
                                                              ///< height of a person (m).
  SizeRange table{{0.80, 0.60, 0.70}, {1.80, 1.00, 0.78}};    ///< Tables (m).
  SizeRange cabinet{{0.40, 0.40, 0.80}, {1.20, 0.60, 2.00}};  ///< Cabinets (m).
  SizeRange shelf{{0.80, 0.30, 1.20}, {2.00, 0.45, 2.20}};    ///< Shelves (m).
  std::string move_furniture_path;  ///< --move-furniture LIST.yaml: the box list the map was
                                    ///< extruded with ("" = leave the furniture alone).
  int move_count = 3;               ///< --move-count N: boxes of the list displaced (3).
  int remove_count = 2;             ///< --remove-count N: boxes of the list removed (2).
  double move_min_m = 0.3;  ///< --move-distance D1,D2: a displaced box moves D1..D2 (0.3,1.5 m)
  double move_max_m = 1.5;  ///< ... horizontally, in a random direction ...
  double move_turn_max_rad = 15.0 * M_PI / 180.0;  ///< ... and turns by up to this (15°).
  int attempts = 200;      ///< Places tried per object before it is given up (200).
  std::uint64_t seed = 1;  ///< Keys the world's random streams (--seed).
};

/// True when anything is to be changed.
bool changes_world(const WorldOptions& options);

struct World {
  TriangleMesh mesh;                 ///< What is rendered.
  std::vector<WorldObject> added;    ///< People, furniture and displaced boxes, as placed.
  std::vector<std::string> removed;  ///< Names of the boxes taken out.
  std::vector<std::string> kept;     ///< Boxes to be displaced that found no place (left as
                                     ///< they were).
  int clutter_requested = 0;         ///< --clutter.
  int furniture_requested = 0;       ///< --furniture.
};

/// Builds the world around `map` for a walk through `path_pieces` (polylines of camera and body
/// positions, map x, y; one per stretch between kidnaps). Throws std::runtime_error naming the
/// box list when it is unreadable or does not fit the map; objects that find no valid place
/// within options.attempts are left out (World::added says what was placed).
World build_world(const Map& map, const std::vector<std::vector<Eigen::Vector2d>>& path_pieces,
                  const WorldOptions& options);

}  // namespace raymcl::sim
