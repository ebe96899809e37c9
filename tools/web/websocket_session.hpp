#pragma once
/// \file websocket_session.hpp
/// One browser's WebSocket: reads its requests (size-capped, rate-limited, strictly parsed;
/// bad ones are answered, counted and skipped, a flood or a stalled reader is disconnected) and
/// writes what the hub sends it through its outbox, one message at a time.
#include <memory>

#include "net.hpp"
#include "outbox.hpp"
#include "rate_limiter.hpp"
#include "server_context.hpp"

namespace raymcl::web {

class WebSocketSession : public ClientSession,
                         public Connection,
                         public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(boost::beast::tcp_stream&& stream, ServerContext& ctx);
  ~WebSocketSession() override;

  /// Completes the upgrade of `request`, then attaches to the hub.
  void run(boost::beast::http::request<boost::beast::http::empty_body> request);

  // ClientSession
  void send(OutMessagePtr message) override;
  void set_rate(Stream stream, double rate_hz) override { outbox_.set_rate(stream, rate_hz); }
  void disconnect(const std::string& reason) override;
  std::int64_t bytes_sent() const override { return bytes_sent_; }
  std::int64_t messages_dropped() const override { return outbox_.dropped(); }
  bool too_slow(double now_s) const override;
  // Connection
  void abort() override;

 private:
  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void write_next();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void reply_error(const Refusal& why);

  ServerContext& ctx_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer read_buffer_;
  Outbox outbox_;
  OutMessagePtr in_flight_;
  bool writing_ = false;
  double write_started_s_ = 0.0;
  bool attached_ = false;
  bool closed_ = false;
  TokenBucket message_bucket_;
  int flood_drops_ = 0;
  std::int64_t bytes_sent_ = 0;
};

}  // namespace raymcl::web
