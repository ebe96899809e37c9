#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "raymcl/camera_model.hpp"

using namespace raymcl;

namespace {

std::string parse_error(const std::string& text) {
  try {
    Intrinsics::parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Intrinsics, ParsesSixFields) {
  const Intrinsics k = Intrinsics::parse("640,480,525,526.5,319.5,239.5");
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_DOUBLE_EQ(k.fx, 525.0);
  EXPECT_DOUBLE_EQ(k.fy, 526.5);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  const Intrinsics s = Intrinsics::parse(" 320 , 240,2.6e2,+260, -1.5,120 ");
  EXPECT_EQ(s.width, 320);
  EXPECT_DOUBLE_EQ(s.fx, 260.0);
  EXPECT_DOUBLE_EQ(s.cx, -1.5);
}

TEST(Intrinsics, BadFieldsGiveOneLineErrorsNamingTheField) {
  EXPECT_EQ(parse_error("640,480,abc,525,319.5,239.5"),
            "intrinsics: FX must be a positive number, got 'abc'");
  EXPECT_EQ(parse_error("640,480,525,-1,319.5,239.5"),
            "intrinsics: FY must be a positive number, got '-1'");
  EXPECT_EQ(parse_error("0,480,525,525,319.5,239.5"),
            "intrinsics: W must be a positive integer, got '0'");
  EXPECT_EQ(parse_error("640,480.5,525,525,319.5,239.5"),
            "intrinsics: H must be a positive integer, got '480.5'");
  EXPECT_EQ(parse_error("640,480,525,525,nan,239.5"), "intrinsics: CX must be a number, got 'nan'");
  EXPECT_EQ(parse_error("640,480,525,525,319.5,"), "intrinsics: CY must be a number, got ''");
  EXPECT_EQ(parse_error("640,480,525,525,3x,1"), "intrinsics: CX must be a number, got '3x'");
  const std::string count = parse_error("640,480,525,525,319.5");
  EXPECT_NE(count.find("W,H,FX,FY,CX,CY"), std::string::npos) << count;
  EXPECT_NE(count.find("got 5"), std::string::npos) << count;
  EXPECT_EQ(count.find('\n'), std::string::npos);
}

TEST(Intrinsics, ScaledLooksThroughTheFullResolutionPoint) {
  const Intrinsics full{640, 480, 525.0, 530.0, 315.2, 243.7};
  const Intrinsics k = full.scaled(20, 15);
  EXPECT_EQ(k.width, 20);
  EXPECT_EQ(k.height, 15);
  EXPECT_DOUBLE_EQ(k.fx, 525.0 / 32);
  EXPECT_DOUBLE_EQ(k.fy, 530.0 / 32);
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i < 20; ++i) {
      const double u = (i + 0.5) * 32 - 0.5, v = (j + 0.5) * 32 - 0.5;
      EXPECT_NEAR((k.ray(i, j) - full.ray(u, v)).norm(), 0.0, 1e-6);
    }
  }
  // Centred principal point stays centred: (319.5 + 0.5)/32 − 0.5 = 9.5.
  const Intrinsics c = Intrinsics{}.scaled(20, 15);
  EXPECT_DOUBLE_EQ(c.cx, 9.5);
  EXPECT_DOUBLE_EQ(c.cy, 7.0);
  EXPECT_THROW(full.scaled(0, 15), std::invalid_argument);
}

TEST(DecimatedCamera, RaysMatchScaledIntrinsics) {
  const DecimatedCamera cam(Intrinsics{}, {20, 15, 5});
  ASSERT_EQ(cam.pixel_count(), 300);
  ASSERT_EQ(cam.rays().size(), 300u);
  for (int j = 0; j < 15; ++j)
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3f& r = cam.rays()[j * 20 + i];
      EXPECT_EQ(r.z(), 1.f);
      EXPECT_NEAR((r - cam.decimated().ray(i, j)).norm(), 0.f, 1e-7f);
    }
  EXPECT_THROW(DecimatedCamera(Intrinsics{}, {20, 15, 4}), std::invalid_argument);
  EXPECT_THROW(DecimatedCamera(Intrinsics{}, {0, 15, 5}), std::invalid_argument);
}

