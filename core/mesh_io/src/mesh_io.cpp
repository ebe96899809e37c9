#include "raymcl/mesh_io.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "ply_format.hpp"

namespace raymcl {

UpAxis parse_up_axis(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "x") return UpAxis::kX;
  if (lower == "y") return UpAxis::kY;
  if (lower == "z") return UpAxis::kZ;
  throw std::invalid_argument("up axis must be x, y or z, got '" + text + "'");
}

namespace {

/// Whether the file name ends in `extension` (lower case), in any case.
bool has_extension(const std::string& path, const std::string& extension) {
  if (path.size() < extension.size()) return false;
  for (std::size_t i = 0; i < extension.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - extension.size() + i])) !=
        extension[i])
      return false;
  return true;
}

/// Rotation taking the file's up axis onto map +Z; always proper (det +1) so handedness and
/// winding survive. Y-up: +90° about X, (x, y, z) → (x, −z, y). X-up: −90° about Y, → (−z, y, x).
Eigen::Matrix3f up_axis_rotation(UpAxis up) {
  Eigen::Matrix3f R;
  switch (up) {
    case UpAxis::kY:
      R << 1, 0, 0,  //
          0, 0, -1,  //
          0, 1, 0;
      break;
    case UpAxis::kX:
      R << 0, 0, -1,  //
          0, 1, 0,    //
          1, 0, 0;
      break;
    case UpAxis::kZ:
    default:
      R.setIdentity();
      break;
  }
  return R;
}

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::clamp(c, 0.f, 1.f) * 255.f + 0.5f);
}

/// Colour for a mesh without vertex colours when some other mesh of the scene has them.
Eigen::Matrix<std::uint8_t, 3, 1> material_color(const aiScene& scene, const aiMesh& mesh) {
  aiColor4D diffuse(0.7f, 0.7f, 0.7f, 1.f);
  if (mesh.mMaterialIndex < scene.mNumMaterials)
    scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
  return {to_byte(diffuse.r), to_byte(diffuse.g), to_byte(diffuse.b)};
}

struct SceneMerger {
  const aiScene& scene;
  bool with_colors;
  Eigen::Matrix4f file_to_map;  // Scale and up-axis rotation, applied after node transforms.
  TriangleMesh out;

