#include "http_server.hpp"

#include <chrono>

#include "http_routes.hpp"
#include "websocket_session.hpp"

namespace raymcl::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
/// Requests one connection may make before it is closed (keep-alive is for the page's few files).
constexpr int kMaxRequestsPerConnection = 100;
}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, ServerContext& ctx)
    : ctx_(ctx), stream_(std::move(socket)), buffer_(ctx.options.limits.max_header_bytes + 4096) {
  ctx_.connections.add(this);
}

HttpSession::~HttpSession() { ctx_.connections.remove(this); }

void HttpSession::run() { read(); }

void HttpSession::abort() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
  stream_.socket().close(ec);
}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(ctx_.options.limits.max_header_bytes));
  parser_->body_limit(0);  // GET and HEAD have no body; anything else is refused anyway.
  // The whole request must arrive in time: a client sending one byte a minute holds nothing.
  stream_.expires_after(
      std::chrono::milliseconds(static_cast<long>(ctx_.options.limits.request_timeout_s * 1000)));
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::refuse(http::status status, const char* reason, const std::string& text) {
  ctx_.stats.rejected.add(reason);
  write(error_response(status, text));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream || ec == net::error::operation_aborted) return abort();
  if (ec == beast::error::timeout) {
    ctx_.stats.rejected.add("request_timeout");
    return abort();
  }
  if (ec == http::error::header_limit || ec == http::error::buffer_overflow)
    return refuse(http::status::request_header_fields_too_large, "header_too_large",
                  "request header too large");
  if (ec == http::error::body_limit)
    return refuse(http::status::payload_too_large, "body_too_large", "no request bodies");
  if (ec && ec.category() == beast::error_code(http::error::bad_method).category())
    return refuse(http::status::bad_request, "bad_request", "malformed HTTP request");
  if (ec) return abort();  // The peer went away.

  ++ctx_.stats.http_requests;
  ++requests_;
  http::request<http::empty_body> request = parser_->release();
  RouteContext route;
  route.allow_remote = ctx_.options.allow_remote;
  route.clients_open = static_cast<std::size_t>(ctx_.stats.clients_open);
  route.max_clients = static_cast<std::size_t>(ctx_.options.limits.max_clients);
  route.stats_json = ctx_.stats_json;
  RouteResult result = route_request(request, route);
  if (result.upgrade) {
    stream_.expires_never();
    std::make_shared<WebSocketSession>(std::move(stream_), ctx_)->run(std::move(request));
    return;
  }
  if (!result.refusal.empty()) ctx_.stats.rejected.add(result.refusal);
  if (requests_ >= kMaxRequestsPerConnection) result.response.keep_alive(false);
  write(std::move(result.response));
}

void HttpSession::write(http::response<http::string_body>&& response) {
  response_ = std::make_shared<http::response<http::string_body>>(std::move(response));
  const bool close = !response_->keep_alive();
  stream_.expires_after(
      std::chrono::milliseconds(static_cast<long>(ctx_.options.limits.write_timeout_s * 1000)));
  http::async_write(stream_, *response_,
                    beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), close));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  response_.reset();
  if (ec) return abort();
  if (close) return linger();
  read();
}

void HttpSession::linger() {
  // Closing with unread request bytes makes the kernel reset the connection, and the client
  // may lose the response (a 431 after a huge header). So: end our side, then read and discard
  // what the client still sends, for a bounded time and amount.
  beast::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  stream_.expires_after(std::chrono::seconds(2));
  drain_buffer_.resize(4096);
  drain();
}

void HttpSession::drain() {
  stream_.async_read_some(net::buffer(drain_buffer_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t bytes) {
                            self->drained_ += bytes;
                            if (ec || self->drained_ > (1u << 20)) return self->abort();
                            self->drain();
                          });
}

Listener::Listener(net::io_context& io, const tcp::endpoint& endpoint, ServerContext& ctx)
    : io_(io), acceptor_(io), retry_(io), ctx_(ctx) {
  const std::string where = endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  beast::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": " + ec.message());
}

void Listener::stop() {
  beast::error_code ec;
  acceptor_.close(ec);
  retry_.cancel();
}

void Listener::accept() {
  acceptor_.async_accept(io_, beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
}

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    // Out of file descriptors, say: wait a little instead of spinning on the error.
    ctx_.stats.rejected.add("accept_failed");
    retry_.expires_after(std::chrono::milliseconds(100));
    retry_.async_wait([self = shared_from_this()](beast::error_code e) {
      if (!e) self->accept();
    });
    return;
  }
  ++ctx_.stats.connections_total;
  if (ctx_.connections.size() >= static_cast<std::size_t>(ctx_.options.limits.max_connections)) {
    ctx_.stats.rejected.add("too_many_connections");
    beast::error_code ignored;
    socket.close(ignored);
  } else {
    std::make_shared<HttpSession>(std::move(socket), ctx_)->run();
  }
  accept();
}

}  // namespace raymcl::web
