#include "oni_cropping_repair.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

namespace raymcl::openni2 {
namespace {

// ONI file layout (OpenNI2 Source/Core/OniDataRecords, little-endian): a 24-byte file header
// starting "NI10", then records. Each record: magic "NIR\0", type, node id, fields size (which
// includes this 28-byte header), payload size (u32 each), undo position (u64). A property
// record's fields: name length (u32, with the NUL), name, data size (u32), data.
constexpr std::size_t kFileHeaderBytes = 24;
constexpr std::size_t kRecordHeaderBytes = 28;
constexpr std::uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr std::uint32_t kIntProperty = 0x03;
constexpr std::uint32_t kGeneralProperty = 0x06;
constexpr std::uint32_t kNewData = 0x0A;
constexpr std::uint32_t kEnd = 0x0B;
constexpr int kMaxRecords = 100000;

constexpr char kIsGenerating[] = "xnIsGenerating";
constexpr char kCropping[] = "xnCropping";
constexpr std::uint32_t kCroppingBytes = 12;  // XnCropping: XnBool enabled + 4 × uint16.

std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
void put_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

struct NodeState {
  bool has_cropping = false;
  long is_generating_at = -1;  ///< File offset of its xnIsGenerating record, -1 if none.
};

}  // namespace

int repair_oni_cropping(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "r+b"));
  if (!file) throw std::runtime_error(path + ": cannot open the recording to finish it");
  std::FILE* f = file.get();
  std::array<std::uint8_t, kFileHeaderBytes> file_header{};
  if (std::fread(file_header.data(), 1, file_header.size(), f) != file_header.size() ||
      std::memcmp(file_header.data(), "NI10", 4) != 0)
    throw std::runtime_error(path + ": not an OpenNI2 recording (no NI10 header)");

  std::map<std::uint32_t, NodeState> nodes;
  long offset = static_cast<long>(kFileHeaderBytes);
  for (int n = 0; n < kMaxRecords; ++n) {
    std::array<std::uint8_t, kRecordHeaderBytes> header{};
    if (std::fseek(f, offset, SEEK_SET) != 0 ||
        std::fread(header.data(), 1, header.size(), f) != header.size())
      break;  // a truncated recording: patch what was seen
    if (le32(header.data()) != kRecordMagic)
      throw std::runtime_error(path + ": corrupt recording (bad record at byte " +
                               std::to_string(offset) + ")");
    const std::uint32_t type = le32(header.data() + 4);
    const std::uint32_t node = le32(header.data() + 8);
    const std::uint32_t fields = le32(header.data() + 12);
    const std::uint32_t payload = le32(header.data() + 16);
    if (type == kNewData || type == kEnd) break;
    if (fields < kRecordHeaderBytes)
      throw std::runtime_error(path + ": corrupt recording (record at byte " +
                               std::to_string(offset) + ")");
    if (type == kIntProperty || type == kGeneralProperty) {
      std::array<char, 64> name{};
      std::uint8_t len_bytes[4];
      if (std::fread(len_bytes, 1, 4, f) == 4) {
        const std::uint32_t len = le32(len_bytes);
        if (len > 0 && len <= name.size() && std::fread(name.data(), 1, len, f) == len) {
          name.back() = '\0';
          NodeState& state = nodes[node];
          if (std::strcmp(name.data(), kCropping) == 0) state.has_cropping = true;
          if (type == kIntProperty && std::strcmp(name.data(), kIsGenerating) == 0 &&
              fields == kRecordHeaderBytes + 4 + sizeof(kIsGenerating) + 4 + 8 && payload == 0)
            state.is_generating_at = offset;
        }
      }
    }
    offset += static_cast<long>(fields) + static_cast<long>(payload);
  }

  int patched = 0;
  for (const auto& [node, state] : nodes) {
    if (state.has_cropping || state.is_generating_at < 0) continue;
    // Same record size: 28 + (4 + 11) + 4 + 12 = 59 = 28 + (4 + 15) + 4 + 8.
    static_assert(4 + sizeof(kCropping) + 4 + kCroppingBytes == 4 + sizeof(kIsGenerating) + 4 + 8);
    std::array<std::uint8_t, 4 + sizeof(kCropping) + 4 + kCroppingBytes> fields{};
    put_le32(fields.data(), sizeof(kCropping));
    std::memcpy(fields.data() + 4, kCropping, sizeof(kCropping));
    put_le32(fields.data() + 4 + sizeof(kCropping), kCroppingBytes);  // data: all zero = disabled
    std::uint8_t type[4];
    put_le32(type, kGeneralProperty);
    if (std::fseek(f, state.is_generating_at + 4, SEEK_SET) != 0 ||
        std::fwrite(type, 1, 4, f) != 4 ||
        std::fseek(f, state.is_generating_at + static_cast<long>(kRecordHeaderBytes), SEEK_SET) !=
            0 ||
        std::fwrite(fields.data(), 1, fields.size(), f) != fields.size())
      throw std::runtime_error(path + ": cannot write the recording");
    ++patched;
  }
  if (std::fflush(f) != 0) throw std::runtime_error(path + ": cannot write the recording");
  return patched;
}

}  // namespace raymcl::openni2
