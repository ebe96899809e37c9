#include "json_text.hpp"

#include <cmath>

#include "text_format.hpp"

namespace raymcl::tools {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += format("\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double x, const char* format) {
  if (!std::isfinite(x)) return "null";
  return tools::format(format, x);
}

}  // namespace raymcl::tools
