#include "test_support.hpp"

#include <unistd.h>

#include <filesystem>
#include <string>

#include "raymcl/mesh_builder.hpp"

namespace raymcl::test {

TriangleMesh box_room(double sx, double sy, double sz) {
  return make_box_room(Eigen::AlignedBox3f(
      Eigen::Vector3f::Zero(),
      Eigen::Vector3f(static_cast<float>(sx), static_cast<float>(sy), static_cast<float>(sz))));
}

std::string shared_data_dir() {
#ifdef RAYMCL_SHARED_DATA_DIR
  if (std::filesystem::is_directory(RAYMCL_SHARED_DATA_DIR)) return RAYMCL_SHARED_DATA_DIR;
#endif
  return {};
}

std::string shared_data_file(const std::string& name) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) return {};
  const std::string path = dir + "/" + name;
  return std::filesystem::exists(path) ? path : std::string();
}

std::string temp_dir(const std::string& name) {
  // The pid keeps concurrent runs of the same test (two build trees) apart.
  auto dir = std::filesystem::temp_directory_path() /
             ("raymcl_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace raymcl::test
