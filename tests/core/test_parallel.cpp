// parallel.hpp: FlushDenormalsScope sets FTZ/DAZ for ray tracing and gives the thread its own
// floating-point modes back, so that tracing never changes later maths on the same thread.
#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <vector>

#include "raymcl/camera_model.hpp"
#include "raymcl/free_space.hpp"
#include "raymcl/map.hpp"
#include "raymcl/parallel.hpp"
#include "raymcl/ray_caster.hpp"
#include "test_support.hpp"

using namespace raymcl;

namespace {

constexpr unsigned int kModes = _MM_FLUSH_ZERO_MASK | _MM_DENORMALS_ZERO_MASK;

/// A product whose exact result is subnormal: 0 under flush-to-zero, positive otherwise.
float subnormal_product() {
  volatile float tiny = 1e-30f;
  volatile float scale = 1e-10f;
  return tiny * scale;
}

/// Runs `body` with the thread's modes cleared first, and restores the test's own afterwards.
template <class Body>
void with_ieee_modes(Body body) {
  const unsigned int before = _mm_getcsr();
  _mm_setcsr(before & ~kModes);
  body();
  _mm_setcsr(before);
}

TEST(FlushDenormalsScope, SetsTheModesAndRestoresThem) {
  with_ieee_modes([] {
    EXPECT_GT(subnormal_product(), 0.0f);
    {
      const FlushDenormalsScope scope;
      EXPECT_EQ(_mm_getcsr() & kModes, kModes);
      EXPECT_EQ(subnormal_product(), 0.0f);
      {
        const FlushDenormalsScope nested;
        EXPECT_EQ(subnormal_product(), 0.0f);
      }
      EXPECT_EQ(_mm_getcsr() & kModes, kModes) << "the inner scope restored the outer one's modes";
    }
    EXPECT_EQ(_mm_getcsr() & kModes, 0u);
    EXPECT_GT(subnormal_product(), 0.0f);
  });
}

TEST(FlushDenormalsScope, AThreadThatHadTheModesKeepsThem) {
  const unsigned int before = _mm_getcsr();
  _mm_setcsr(before | kModes);
  { const FlushDenormalsScope scope; }
  EXPECT_EQ(_mm_getcsr() & kModes, kModes);
  _mm_setcsr(before);
}

// The callers: ray casting and the free-space scan run their tracing on the calling thread too
// (one thread, or the caller's share of a parallel loop) and leave its modes as they were.
TEST(FlushDenormalsScope, RayCastingAndFreeSpaceLeaveTheCallersModes) {
  const Map map(test::box_room(6.0, 5.0, 2.5));
  const Intrinsics k{32, 24, 26.0, 26.0, 15.5, 11.5};
  const DecimatedCamera camera(k, {8, 6, 1});
  const RayCaster caster(map, camera.rays());
  Pose3d T_map_cam = make_pose_rpy(3.0, 2.5, 1.2, 0.0, 0.0, 0.3);
  T_map_cam.linear() = T_map_cam.linear() * R_body_optical();
  std::vector<float> depth(caster.ray_count());
  with_ieee_modes([&] {
    ThreadLimit one(1);
    caster.render(T_map_cam, depth.data());
    EXPECT_EQ(_mm_getcsr() & kModes, 0u) << "render";
    caster.render_scalar(T_map_cam, depth.data());
    EXPECT_EQ(_mm_getcsr() & kModes, 0u) << "render_scalar";
    const FreeSpace free_space(map, {});
    EXPECT_FALSE(free_space.empty());
    EXPECT_EQ(_mm_getcsr() & kModes, 0u) << "free space scan";
    EXPECT_GT(subnormal_product(), 0.0f);
  });
  // The depths are real: the walls of the box, 1 to 6 m away.
  for (float d : depth) {
    EXPECT_GT(d, 0.5f);
    EXPECT_LT(d, 8.0f);
  }
}

}  // namespace
