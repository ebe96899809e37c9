#include "http_routes.hpp"

#include "net.hpp"
#include "web_assets.hpp"
#include "web_options.hpp"

namespace raymcl::web {

namespace {

/// Headers on every response: the page runs its own files only and is not framed elsewhere.
void secure(http::response<http::string_body>& res) {
  res.set(http::field::server, "raymcl-web");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("X-Frame-Options", "DENY");
  res.set("Referrer-Policy", "no-referrer");
  res.set("Content-Security-Policy",
          "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
          "connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
}

RouteResult refuse(http::status status, const std::string& reason, const std::string& text,
                   unsigned version) {
  RouteResult r;
  r.refusal = reason;
  r.response = error_response(status, text, version);
  return r;
}

RouteResult serve(std::string body, std::string_view content_type, bool head, unsigned version,
                  bool keep_alive) {
  RouteResult r;
  r.response = http::response<http::string_body>(http::status::ok, version);
  secure(r.response);
  r.response.set(http::field::content_type, std::string(content_type));
  r.response.keep_alive(keep_alive);
  // HEAD: the headers of the GET, no body.
  r.response.content_length(body.size());
  if (!head) r.response.body() = std::move(body);
  return r;
}

std::string host_without_port(const std::string& host) {
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    return close == std::string::npos ? std::string() : host.substr(1, close - 1);
  }
  return host.substr(0, host.find(':'));
}

}  // namespace

http::response<http::string_body> error_response(http::status status, const std::string& text,
                                                 unsigned version) {
  http::response<http::string_body> res(status, version);
  secure(res);
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.keep_alive(false);
  res.body() = text + "\n";
  res.prepare_payload();
  return res;
}

bool is_local_host_header(const std::string& host) {
  const std::string name = host_without_port(host);
  return name == "localhost" || name == "localhost." || is_loopback_address(name);
}

RouteResult route_request(const http::request<http::empty_body>& req, const RouteContext& ctx) {
  const unsigned v = req.version();
  const std::string host(req[http::field::host]);
  if (!ctx.allow_remote && !is_local_host_header(host))
    return refuse(http::status::forbidden, "bad_host",
                  "Host '" + host.substr(0, 80) +
                      "' is not this machine (the server binds a loopback address)",
                  v);
  std::string path(req.target().substr(0, req.target().find('?')));
  if (path == "/ws") {
    if (!boost::beast::websocket::is_upgrade(req))
      return refuse(http::status::bad_request, "bad_upgrade", "/ws is a WebSocket", v);
    // A browser always sends Origin: a page of another site must not drive this one (CSWSH).
    const auto origin = req.find(http::field::origin);
    if (origin != req.end() && std::string(origin->value()) != "http://" + host)
      return refuse(http::status::forbidden, "bad_origin", "cross-origin WebSocket refused", v);
    if (ctx.clients_open >= ctx.max_clients)
      return refuse(http::status::service_unavailable, "too_many_clients",
                    "too many viewers (--max-clients)", v);
    RouteResult r;
    r.upgrade = true;
    return r;
  }
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    RouteResult r = refuse(http::status::method_not_allowed, "bad_method", "GET or HEAD only", v);
    r.response.set(http::field::allow, "GET, HEAD");
    return r;
  }
  const bool head = req.method() == http::verb::head;
  if (path == "/stats")
    return serve(ctx.stats_json ? ctx.stats_json() : "{}", "application/json", head, v,
                 req.keep_alive());
  if (const WebAsset* asset = find_web_asset(path))
    return serve(std::string(asset->body), asset->content_type, head, v, req.keep_alive());
  return refuse(http::status::not_found, "not_found", "not found", v);
}

}  // namespace raymcl::web
