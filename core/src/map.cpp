#include "raymcl/map.hpp"

#include <cstring>
#include <limits>
#include <stdexcept>

#include "raymcl/detail/embree_ray.hpp"

namespace raymcl {

namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error";
}

}  // namespace

void Map::on_embree_error(void* user, RTCError code, const char* message) {
  // Embree calls this from inside its own frames (possibly build threads): record, never throw.
  auto* map = static_cast<Map*>(user);
  std::lock_guard<std::mutex> lock(map->error_mutex_);
  map->embree_error_ =
      std::string("Embree: ") + error_name(code) + (message ? std::string(": ") + message : "");
}

std::string Map::last_embree_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return embree_error_;
}

Map::Map(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  if (mesh_.triangles.empty()) throw std::invalid_argument("Map: the mesh has no triangles");
  const int n_vertices = static_cast<int>(mesh_.vertices.size());
  for (const auto& t : mesh_.triangles)
    if ((t.array() < 0).any() || (t.array() >= n_vertices).any())
      throw std::invalid_argument("Map: triangle index out of range (call drop_degenerate first)");
  bounds_ = mesh_.bounds();

  device_ = rtcNewDevice(nullptr);
  if (device_ == nullptr)
    throw std::runtime_error(std::string("Embree: cannot create device: ") +
                             error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(device_, &Map::on_embree_error, this);

  const auto fail = [this](const char* what) {
    std::string message = last_embree_error();
    if (scene_) rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
    throw std::runtime_error(std::string("Map: ") + what + (message.empty() ? "" : ": " + message));
  };

  scene_ = rtcNewScene(device_);
  if (scene_ == nullptr) fail("cannot create Embree scene");
  // Robust traversal: rays with an exactly zero direction component can otherwise slip past
  // axis-aligned walls (docs/references.md "Embree"). HIGH quality: the map is built once and
  // traced billions of times.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (geometry == nullptr) fail("cannot create Embree geometry");
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  // Copied into Embree-owned buffers: those carry the tail padding Embree's SIMD loads need,
  // which a std::vector<Vector3f> cannot promise.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh_.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh_.triangles.size()));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geometry);
    fail("cannot allocate Embree buffers");
  }
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh_.vertices[i][k];
  for (std::size_t i = 0; i < mesh_.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh_.triangles[i][k]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);  // The scene holds its own reference.
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE || !last_embree_error().empty())
    fail("building the Embree scene failed");
}

Map::~Map() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

float Map::cast_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                    float max_distance, Eigen::Vector3f* normal) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = detail::make_ray_hit(origin, direction, 0.f, max_distance);
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    if (normal) normal->setZero();
    return std::numeric_limits<float>::infinity();
  }
  if (normal) *normal = Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  return rh.ray.tfar;
}

bool Map::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                   float max_distance) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = detail::make_ray_hit(origin, direction, 0.f, max_distance).ray;
  rtcOccluded1(scene_, &context, &ray);
  // rtcOccluded1 sets tfar to -inf on a hit.
  return ray.tfar < 0.f;
}

}  // namespace raymcl
