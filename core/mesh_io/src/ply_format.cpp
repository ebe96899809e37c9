#include "ply_format.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "raymcl/mesh_io.hpp"

namespace raymcl {
namespace detail {
namespace {

enum class Encoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

/// A PLY scalar type: its size in binary files and whether it holds integers.
struct ScalarType {
  int bytes = 0;
  bool is_integer = false;
  bool is_signed = false;
};

/// PLY's type names and their sized aliases (char = int8, ..., double = float64).
std::optional<ScalarType> parse_scalar_type(std::string_view name) {
  struct Entry {
    std::string_view name, alias;
    ScalarType type;
  };
  static constexpr Entry kTypes[] = {
      {"char", "int8", {1, true, true}},      {"uchar", "uint8", {1, true, false}},
      {"short", "int16", {2, true, true}},    {"ushort", "uint16", {2, true, false}},
      {"int", "int32", {4, true, true}},      {"uint", "uint32", {4, true, false}},
      {"float", "float32", {4, false, true}}, {"double", "float64", {8, false, true}},
  };
  for (const Entry& e : kTypes)
    if (name == e.name || name == e.alias) return e.type;
  return std::nullopt;
}

struct Property {
  std::string name;
  ScalarType value;                 ///< The scalar, or a list's item type.
  std::optional<ScalarType> count;  ///< A list's count type; empty for a scalar.
  bool is_vertex_index = false;     ///< A face's (or strip's) list of indices into the vertices.
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int header_line = 0;
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  ///< First byte after the end_header line.
};

/// Splits `line` at blanks (spaces and tabs) into `words` (cleared first; its storage is reused
/// line after line).
void split_blanks(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
}

/// One line of `bytes` from `pos`: its text without the line end (and a CR before it), whether a
/// '\n' ended it, and where the next line starts.
struct Line {
  std::string_view text;
  bool terminated = false;
  std::size_t next = 0;
};
Line line_at(std::string_view bytes, std::size_t pos) {
  const std::size_t end = bytes.find('\n', pos);
  Line line;
  line.terminated = end != std::string_view::npos;
  line.next = line.terminated ? end + 1 : bytes.size();
  line.text = bytes.substr(pos, (line.terminated ? end : bytes.size()) - pos);
  if (!line.text.empty() && line.text.back() == '\r') line.text.remove_suffix(1);
  return line;
}

/// A data token for an error message, in quotes, cut at 32 characters.
std::string quoted(std::string_view token) {
  std::string text(1, '\'');
  text.append(token.substr(0, 32));
  text += '\'';
  return text;
}

template <typename T>
bool parse_integer(std::string_view text, T& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

/// "PLY header line N: ", the start of every header error.
std::string at_line(int n) { return "PLY header line " + std::to_string(n) + ": "; }

/// The element called `name`, or null.
const Element* find_element(const Header& header, std::string_view name) {
  for (const Element& e : header.elements)
    if (e.name == name) return &e;
  return nullptr;
}

/// Why the header is not one we hand to assimp, or "" with `header` filled.
std::string parse_header(std::string_view bytes, Header& header) {
  bool have_format = false;
  std::size_t pos = 0;
  std::vector<std::string_view> words;
  for (int n = 1;; ++n) {
    if (pos >= bytes.size()) return "PLY header has no end_header line (truncated or corrupt file)";
    const Line line = line_at(bytes, pos);
    pos = line.next;
    split_blanks(line.text, words);
    const std::string_view keyword = words.empty() ? std::string_view() : words[0];
    if (n == 1) {
      if (words.size() != 1 || keyword != "ply")
        return at_line(n) + "a PLY file starts with a line 'ply'";
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (have_format) return at_line(n) + "second format line";
      if (!header.elements.empty()) return at_line(n) + "format after an element";
      if (words.size() != 3 || words[2] != "1.0")
        return at_line(n) + "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'";
      if (words[1] == "ascii")
        header.encoding = Encoding::kAscii;
      else if (words[1] == "binary_little_endian")
        header.encoding = Encoding::kBinaryLittleEndian;
      else if (words[1] == "binary_big_endian")
        header.encoding = Encoding::kBinaryBigEndian;
      else
        return at_line(n) + "unknown format '" + std::string(words[1]) + "'";
      have_format = true;
      continue;
    }
    if (keyword == "element") {
      Element element;
      // Counts above 2^32 - 1 cannot index a mesh; the data check bounds the rest by file size.
      if (words.size() != 3 || !parse_integer(words[2], element.count) ||
          element.count > std::numeric_limits<std::uint32_t>::max())
        return at_line(n) + "expected 'element <name> <count>' with a count below 2^32";
      element.name = words[1];
      element.header_line = n;
      // assimp sizes a vertex buffer by the first "element vertex" and fills it from every one:
      // a second declaration overflowed the heap (found by tests/fuzz/fuzz_mesh, valgrind).
      if (find_element(header, element.name) != nullptr)
        return at_line(n) + "element '" + element.name + "' declared twice";
      header.elements.push_back(std::move(element));
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) return at_line(n) + "property before any element";
      Element& element = header.elements.back();
      Property property;
      if (words.size() == 5 && words[1] == "list") {
        const auto count = parse_scalar_type(words[2]);
        const auto item = parse_scalar_type(words[3]);
        if (!count || !count->is_integer || !item)
          return at_line(n) + "expected 'property list <integer type> <type> <name>'";
        property.count = count;
        property.value = *item;
        property.name = words[4];
      } else if (words.size() == 3 && words[1] != "list") {
        const auto type = parse_scalar_type(words[1]);
        if (!type) return at_line(n) + "unknown property type '" + std::string(words[1]) + "'";
        property.value = *type;
        property.name = words[2];
      } else {
        return at_line(n) +
               "expected 'property <type> <name>' or 'property list <type> <type> <name>'";
      }
      for (const Property& p : element.properties)
        if (p.name == property.name)
          return at_line(n) + "property '" + property.name + "' declared twice in element '" +
                 element.name + "'";
      const bool indexed_element = element.name == "face" || element.name == "tristrips";
      property.is_vertex_index =
          indexed_element && (property.name == "vertex_indices" || property.name == "vertex_index");
      if (property.is_vertex_index && (!property.count || !property.value.is_integer))
        return at_line(n) + "'" + property.name + "' must be a list of integers";
      element.properties.push_back(std::move(property));
      continue;
    }
    if (keyword == "end_header" && words.size() == 1) {
      if (!have_format) return at_line(n) + "end_header before a format line";
      if (!line.terminated) return "PLY header ends the file (no data after end_header)";
      for (const Element& e : header.elements)
        if (e.properties.empty() && e.count > 0)
          return at_line(e.header_line) + "element '" + e.name +
                 "' has instances but no properties";
      header.data_offset = pos;
      return "";
    }
    return at_line(n) + (keyword.empty() ? std::string("blank line")
                                         : "unknown keyword '" + std::string(keyword) + "'");
  }
}

/// The mesh-level requirements: positions and faces with indices.
std::string check_semantics(const Header& header) {
  const Element* vertex = find_element(header, "vertex");
  if (vertex == nullptr) return "PLY file has no 'element vertex'";
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find_if(vertex->properties.begin(), vertex->properties.end(),
                                 [&](const Property& p) { return p.name == axis; });
    if (it == vertex->properties.end() || it->count)
      return at_line(vertex->header_line) + "element 'vertex' has no scalar property '" + axis +
             "'";
  }
  bool any_indices = false, vertex_seen = false;
  for (const Element& e : header.elements) {
    vertex_seen |= &e == vertex;
    for (const Property& p : e.properties) {
      any_indices |= p.is_vertex_index;
      // assimp refuses this order too, less clearly.
      if (p.is_vertex_index && !vertex_seen)
        return at_line(e.header_line) + "element '" + e.name + "' comes before element 'vertex'";
    }
  }
  if (!any_indices)
    return "PLY file has no faces (no 'vertex_indices' list in an element 'face' or 'tristrips'): "
           "a point cloud, not a mesh";
  return "";
}

/// Reads the values of one file's data section, ascii or binary, with bounds checks.
class DataReader {
 public:
  DataReader(std::string_view bytes, std::size_t offset, Encoding encoding)
      : bytes_(bytes), pos_(offset), encoding_(encoding) {}

