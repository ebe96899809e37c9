#pragma once
/// \file command_line.hpp
/// The start of a tool's main: parse the command line, print --help, and turn errors into one
/// line on stderr and an exit code (0 after help, 2 for a usage error, 1 for anything else).
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

namespace raymcl::tools {

/// Prints "<program>: <what>" on stderr, pointing at --help for a usage error (code 2), and
/// returns `code` for main to exit with.
int report_error(const char* program, const std::string& what, int code);

/// Runs `parse(argc, argv, help)`, which returns no options when it wrote the help to `help`
/// and throws `Usage` for a bad command line. Fills `options` and returns nothing when the
/// program should go on, else main's exit code (the help is printed on stdout first).
template <class Usage, class Options, class Parse>
std::optional<int> parse_command_line(const char* program, Parse parse, int argc, char** argv,
                                      Options& options) {
  try {
    std::string help;
    auto parsed = parse(argc, argv, help);
    if (!parsed) {
      std::cout << help;
      return 0;
    }
    options = std::move(*parsed);
    return std::nullopt;
  } catch (const Usage& e) {
    return report_error(program, e.what(), 2);
  } catch (const std::exception& e) {
    return report_error(program, e.what(), 1);
  }
}

}  // namespace raymcl::tools
