#pragma once
/// \file server_context.hpp
/// What every connection of the server shares (all of it used on the one I/O thread).
#include <functional>
#include <string>

#include "connection_registry.hpp"
#include "server_stats.hpp"
#include "view_hub.hpp"
#include "web_options.hpp"

namespace raymcl::web {

struct ServerContext {
  const WebOptions& options;
  ServerStats& stats;
  ViewHub& hub;
  ConnectionRegistry& connections;
  std::function<std::string()> stats_json;  ///< The /stats document.
};

}  // namespace raymcl::web
