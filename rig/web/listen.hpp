// The listening socket of the monitor's servers (the panel, the Foxglove WebSocket): an IP
// literal and a port, bound with SO_REUSEADDR.
#pragma once

#include <boost/asio/ip/tcp.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace hil::web {

/// Why Listen failed: the address is not an IP literal, or the port cannot be bound or listened on.
struct ListenError {
  bool bad_address = false;  ///< true: the address; false: the port
  std::string message;       ///< names the address (and port) and the reason
};

/// Opens, binds and listens `acceptor` on `address`:`port` (0: any free port); no value on success.
inline std::optional<ListenError> Listen(boost::asio::ip::tcp::acceptor& acceptor, const std::string& address,
                                         std::uint16_t port) {
  namespace net = boost::asio;
  boost::system::error_code ec;
  const net::ip::address addr = net::ip::make_address(address, ec);
  if (ec) return ListenError{true, "'" + address + "' is not an IP address: " + ec.message()};
  const net::ip::tcp::endpoint ep(addr, port);
  acceptor.open(ep.protocol(), ec);
  if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(ep, ec);
  if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return ListenError{false, "cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message()};
  return std::nullopt;
}

}  // namespace hil::web
