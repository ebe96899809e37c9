#pragma once
/// \file parse_options.hpp
/// The Boost.Program_options step every tool's option parser shares: parse, notify, and
/// --help.
#include <boost/program_options.hpp>
#include <sstream>
#include <string>

namespace raymcl::tools {

/// Parses argv against `options` into `vm`; Boost's errors (unknown flag, bad value, missing
/// argument) are rethrown as `Usage` so that main exits 2 for them. Returns false, with the
/// option table in `help_out`, when --help was given: the caller prints it and stops.
template <class Usage>
bool parse_options(int argc, const char* const* argv,
                   const boost::program_options::options_description& options,
                   boost::program_options::variables_map& vm, std::string& help_out) {
  try {
    boost::program_options::store(boost::program_options::parse_command_line(argc, argv, options),
                                  vm);
    boost::program_options::notify(vm);
  } catch (const std::exception& e) {
    throw Usage(e.what());
  }
  if (vm.count("help")) {
    std::ostringstream ss;
    ss << options;
    help_out = ss.str();
    return false;
  }
  return true;
}

}  // namespace raymcl::tools