  void visit(const aiNode& node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    Eigen::Matrix4f T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = world[r][c];
    const Eigen::Matrix4f T_map_mesh = file_to_map * T;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      if (node.mMeshes[m] < scene.mNumMeshes) add_mesh(*scene.mMeshes[node.mMeshes[m]], T_map_mesh);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], world);
  }

  void add_mesh(const aiMesh& mesh, const Eigen::Matrix4f& T_map_mesh) {
    const int offset = static_cast<int>(out.vertices.size());
    const Eigen::Matrix3f A = T_map_mesh.topLeftCorner<3, 3>();
    const Eigen::Vector3f b = T_map_mesh.topRightCorner<3, 1>();
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      out.vertices.push_back(A * Eigen::Vector3f(p.x, p.y, p.z) + b);
    }
    if (with_colors) {
      if (mesh.HasVertexColors(0)) {
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
          const aiColor4D& c = mesh.mColors[0][i];
          out.colors.push_back({to_byte(c.r), to_byte(c.g), to_byte(c.b)});
        }
      } else {
        out.colors.insert(out.colors.end(), mesh.mNumVertices, material_color(scene, mesh));
      }
    }
    // A node transform with negative determinant mirrors the mesh: swap two indices so the
    // triangles stay counter-clockwise seen from their front side.
    const bool mirrored = A.determinant() < 0.f;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // Points and lines left over after triangulation.
      Eigen::Vector3i t(static_cast<int>(face.mIndices[0]) + offset,
                        static_cast<int>(face.mIndices[1]) + offset,
                        static_cast<int>(face.mIndices[2]) + offset);
      if (mirrored) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
};

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw std::invalid_argument(path + ": mesh scale must be a positive number, got " +
                                std::to_string(options.scale));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": is a directory, not a mesh file");
  bool is_ply = false;
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    if (probe.peek() == std::ifstream::traits_type::eof())
      throw std::runtime_error(path + ": empty file");
    std::string head(64, '\0');
    probe.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(probe.gcount()));
    is_ply = detail::looks_like_ply(head) || has_extension(path, ".ply");
    if (is_ply) {
      // assimp's PLY reader trusts the file (ply_format.hpp): it sees only files that pass.
      probe.clear();
      probe.seekg(0);
      const std::string bytes((std::istreambuf_iterator<char>(probe)),
                              std::istreambuf_iterator<char>());
      if (probe.bad()) throw std::runtime_error(path + ": read failed: " + std::strerror(errno));
      const std::string problem = detail::ply_problem(bytes);
      if (!problem.empty()) throw std::runtime_error(path + ": " + problem);
    }
  }

  Assimp::Importer importer;
  if (!is_ply) {
    // assimp guesses the format of a file whose extension it does not know from its first bytes
    // and would take one with "ply" anywhere in them for PLY: take its PLY reader out, so only
    // checked files reach it. Unregistering hands the reader back to us to delete.
    if (Assimp::BaseImporter* ply_reader = importer.GetImporter("ply")) {
      importer.UnregisterLoader(ply_reader);
      delete ply_reader;
    }
  }
  // Normals, UVs etc. are not needed and would stop JoinIdenticalVertices from welding
  // (STL stores a normal per face corner).
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS |
                                  aiComponent_ANIMATIONS | aiComponent_TEXTURES |
                                  aiComponent_LIGHTS | aiComponent_CAMERAS);
  // Take coordinates as stored: the caller's up_axis says which axis is up (assimp would
  // otherwise rotate Z-up Collada files to Y-up behind our back).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // No aiProcess_JoinIdenticalVertices: it merges vertices that differ only in colour (the
  // extruded maps give each surface kind its own colour), and Embree needs no shared vertices.
  // Import raw, check the faces, then post-process: Debian's assimp is built with ai_assert
  // on, and post-processing a malformed file (e.g. a PLY face with no indices) abort()s in
  // Triangulate (found by tests/fuzz/fuzz_mesh). ValidateDataStructure and the face check turn
  // such files into an import error.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      bool ok = face.mNumIndices > 0 && face.mIndices != nullptr;
      for (unsigned k = 0; ok && k < face.mNumIndices; ++k)
        ok = face.mIndices[k] < mesh.mNumVertices;
      if (!ok)
        throw std::runtime_error(path + ": malformed face " + std::to_string(f) + " in mesh " +
                                 std::to_string(m) + " (no indices, or an index beyond its " +
                                 std::to_string(mesh.mNumVertices) + " vertices)");
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_RemoveComponent |
                                       aiProcess_SortByPType);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0)
    throw std::runtime_error(path + ": no triangle meshes in file");

  bool any_colors = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    any_colors |= scene->mMeshes[m]->HasVertexColors(0);
  // Without colours, sharing vertices saves memory (STL stores three per face).
  if (!any_colors) scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());

  Eigen::Matrix4f file_to_map = Eigen::Matrix4f::Identity();
  file_to_map.topLeftCorner<3, 3>() =
      up_axis_rotation(options.up_axis) * static_cast<float>(options.scale);
  SceneMerger merger{*scene, any_colors, file_to_map, {}};
  merger.visit(*scene->mRootNode, aiMatrix4x4());
  TriangleMesh mesh = std::move(merger.out);
  // Scale is applied per vertex before the area test, so min_area is in map units (m²).
  mesh.drop_degenerate();
  if (mesh.triangles.empty()) {
    throw std::runtime_error(path + ": no non-degenerate triangles in file (" +
                             std::to_string(mesh.degenerate_dropped) + " degenerate dropped)");
  }
  return mesh;
}

}  // namespace raymcl
