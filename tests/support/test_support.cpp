#include "test_support.hpp"

#include <filesystem>

namespace raymcl::test {

TriangleMesh box_room(double sx, double sy, double sz) {
  TriangleMesh mesh;
  const float x = static_cast<float>(sx), y = static_cast<float>(sy), z = static_cast<float>(sz);
  mesh.vertices = {{0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0},
                   {0, 0, z}, {x, 0, z}, {x, y, z}, {0, y, z}};
  // Faces wound to point into the room.
  mesh.triangles = {{0, 1, 2}, {0, 2, 3},   // floor (normal +z)
                    {4, 6, 5}, {4, 7, 6},   // ceiling (normal -z)
                    {0, 4, 5}, {0, 5, 1},   // y = 0 wall (normal +y)
                    {3, 2, 6}, {3, 6, 7},   // y = sy wall (normal -y)
                    {0, 3, 7}, {0, 7, 4},   // x = 0 wall (normal +x)
                    {1, 5, 6}, {1, 6, 2}};  // x = sx wall (normal -x)
  return mesh;
}

std::string shared_data_dir() {
#ifdef RAYMCL_SHARED_DATA_DIR
  if (std::filesystem::is_directory(RAYMCL_SHARED_DATA_DIR)) return RAYMCL_SHARED_DATA_DIR;
#endif
  return {};
}

std::string temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("raymcl_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace raymcl::test