  /// Starts an element instance (ascii: reads its line). False at the end of the data.
  bool begin_instance() {
    if (encoding_ != Encoding::kAscii) return true;
    if (pos_ >= bytes_.size()) return false;
    const Line line = line_at(bytes_, pos_);
    pos_ = line.next;
    split_blanks(line.text, tokens_);
    next_token_ = 0;
    return true;
  }
  /// Whether the instance's line had nothing left over (always true for binary).
  bool instance_fully_read() const {
    return encoding_ != Encoding::kAscii || next_token_ == tokens_.size();
  }

  /// Reads an integer of `type`; false when it is missing, malformed or out of range (why()).
  bool read_integer(const ScalarType& type, std::int64_t& value) {
    if (encoding_ == Encoding::kAscii) {
      if (next_token_ >= tokens_.size()) return fail("missing (the line ends)");
      const std::string_view token = tokens_[next_token_++];
      if (!parse_integer(token, value)) {
        // Digits beyond int64 are still an integer, just out of range.
        const std::string_view unsigned_part =
            !token.empty() && (token.front() == '+' || token.front() == '-') ? token.substr(1)
                                                                             : token;
        const bool digits = !unsigned_part.empty() &&
                            unsigned_part.find_first_not_of("0123456789") == std::string_view::npos;
        return fail(quoted(token) +
                    (digits ? " is out of range for its type" : " is not an integer"));
      }
      const int bits = 8 * type.bytes;
      const std::int64_t lo = type.is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
      const std::int64_t hi =
          type.is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
      if (value < lo || value > hi)
        return fail(std::to_string(value) + " is out of range for its type");
      return true;
    }
    std::uint64_t raw = 0;
    if (!read_raw(type.bytes, raw)) return false;
    if (type.is_signed && type.bytes < 8) {
      const std::uint64_t sign = std::uint64_t{1} << (8 * type.bytes - 1);
      value =
          static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);  // Sign-extends.
    } else {
      value = static_cast<std::int64_t>(raw);
    }
    return true;
  }
  /// Reads any value of `type` without keeping it; false when missing or malformed (why()).
  bool skip_value(const ScalarType& type) {
    if (type.is_integer) {
      std::int64_t ignored = 0;
      return read_integer(type, ignored);
    }
    if (encoding_ != Encoding::kAscii) {
      std::uint64_t ignored = 0;
      return read_raw(type.bytes, ignored);
    }
    if (next_token_ >= tokens_.size()) return fail("missing (the line ends)");
    const std::string_view token = tokens_[next_token_++];
    const std::string_view digits =
        !token.empty() && token.front() == '+' ? token.substr(1) : token;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    // Out of range (1e999) is still a number; assimp reads it as infinity, drop_degenerate drops
    // it.
    if ((ec == std::errc() || ec == std::errc::result_out_of_range) &&
        end == digits.data() + digits.size() && !digits.empty())
      return true;
    return fail(quoted(token) + " is not a number");
  }
  /// Why the last read failed.
  const std::string& why() const { return why_; }
  /// Bytes left after the data (only white space is allowed after ascii data).
  std::string_view rest() const { return bytes_.substr(std::min(pos_, bytes_.size())); }

