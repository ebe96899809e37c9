#pragma once
/// \file net.hpp
/// Boost.Asio and Boost.Beast for raymcl-web, included in one place: Asio pulls in <netdb.h>,
/// whose NO_DATA macro would break fovis::update_t::NO_DATA in the LCM types included after it.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#ifdef NO_DATA
#undef NO_DATA
#endif