TEST(DecimatedCamera, WindowOneTakesTheCentrePixel) {
  // 640 → 20: decimated pixel i is centred on full-res u = 32i + 15.5; nearest pixel 32i + 16.
  const Intrinsics full{};
  const DecimatedCamera cam(full, {20, 15, 1});
  std::vector<std::uint16_t> depth(640 * 480);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) depth[v * 640 + u] = static_cast<std::uint16_t>(1000 + u + 3 * v);
  std::vector<float> out;
  cam.decimate(depth.data(), 0.5, 8.0, out);
  ASSERT_EQ(out.size(), 300u);
  for (int j = 0; j < 15; ++j)
    for (int i = 0; i < 20; ++i)
      EXPECT_NEAR(out[j * 20 + i], (1000 + (32 * i + 16) + 3 * (32 * j + 16)) * 1e-3f, 1e-6f)
          << i << "," << j;
}

TEST(DecimatedCamera, MedianOfValidDepthsInTheWindow) {
  const Intrinsics full{64, 48, 52.5, 52.5, 31.5, 23.5};
  const DecimatedCamera cam(full, {4, 3, 5});  // Centres at u = 16i + 8, v = 16j + 8.
  std::vector<std::uint16_t> depth(64 * 48, 3000);
  // Pixel (1, 1): centre (24, 24). Window rows 22..26, cols 22..26 get 25 values:
  // 12 invalid (0, too near 400 mm, too far 9000 mm) and 13 valid 1000..1012 → median 1006.
  int k = 0;
  for (int v = 22; v <= 26; ++v)
    for (int u = 22; u <= 26; ++u, ++k) {
      const std::uint16_t invalid[3] = {0, 400, 9000};
      depth[v * 64 + u] = k % 2 ? invalid[k % 3] : static_cast<std::uint16_t>(1012 - k / 2);
    }
  // Pixel (2, 0): centre (40, 8): all invalid → NaN.
  for (int v = 6; v <= 10; ++v)
    for (int u = 38; u <= 42; ++u) depth[v * 64 + u] = 0;
  // Pixel (3, 2): centre (56, 40): an even count of valid depths (2) → the lower one.
  for (int v = 38; v <= 42; ++v)
    for (int u = 54; u <= 58; ++u) depth[v * 64 + u] = 0;
  depth[40 * 64 + 56] = 2500;
  depth[38 * 64 + 58] = 1500;
  std::vector<float> out;
  cam.decimate(depth.data(), 0.5, 8.0, out);
  EXPECT_NEAR(out[1 * 4 + 1], 1.006f, 1e-6f);
  EXPECT_TRUE(std::isnan(out[0 * 4 + 2]));
  EXPECT_NEAR(out[2 * 4 + 3], 1.5f, 1e-6f);
  EXPECT_NEAR(out[0], 3.f, 1e-6f);
  // Range limits are inclusive and applied in metres.
  cam.decimate(depth.data(), 3.0, 3.0, out);
  EXPECT_NEAR(out[0], 3.f, 1e-6f);
  cam.decimate(depth.data(), 3.001, 8.0, out);
  EXPECT_TRUE(std::isnan(out[0]));
}

TEST(DecimatedCamera, WindowIsClippedAtTheBorder) {
  // 3 × 3 → 3 × 3 with a 7-pixel window: every window covers most of the image.
  const DecimatedCamera cam(Intrinsics{3, 3, 3.0, 3.0, 1.0, 1.0}, {3, 3, 7});
  const std::vector<std::uint16_t> depth = {1000, 2000, 3000, 4000, 5000, 6000, 7000, 8000, 0};
  std::vector<float> out;
  cam.decimate(depth.data(), 0.5, 8.0, out);
  for (float d : out) EXPECT_NEAR(d, 4.f, 1e-6f);  // Lower median of the 8 valid values.
  EXPECT_THROW(cam.decimate(nullptr, 0.5, 8.0, out), std::invalid_argument);
}