 private:
  bool fail(std::string why) {
    why_ = std::move(why);
    return false;
  }
  bool read_raw(int size, std::uint64_t& raw) {
    if (bytes_.size() - pos_ < static_cast<std::size_t>(size))
      return fail("missing (the file ends)");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, static_cast<std::size_t>(size));
    pos_ += static_cast<std::size_t>(size);
    raw = 0;
    for (int i = 0; i < size; ++i) {
      const int k = encoding_ == Encoding::kBinaryLittleEndian ? size - 1 - i : i;
      raw = (raw << 8) | b[k];
    }
    return true;
  }

  std::string_view bytes_;
  std::size_t pos_;
  Encoding encoding_;
  std::vector<std::string_view> tokens_;
  std::size_t next_token_ = 0;
  std::string why_;
};

std::string check_data(std::string_view bytes, const Header& header) {
  const std::uint64_t vertex_count =
      find_element(header, "vertex")->count;  // check_semantics: present.
  DataReader reader(bytes, header.data_offset, header.encoding);
  for (const Element& element : header.elements) {
    // Each instance needs at least one byte per property (a digit or a byte), so a count beyond
    // the bytes left is refused before reading: nothing here is sized by a count anyway.
    const std::size_t left = reader.rest().size();
    if (!element.properties.empty() && element.count > left)
      return "PLY element '" + element.name + "' claims " + std::to_string(element.count) +
             " instances but only " + std::to_string(left) + " bytes follow";
    for (std::uint64_t i = 0; i < element.count; ++i) {
      const auto at = [&] {
        return "PLY element '" + element.name + "' " + std::to_string(i) + ": ";
      };
      if (!reader.begin_instance()) return at() + "missing (file truncated)";
      for (const Property& property : element.properties) {
        if (!property.count) {
          if (!reader.skip_value(property.value))
            return at() + "property '" + property.name + "': " + reader.why();
          continue;
        }
        std::int64_t n = 0;
        if (!reader.read_integer(*property.count, n))
          return at() + "count of list '" + property.name + "': " + reader.why();
        if (n < 0) return at() + "list '" + property.name + "' has a negative count";
        if (n == 0 && property.is_vertex_index) return at() + "'" + property.name + "' is empty";
        for (std::int64_t k = 0; k < n; ++k) {
          if (!property.is_vertex_index) {
            if (!reader.skip_value(property.value))
              return at() + "list '" + property.name + "' item " + std::to_string(k) + ": " +
                     reader.why();
            continue;
          }
          std::int64_t index = 0;
          if (!reader.read_integer(property.value, index))
            return at() + "'" + property.name + "' item " + std::to_string(k) + ": " + reader.why();
          const bool restart = element.name == "tristrips" && index == -1;
          if (!restart && (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count))
            return at() + "vertex index " + std::to_string(index) + " is outside the " +
                   std::to_string(vertex_count) + " vertices";
        }
      }
      if (!reader.instance_fully_read())
        return at() + "more values on the line than its properties";
    }
  }
  if (header.encoding == Encoding::kAscii) {
    const std::string_view rest = reader.rest();
    if (rest.find_first_not_of(" \t\r\n") != std::string_view::npos)
      return "PLY data continues after the last element's " +
             std::to_string(header.elements.back().count) + " instances";
  }
  return "";
}

}  // namespace

