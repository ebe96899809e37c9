#pragma once
/// \file localizer_cli.hpp
/// The flags every localizing program accepts (README.md "Programs"), each overriding the config
/// file.
#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raymcl/service/localizer_config.hpp"

namespace raymcl::service {

/// Adds --config, --map, --intrinsics, --particles, --seed, --init-pose, --init-tum,
/// --init-sigma, --init-global, --init-height, --odometry-channel (repeatable).
void add_localizer_options(boost::program_options::options_description& options);

/// The config file (if --config) with the flags applied over it. Throws std::runtime_error or
/// std::invalid_argument with a one-line message naming the flag or file.
LocalizerConfig localizer_config_from(const boost::program_options::variables_map& vm);

/// The command line of a localizing program: parses argv with `options` (which holds
/// add_localizer_options and the program's own flags) into `vm`, prints --help, and builds the
/// config. Returns nothing to go on, or the exit code to return, its one-line message
/// "<program>: ..." already printed: 0 after --help, 2 for bad arguments, 1 for a bad file.
/// `required` names flags that must be given.
std::optional<int> parse_localizer_command_line(
    int argc, char** argv, const boost::program_options::options_description& options,
    const std::string& program, const std::vector<std::string>& required,
    boost::program_options::variables_map& vm, LocalizerConfig& config);

/// Parses "A,B,..." into exactly n numbers (n_alt also accepted when > 0); throws
/// std::invalid_argument naming `flag`.
std::vector<double> parse_number_list(const std::string& text, const std::string& flag,
                                      std::size_t n, std::size_t n_alt = 0);

}  // namespace raymcl::service
