// SurfaceTexture: deterministic, in range, a function of the map point only, with detail that
// fades as a pixel covers more of the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "raymcl/surface_texture.hpp"

using namespace raymcl;

namespace {

SurfaceTextureOptions noise() {
  SurfaceTextureOptions o;
  o.kind = SurfaceTextureKind::kNoise;
  return o;
}

/// Standard deviation of the brightness over a 2 m × 2 m patch of the plane x = 1.3 at
/// `footprint_m`.
double spread(const SurfaceTexture& t, float footprint_m) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const double b = t.brightness(Eigen::Vector3f(1.3f, 0.01f * i, 0.01f * j),
                                    Eigen::Vector3f::UnitX(), footprint_m);
      sum += b;
      sum2 += b * b;
      ++n;
    }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

}  // namespace

TEST(SurfaceTexture, NoneIsExactlyOne) {
  const SurfaceTexture none;
  EXPECT_FALSE(none.enabled());
  EXPECT_EQ(none.brightness(Eigen::Vector3f(1, 2, 3), Eigen::Vector3f::UnitZ(), 0.01f), 1.f);
}

TEST(SurfaceTexture, DeterministicAndInRange) {
  const SurfaceTexture a(noise()), b(noise());
  float lo = 1.f, hi = 0.f;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3f p(0.37f * i - 900.f, 0.011f * i, -0.05f * i);
    const Eigen::Vector3f normal(std::sin(0.1f * i), std::cos(0.1f * i), 0.3f);
    const float x = a.brightness(p, normal, 0.005f);
    ASSERT_EQ(x, b.brightness(p, normal, 0.005f));  // seed-free: any instance, any time
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GE(lo, 1.f - noise().contrast);
  EXPECT_LE(hi, 1.f);
  EXPECT_GT(hi - lo, 0.3f);  // a real pattern, not a constant
}

TEST(SurfaceTexture, ContinuousInSpace) {
  const SurfaceTexture t(noise());
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3f p(0.013f * i, 2.f - 0.007f * i, 1.1f);
    const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
    EXPECT_NEAR(t.brightness(p, up, 0.002f),
                t.brightness(p + Eigen::Vector3f(0.0005f, 0, 0), up, 0.002f), 0.02f);
  }
}

TEST(SurfaceTexture, APlaneShowsItsOwnCoordinates) {
  // On a wall x = c the pattern varies with y and z only, and the normal's sign does not matter.
  const SurfaceTexture t(noise());
  const Eigen::Vector3f p(2.f, 0.4f, 1.1f);
  EXPECT_EQ(t.brightness(p, Eigen::Vector3f::UnitX(), 0.002f),
            t.brightness(p + Eigen::Vector3f(0.3f, 0, 0), -Eigen::Vector3f::UnitX(), 0.002f));
  EXPECT_NE(t.brightness(p, Eigen::Vector3f::UnitX(), 0.002f),
            t.brightness(p + Eigen::Vector3f(0, 0.03f, 0), Eigen::Vector3f::UnitX(), 0.002f));
}

TEST(SurfaceTexture, DetailFadesWithThePixelFootprint) {
  const SurfaceTexture t(noise());
  const double near = spread(t, 0.002f), far = spread(t, 0.2f), farthest = spread(t, 10.f);
  EXPECT_GT(near, far);
  EXPECT_GT(far, farthest);
  EXPECT_LT(farthest, 1e-6);  // a pixel wider than the coarsest octave sees the mean
}

TEST(SurfaceTexture, ManyPointsAtOnceAreTheSameBitsAsOneByOne) {
  // Points on every kind of surface, negative coordinates (floor of negatives), footprints from
  // sub-millimetre (every octave) through the fading band to wider than the coarsest octave (no
  // octave), zero and NaN (no band limit), and counts that are not multiples of four.
  // Options: the default fade band and coarsest wavelength and others; footprints include
  // extremes (1e−35, 3e35).
  struct Case {
    int octaves;
    float min_wavelength_px, coarsest_wavelength_m;
  };
  for (const Case c : {Case{1, 2.f, 1.f}, Case{5, 2.f, 1.f}, Case{12, 2.f, 1.f}, Case{5, 3.f, 1.f},
                       Case{5, 2.f, 0.37f}, Case{7, 1.3f, 2.9f}}) {
    SurfaceTextureOptions o = noise();
    o.octaves = c.octaves;
    o.min_wavelength_px = c.min_wavelength_px;
    o.coarsest_wavelength_m = c.coarsest_wavelength_m;
    const SurfaceTexture t(o);
    const float footprints[] = {0.0001f, 0.002f, 0.004f,        0.0123f, 0.03f,
                                0.1f,    0.26f,  0.5f,          2.f,     40.f,
                                0.f,     -1.f,   std::nanf(""), 1e-35f,  3e35f};
    std::vector<Eigen::Vector3f> points, normals;
    std::vector<float> footprint;
    for (int i = 0; i < 2000; ++i) {
      points.emplace_back(0.37f * i - 300.f, 5.f - 0.011f * i, -0.05f * i + 7.f);
      normals.emplace_back(std::sin(0.1f * i), std::cos(0.13f * i), 0.8f * std::sin(0.07f * i));
      footprint.push_back(footprints[i % 15] * (1.f + 0.001f * (i % 7)));
    }
    for (const int count : {0, 1, 3, 4, 7, 2000}) {
      std::vector<float> batch(static_cast<std::size_t>(count) + 1, -5.f);
      t.brightness(count, points.data(), normals.data(), footprint.data(), batch.data());
      for (int i = 0; i < count; ++i) {
        const float one = t.brightness(points[i], normals[i], footprint[i]);
        ASSERT_EQ(std::memcmp(&batch[i], &one, sizeof one), 0)
            << c.octaves << " octaves, band " << c.min_wavelength_px << " px, point " << i << ": "
            << batch[i] << " vs " << one;
      }
      EXPECT_EQ(batch[count], -5.f) << "wrote past the end";
    }
  }
  const SurfaceTexture none;
  float out[3] = {0.f, 0.f, 0.f};
  const Eigen::Vector3f p[3] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones(),
                                Eigen::Vector3f::UnitX()};
  const float footprint[3] = {0.01f, 0.01f, 0.01f};
  none.brightness(3, p, p, footprint, out);
  EXPECT_EQ(out[0], 1.f);
  EXPECT_EQ(out[2], 1.f);
}

TEST(SurfaceTexture, RejectsBadOptions) {
  auto o = noise();
  o.contrast = -0.1f;
  EXPECT_THROW(SurfaceTexture{o}, std::invalid_argument);
  o = noise();
  o.octaves = 0;
  EXPECT_THROW(SurfaceTexture{o}, std::invalid_argument);
  o = noise();
  o.coarsest_wavelength_m = 0.f;
  EXPECT_THROW(SurfaceTexture{o}, std::invalid_argument);
  EXPECT_EQ(parse_surface_texture_kind("noise"), SurfaceTextureKind::kNoise);
  EXPECT_THROW(parse_surface_texture_kind("marble"), std::invalid_argument);
}
