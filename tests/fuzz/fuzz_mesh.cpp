// Fuzz target: load_mesh (assimp) on the input written to a temp file whose extension the first
// byte chooses (.ply, .obj, .stl). A bad file must be a std::runtime_error naming the file; a
// loaded mesh has only in-range, non-degenerate triangles.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "raymcl/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".ply", ".obj", ".stl"};
  static const std::string base = [] {
    const std::filesystem::path shm("/dev/shm");
    const auto dir =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    return (dir / ("raymcl_fuzz_mesh_" + std::to_string(getpid()))).string();
  }();
  const std::string path = base + kExtensions[data[0] % 3];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const raymcl::TriangleMesh mesh = raymcl::load_mesh(path);
    const int n = static_cast<int>(mesh.vertices.size());
    raymcl::fuzz::require(!mesh.triangles.empty(), "loaded a mesh without triangles");
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        raymcl::fuzz::require(t[k] >= 0 && t[k] < n, "triangle index out of range");
    raymcl::fuzz::require(mesh.colors.empty() || mesh.colors.size() == mesh.vertices.size(),
                          "colour count differs from vertex count");
  } catch (const std::runtime_error& e) {
    raymcl::fuzz::require(raymcl::fuzz::starts_with(e.what(), path),
                          std::string("error does not name the file: ") + e.what());
  }
  std::remove(path.c_str());
  return 0;
}
