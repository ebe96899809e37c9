#include "command_line.hpp"

namespace raymcl::tools {

int report_error(const char* program, const std::string& what, int code) {
  std::cerr << program << ": " << what << (code == 2 ? " (see --help)" : "") << "\n";
  return code;
}

}  // namespace raymcl::tools
