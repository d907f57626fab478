#pragma once
// A bare HTTP client for the console's tests: raw bytes to 127.0.0.1:PORT, the whole response
// read until the server closes (or the receive timeout ends it), and the status it starts with.

#include <sys/socket.h>
#include <sys/time.h>

#include <string>

#include <boost/asio.hpp>

namespace eyecontact::test_support {

// Connects, sends `bytes`, closes the sending side, returns all that comes back; empty when the
// connection is refused.
inline std::string http_exchange(int port, const std::string& bytes, int timeout_s = 5) {
  namespace net = boost::asio;
  net::io_context io;
  net::ip::tcp::socket s(io);
  boost::system::error_code ec;
  s.connect({net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)}, ec);
  if (ec) return {};
  timeval tv{timeout_s, 0};
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  net::write(s, net::buffer(bytes), ec);
  s.shutdown(net::ip::tcp::socket::shutdown_send, ec);  // all sent: the server sees the end
  std::string out;
  char buf[8192];
  for (;;) {
    const std::size_t n = s.read_some(net::buffer(buf), ec);
    if (ec) break;
    out.append(buf, n);
  }
  return out;
}

// The status code of an HTTP/1.1 response, or 0 when it is none.
inline int http_status(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0 || response.size() < 12) return 0;
  return std::stoi(response.substr(9, 3));
}

}  // namespace eyecontact::test_support
