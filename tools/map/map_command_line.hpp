#pragma once
/// \file map_command_line.hpp
/// What every raymcl-map subcommand shares: its option parsing (with positional arguments and
/// --help), the mesh loading flags, and the error that means exit code 2.
#include <boost/program_options.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "raymcl/mesh_io.hpp"
#include "usage_error.hpp"

namespace raymcl::map_tool {

/// Bad command line: exit code 2 (the one error every tool throws for it).
using tools::UsageError;

/// Parses a subcommand's arguments into `vm`; returns false when --help was printed. Throws
/// UsageError naming the command for unknown flags, bad values and missing positionals.
bool parse_command(const std::string& command, const std::string& synopsis,
                   boost::program_options::options_description& options,
                   const std::vector<std::string>& positional_names,
                   const std::vector<std::string>& args, boost::program_options::variables_map& vm);

/// --scale and --up-axis, as every raymcl program reads a mesh.
void add_mesh_options(boost::program_options::options_description& options);
MeshLoadOptions mesh_options(const boost::program_options::variables_map& vm,
                             const std::string& command);

/// `v` with `digits` decimals.
std::string fixed(double v, int digits);

/// A flag's value, checked: finite and > 0 (or >= 0 with `allow_zero`); UsageError otherwise.
double positive(const boost::program_options::variables_map& vm, const std::string& flag,
                const std::string& command, bool allow_zero = false);

}  // namespace raymcl::map_tool
