#include "pcd_writer.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace raymcl::sim {

void write_pcd(const std::string& path, const Intrinsics& intrinsics, const std::uint16_t* depth_mm,
               const std::uint8_t* rgb) {
  const int w = intrinsics.width, h = intrinsics.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const int fields = rgb ? 4 : 3;
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\n"
         << (rgb ? "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                 : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
         << "WIDTH " << w << "\nHEIGHT " << h << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
         << "\nDATA binary\n";

  std::vector<float> data(n * fields);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      float* p = &data[i * fields];
      if (depth_mm[i] == 0) {
        p[0] = p[1] = p[2] = nan;
      } else {
        const double z = 0.001 * depth_mm[i];
        p[0] = static_cast<float>((u - intrinsics.cx) / intrinsics.fx * z);
        p[1] = static_cast<float>((v - intrinsics.cy) / intrinsics.fy * z);
        p[2] = static_cast<float>(z);
      }
      if (rgb) {
        const std::uint32_t packed =
            (0xffu << 24) | (static_cast<std::uint32_t>(rgb[3 * i]) << 16) |
            (static_cast<std::uint32_t>(rgb[3 * i + 1]) << 8) | rgb[3 * i + 2];
        std::memcpy(&p[3], &packed, sizeof packed);
      }
    }
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write");
  const std::string text = header.str();
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.write(reinterpret_cast<const char*>(data.data()),
            static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace raymcl::sim
