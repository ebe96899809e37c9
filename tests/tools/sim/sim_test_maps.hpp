#pragma once
/// \file sim_test_maps.hpp
/// The bundled maps for the simulator's unit tests, loaded once per test program.
#include <memory>
#include <string>

#include "raymcl/map.hpp"
#include "raymcl/mesh_io.hpp"

namespace raymcl::sim::test {

inline std::string bundled(const std::string& relative) {
  return std::string(RAYMCL_SOURCE_DIR) + "/maps/" + relative;
}

/// maps/room/room.ply: a 6 × 5 m furnished living room.
inline const Map& room_map() {
  static const auto map = std::make_unique<Map>(load_mesh(bundled("room/room.ply")));
  return *map;
}

/// maps/office/office.ply: a 40 × 30 m office floor with 75 furniture boxes.
inline const Map& office_map() {
  static const auto map = std::make_unique<Map>(load_mesh(bundled("office/office.ply")));
  return *map;
}

}  // namespace raymcl::sim::test