bool looks_like_ply(std::string_view head) {
  std::size_t i = head.find_first_not_of(" \t\r\n");
  if (i == std::string_view::npos || head.size() - i < 3) return false;
  for (const char c : {'p', 'l', 'y'})
    if (std::tolower(static_cast<unsigned char>(head[i++])) != c) return false;
  return true;
}

std::string ply_problem(std::string_view bytes) {
  Header header;
  std::string problem = parse_header(bytes, header);
  if (problem.empty()) problem = check_semantics(header);
  if (problem.empty()) problem = check_data(bytes, header);
  return problem;
}

}  // namespace detail

namespace {

/// Appends the little-endian bytes of a 4-byte or 1-byte value.
template <typename T>
void put_le(std::string& buf, T value) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 1);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  buf.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

void write_ply(const TriangleMesh& mesh, const std::string& path) {
  const bool with_colors = !mesh.colors.empty() && mesh.colors.size() == mesh.vertices.size();
  std::string buf;
  buf.reserve(256 + mesh.vertices.size() * (with_colors ? 15 : 12) + mesh.triangles.size() * 13);
  buf += "ply\nformat binary_little_endian 1.0\ncomment written by raymcl\n";
  buf += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  buf += "property float x\nproperty float y\nproperty float z\n";
  if (with_colors) buf += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  buf += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  buf += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_le(buf, mesh.vertices[i][k]);
    if (with_colors)
      for (int k = 0; k < 3; ++k) put_le(buf, mesh.colors[i][k]);
  }
  for (const auto& t : mesh.triangles) {
    put_le(buf, static_cast<std::uint8_t>(3));
    for (int k = 0; k < 3; ++k) put_le(buf, static_cast<std::int32_t>(t[k]));
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace raymcl
