#pragma once
/// \file map_scene.hpp
/// The building as the page draws it: the mesh (an Embree scene, also ray-cast for the simulated
/// depth), its free space (shaded, and the floor under a pose set in the page), and the mesh cut
/// at camera height, encoded once per height and shared by every client.
#include <memory>
#include <string>

#include "outbox.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/service/localizer_config.hpp"

namespace raymcl::web {

class MapScene {
 public:
  /// Loads config.map_file (std::runtime_error naming the file) and, when `free_space`, scans
  /// the free space the localizer samples from.
  MapScene(const service::LocalizerConfig& config, bool free_space);

  const Map& map() const { return *map_; }
  const std::string& name() const { return name_; }
  /// The free space (empty when not scanned).
  const FreeSpace* free_space() const { return free_space_.get(); }
  /// The free-space message (nullptr when not scanned).
  OutMessagePtr free_space_message() const { return free_space_message_; }

  /// The map message for a slice at `height` (m), cached for the last height asked for.
  OutMessagePtr slice_message(double height);
  double slice_height() const { return slice_height_; }

  /// Camera height (m) to use where nothing better is known: the floor under (x, y) if it is free
  /// space, else the map's lowest point, plus the middle of the global-init height range.
  double default_camera_z(double x, double y) const;
  /// The same at no particular place (the initial slice).
  double default_camera_z() const;

 private:
  std::unique_ptr<Map> map_;
  std::unique_ptr<FreeSpace> free_space_;
  OutMessagePtr free_space_message_;
  OutMessagePtr slice_message_;
  double slice_height_ = 0.0;
  double camera_height_ = 1.4;  ///< Above the floor, from the config's init heights.
  std::string name_;
};

}  // namespace raymcl::web
