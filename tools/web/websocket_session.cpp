#include "websocket_session.hpp"

#include "client_command.hpp"
#include "view_messages.hpp"

namespace raymcl::web {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace http = beast::http;

WebSocketSession::WebSocketSession(beast::tcp_stream&& stream, ServerContext& ctx)
    : ctx_(ctx),
      ws_(std::move(stream)),
      outbox_(ctx.hub.outbox_limits()),
      message_bucket_(ctx.options.limits.client_messages_hz,
                      2.0 * ctx.options.limits.client_messages_hz) {
  ctx_.connections.add(this);
}

WebSocketSession::~WebSocketSession() {
  if (attached_) {
    ctx_.hub.detach(*this);
    --ctx_.stats.clients_open;
  }
  ctx_.connections.remove(this);
}

void WebSocketSession::run(http::request<http::empty_body> request) {
  // The WebSocket keeps its own timeouts: a handshake must finish in 30 s, and a peer that
  // answers no ping for 30 s is gone.
  beast::get_lowest_layer(ws_).expires_never();
  auto timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeout.idle_timeout = std::chrono::seconds(30);
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "raymcl-web"); }));
  ws_.read_message_max(ctx_.options.limits.max_client_message_bytes);
  ws_.async_accept(request,
                   beast::bind_front_handler(&WebSocketSession::on_accept, shared_from_this()));
}

void WebSocketSession::on_accept(beast::error_code ec) {
  if (ec || closed_) {
    if (ec) ctx_.stats.rejected.add("bad_handshake");
    return;
  }
  attached_ = true;
  ++ctx_.stats.clients_open;
  ++ctx_.stats.clients_total;
  ctx_.hub.attach(*this);
  read();
}

void WebSocketSession::read() {
  ws_.async_read(read_buffer_,
                 beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this()));
}

void WebSocketSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    if (ec == websocket::error::message_too_big)
      ctx_.stats.rejected.add("message_too_large");
    else if (ec == websocket::condition::protocol_violation)
      ctx_.stats.rejected.add("bad_frame");
    else if (ec == beast::error::timeout)
      ctx_.stats.rejected.add("client_timeout");
    closed_ = true;
    return;  // The session ends when its last operation does.
  }
  ++ctx_.stats.client_messages;
  const std::string text = beast::buffers_to_string(read_buffer_.data());
  const bool is_text = ws_.got_text();
  read_buffer_.consume(read_buffer_.size());
  if (!message_bucket_.take(steady_seconds())) {
    // No reply: answering a flood would be one.
    ctx_.stats.rejected.add("flood");
    if (++flood_drops_ > ctx_.options.limits.flood_close_after) return disconnect("flood_closed");
    return read();
  }
  Refusal why;
  if (!is_text) {
    reply_error({"binary_message", "the server takes JSON text messages only"});
  } else if (auto command = parse_client_command(text, why)) {
    ctx_.hub.handle(*this, *command);
  } else {
    reply_error(why);
  }
  if (!closed_) read();
}

void WebSocketSession::reply_error(const Refusal& why) {
  ctx_.stats.rejected.add(why.reason);
  send(make_message(Stream::kControl, reply_json("error", false, why.reason + ": " + why.message)));
}

void WebSocketSession::send(OutMessagePtr message) {
  if (closed_) return;
  const Outbox::Offer offer = outbox_.offer(std::move(message), steady_seconds());
  if (offer != Outbox::Offer::kQueued) ++ctx_.stats.messages_dropped;
  write_next();
}

void WebSocketSession::write_next() {
  if (writing_ || closed_ || outbox_.empty()) return;
  writing_ = true;
  write_started_s_ = steady_seconds();
  in_flight_ = outbox_.pop();
  ws_.text(!in_flight_->binary);
  ws_.async_write(boost::asio::buffer(in_flight_->payload),
                  beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this()));
}

void WebSocketSession::on_write(beast::error_code ec, std::size_t bytes) {
  writing_ = false;
  in_flight_.reset();
  if (ec) {
    closed_ = true;
    return;
  }
  bytes_sent_ += static_cast<std::int64_t>(bytes);
  ctx_.stats.bytes_sent += static_cast<std::int64_t>(bytes);
  ++ctx_.stats.messages_sent;
  write_next();
}

bool WebSocketSession::too_slow(double now_s) const {
  return outbox_.overflowed() ||
         (writing_ && now_s - write_started_s_ > ctx_.options.limits.write_timeout_s);
}

void WebSocketSession::disconnect(const std::string& reason) {
  if (reason != "shutdown") ctx_.stats.rejected.add(reason);
  abort();
}

void WebSocketSession::abort() {
  if (closed_ && !beast::get_lowest_layer(ws_).socket().is_open()) return;
  closed_ = true;
  beast::error_code ec;
  beast::get_lowest_layer(ws_).socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  beast::get_lowest_layer(ws_).socket().close(ec);
}

}  // namespace raymcl::web
