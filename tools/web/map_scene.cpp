#include "map_scene.hpp"

#include <cmath>

#include "map_slice.hpp"
#include "raymcl/mesh_io.hpp"
#include "view_messages.hpp"

namespace raymcl::web {

MapScene::MapScene(const service::LocalizerConfig& config, bool free_space)
    : map_(std::make_unique<Map>(load_mesh(config.map_file, config.mesh))),
      camera_height_(0.5 * (config.init.height_min + config.init.height_max)) {
  const auto slash = config.map_file.find_last_of('/');
  name_ = slash == std::string::npos ? config.map_file : config.map_file.substr(slash + 1);
  if (free_space) {
    free_space_ = std::make_unique<FreeSpace>(*map_, service::localizer_free_space_options(config));
    free_space_message_ =
        make_message(Stream::kControl, free_space_binary(*free_space_), /*binary=*/true);
  }
}

OutMessagePtr MapScene::slice_message(double height) {
  if (!slice_message_ || height != slice_height_) {
    slice_height_ = height;
    slice_message_ = make_message(
        Stream::kControl, map_binary(tools::slice_mesh(map_->mesh(), height), height), true);
  }
  return slice_message_;
}

double MapScene::default_camera_z(double x, double y) const {
  const double floor = free_space_ ? free_space_->floor_at(x, y) : NAN;
  return (std::isfinite(floor) ? floor : map_->bounds().min().z()) + camera_height_;
}

double MapScene::default_camera_z() const { return map_->bounds().min().z() + camera_height_; }

}  // namespace raymcl::web
