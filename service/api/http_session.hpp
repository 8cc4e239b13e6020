#pragma once
// Internal to service/api (includes Boost.Asio): runs one accepted HTTP connection. Only server.cpp and
// http_session.cpp include this.

#include <boost/asio/ip/tcp.hpp>

#include "service/api/server_state.hpp"

namespace plumbline::service {

void start_http_session(boost::asio::ip::tcp::socket socket, ServerState& state);

}  // namespace plumbline::service
