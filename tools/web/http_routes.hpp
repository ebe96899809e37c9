#pragma once
/// \file http_routes.hpp
/// What the server answers to one parsed HTTP request, without any I/O: the page's embedded
/// files, /stats, the WebSocket upgrade at /ws, and the refusals (wrong method, unknown path,
/// a Host or Origin that is not this server, too many clients).
#include <cstddef>
#include <functional>
#include <string>

#include "net.hpp"

namespace raymcl::web {

namespace http = boost::beast::http;

struct RouteContext {
  bool allow_remote = false;                ///< Else the Host header must name a loopback address.
  std::size_t clients_open = 0;             ///< WebSocket clients now.
  std::size_t max_clients = 16;             ///< ... at most.
  std::function<std::string()> stats_json;  ///< The /stats document.
};

struct RouteResult {
  bool upgrade = false;  ///< Accept the WebSocket (response unused).
  std::string refusal;   ///< Reason counted for a refused request ("" = served).
  http::response<http::string_body> response;
};

RouteResult route_request(const http::request<http::empty_body>& request, const RouteContext& ctx);

/// A complete error response (status, one-line text body, Connection: close).
http::response<http::string_body> error_response(http::status status, const std::string& text,
                                                 unsigned version = 11);

/// True when a Host header value names this machine (localhost, 127.0.0.0/8 or [::1], with or
/// without a port): a page loaded from any other name is a DNS-rebinding attempt.
bool is_local_host_header(const std::string& host);

}  // namespace raymcl::web
