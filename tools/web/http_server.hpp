#pragma once
/// \file http_server.hpp
/// The HTTP side of raymcl-web (Boost.Beast on one Asio thread): a listener that refuses
/// connections beyond --max-connections, and a session per connection that reads requests
/// with a header size cap and a deadline (--request-timeout, against slow senders), answers
/// them (http_routes) or hands the connection over to a WebSocket session.
#include <memory>
#include <optional>
#include <vector>

#include "net.hpp"
#include "server_context.hpp"

namespace raymcl::web {

class HttpSession : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, ServerContext& ctx);
  ~HttpSession() override;
  void run();
  void abort() override;

 private:
  void read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void write(boost::beast::http::response<boost::beast::http::string_body>&& response);
  void on_write(bool close, boost::beast::error_code ec, std::size_t bytes);
  void refuse(boost::beast::http::status status, const char* reason, const std::string& text);
  void linger();
  void drain();

  ServerContext& ctx_;
  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> parser_;
  std::shared_ptr<boost::beast::http::response<boost::beast::http::string_body>> response_;
  int requests_ = 0;
  std::vector<char> drain_buffer_;
  std::size_t drained_ = 0;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens; std::runtime_error("cannot listen on ADDR:PORT: why") when it cannot.
  Listener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint,
           ServerContext& ctx);
  unsigned short port() const { return acceptor_.local_endpoint().port(); }
  void run() { accept(); }
  void stop();

 private:
  void accept();
  void on_accept(boost::beast::error_code ec, boost::asio::ip::tcp::socket socket);

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer retry_;
  ServerContext& ctx_;
};

}  // namespace raymcl::web
