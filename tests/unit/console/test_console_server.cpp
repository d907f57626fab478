// The console's server over real sockets on the loopback: the token, bad requests, WebSocket
// streaming, clients that never read, the connection limit. The feed is the test's own
// ConsoleFeed (the server's only input), so what arrives can be checked exactly.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <sys/time.h>

#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <mutex>
#include <string>
#include <thread>

#include "eyecontact/console/server.hpp"
#include "eyecontact/console/snapshot.hpp"
#include "test_support/http_client.hpp"

namespace eyecontact::console {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

const std::string kToken = "feedfacefeedfacefeedfacefeedface";

class TestFeed final : public ConsoleFeed {
 public:
  bool poll(Nanos, std::string& snapshot, std::vector<std::string>& records) override {
    std::lock_guard lock(mutex_);
    ++polls_;
    snapshot = "{\"type\":\"snapshot\",\"n\":" + std::to_string(polls_) + "}";
    for (int i = 0; i < records_per_poll_; ++i)
      records.push_back("{\"t\":1,\"type\":\"state\",\"pad\":\"" + std::string(record_pad_, 'x') +
                        "\"}");
    return true;
  }
  const std::string& scene() const override { return scene_; }
  bool request_override(OverrideAction a, std::string*) override {
    (a == OverrideAction::kAbort ? aborts : nexts).fetch_add(1);
    return true;
  }
  void flood(int per_poll, std::size_t pad) {
    std::lock_guard lock(mutex_);
    records_per_poll_ = per_poll;
    record_pad_ = pad;
  }
  std::atomic<int> nexts{0}, aborts{0};

 private:
  std::mutex mutex_;
  std::uint64_t polls_ = 0;
  int records_per_poll_ = 0;
  std::size_t record_pad_ = 0;
  std::string scene_ = R"({"type":"scene","session":"T"})";
};

void receive_timeout(tcp::socket& s, int ms) {
  timeval tv{ms / 1000, (ms % 1000) * 1000};
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

tcp::socket connect_to(net::io_context& io, int port) {
  tcp::socket s(io);
  s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  receive_timeout(s, 5000);
  return s;
}

// Sends raw bytes, reads until the server closes (or 5 s pass).
std::string exchange(int port, const std::string& bytes) {
  return test_support::http_exchange(port, bytes);
}

int status_of(const std::string& response) { return test_support::http_status(response); }

std::string request(const std::string& method, const std::string& target,
                    const std::string& auth = {}, const std::string& body = {},
                    const std::string& type = "application/json") {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  if (!auth.empty()) r += "Authorization: " + auth + "\r\n";
  if (!body.empty() || method == "POST")
    r += "Content-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "\r\n" + body;
}

struct Fixture {
  explicit Fixture(ConsoleServerOptions o = {})
      : server(std::move(o), ConsoleApi(kToken, false), feed, console_page(), clock) {
    server.start();
  }
  SteadyClock clock;
  TestFeed feed;
  ConsoleServer server;
  int port() const { return server.port(); }
};

TEST(ConsoleServer, AnswersWithTheTokenOnly) {
  Fixture f;
  const std::string bearer = "Bearer " + kToken;
  for (const char* path : {"/", "/api/state", "/ws", "/x"})
    EXPECT_EQ(status_of(exchange(f.port(), request("GET", path))), 401) << path;
  EXPECT_EQ(status_of(exchange(f.port(), request("POST", "/api/override", "", R"({"action":"next"})"))), 401);
  const std::string page = exchange(f.port(), request("GET", "/?token=" + kToken));
  EXPECT_EQ(status_of(page), 200);
  EXPECT_NE(page.find("<canvas id=\"room\""), std::string::npos);
  EXPECT_NE(page.find("Referrer-Policy: no-referrer"), std::string::npos);
  std::this_thread::sleep_for(200ms);  // a snapshot has been polled
  const std::string state = exchange(f.port(), request("GET", "/api/state", bearer));
  ASSERT_EQ(status_of(state), 200);
  const auto j = nlohmann::json::parse(state.substr(state.find("\r\n\r\n") + 4));
  EXPECT_EQ(j["type"], "snapshot");
  EXPECT_EQ(j["scene"]["session"], "T");
  EXPECT_EQ(status_of(exchange(f.port(), request("POST", "/api/override", bearer, R"({"action":"abort"})"))), 200);
  EXPECT_EQ(f.feed.aborts.load(), 1);
  EXPECT_EQ(f.feed.nexts.load(), 0);
}

TEST(ConsoleServer, BadRequestsGet4xxOrAClosedSocketAndTheServerCarriesOn) {
  Fixture f;
  const std::string bearer = "Bearer " + kToken;
  EXPECT_EQ(status_of(exchange(f.port(), request("DELETE", "/api/state", bearer))), 405);
  EXPECT_EQ(status_of(exchange(f.port(), request("POST", "/api/override", bearer, "{nope"))), 400);
  EXPECT_EQ(status_of(exchange(f.port(), request("POST", "/api/override", bearer, R"({"action":"next"})", "text/plain"))), 415);
  // A body beyond the limit: 413 before it is read.
  const std::string huge = exchange(f.port(), request("POST", "/api/override", bearer, std::string(1 << 20, 'x')));
  EXPECT_EQ(status_of(huge), 413) << huge.substr(0, 200);
  // A header beyond the limit, bytes that are not HTTP, a request line cut off.
  EXPECT_EQ(status_of(exchange(f.port(), "GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n")), 431);
  EXPECT_EQ(status_of(exchange(f.port(), std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc", 9) + "\r\n\r\n")), 400);
  EXPECT_EQ(status_of(exchange(f.port(), "GET /api/state HTTP/1.1\r\nContent-Length: -5\r\n\r\n")), 400);
  const int cut = status_of(exchange(f.port(), "GET /api/st"));  // a request cut off
  EXPECT_TRUE(cut == 400 || cut == 0) << cut;
  EXPECT_EQ(f.feed.nexts.load(), 0);
  EXPECT_GE(f.server.stats().bad_requests, 6u);
  EXPECT_EQ(status_of(exchange(f.port(), request("GET", "/api/state", bearer))), 200);
}

TEST(ConsoleServer, StreamsTheSceneThenSnapshotsAtTenHertzOrMore) {
  Fixture f;
  net::io_context io;
  beast::websocket::stream<tcp::socket> ws(connect_to(io, f.port()));
  ws.handshake("127.0.0.1", "/ws?token=" + kToken);
  beast::flat_buffer b;
  ws.read(b);
  EXPECT_EQ(beast::buffers_to_string(b.data()), R"({"type":"scene","session":"T"})");
  b.consume(b.size());
  SteadyClock clock;
  const Nanos start = clock.now();
  int snapshots = 0;
  while (clock.now() - start < 1s) {
    ws.read(b);
    if (beast::buffers_to_string(b.data()).find("\"snapshot\"") != std::string::npos) ++snapshots;
    b.consume(b.size());
  }
  EXPECT_GE(snapshots, 10);
  EXPECT_LE(snapshots, 16);  // 12.5 Hz: one per poll, never a backlog
  ws.close(beast::websocket::close_code::normal);
}

TEST(ConsoleServer, AMalformedWebSocketFrameClosesThatClientOnly) {
  Fixture f;
  net::io_context io;
  tcp::socket s = connect_to(io, f.port());
  const std::string handshake = "GET /ws?token=" + kToken +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                                "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                "Sec-WebSocket-Version: 13\r\n\r\n";
  net::write(s, net::buffer(handshake));
  char buf[4096];
  beast::error_code ec;
  const std::size_t n = s.read_some(net::buffer(buf), ec);
  ASSERT_FALSE(ec);
  ASSERT_EQ(std::string(buf, n).rfind("HTTP/1.1 101", 0), 0u);
  // A client's frame must be masked; this one is not, and its reserved bits are set.
  net::write(s, net::buffer(std::string("\xf1\x05hello", 7)), ec);
  bool closed = false;
  for (int i = 0; i < 200 && !closed; ++i) {
    s.read_some(net::buffer(buf), ec);
    closed = ec == net::error::eof || ec == net::error::connection_reset;
    if (ec && !closed) break;  // the receive timeout: not closed
  }
  EXPECT_TRUE(closed);
  EXPECT_EQ(status_of(exchange(f.port(), request("GET", "/api/state", "Bearer " + kToken))), 200);
}

TEST(ConsoleServer, ClientsThatNeverReadAreDroppedAndOthersKeepReceiving) {
  ConsoleServerOptions o;
  o.client_queue_messages = 64;
  Fixture f(o);
  net::io_context io;
  std::vector<std::unique_ptr<beast::websocket::stream<tcp::socket>>> stalled;
  for (int i = 0; i < 3; ++i) {
    auto ws = std::make_unique<beast::websocket::stream<tcp::socket>>(connect_to(io, f.port()));
    // A small receive buffer: the kernel holds little of what the server sends.
    ws->next_layer().set_option(net::socket_base::receive_buffer_size(4096));
    ws->handshake("127.0.0.1", "/ws?token=" + kToken);
    stalled.push_back(std::move(ws));
  }
  beast::websocket::stream<tcp::socket> reader(connect_to(io, f.port()));
  reader.handshake("127.0.0.1", "/ws?token=" + kToken);
  f.feed.flood(20, 16 * 1024);  // 20 records of 16 KiB every 80 ms: 4 MB/s
  SteadyClock clock;
  const Nanos start = clock.now();
  beast::flat_buffer b;
  std::size_t received = 0;
  while (clock.now() - start < 3s && f.server.stats().dropped_clients < 3) {
    reader.read(b);
    received += b.size();
    b.consume(b.size());
  }
  EXPECT_EQ(f.server.stats().dropped_clients, 3u);
  EXPECT_GT(received, 0u);
  f.feed.flood(0, 0);
  // The reader is still served.
  for (int i = 0; i < 3; ++i) reader.read(b);
  EXPECT_GT(b.size(), 0u);
}

TEST(ConsoleServer, AClientWhoseSendsDoNotCompleteIsDroppedWithinItsStallTime) {
  ConsoleServerOptions o;
  o.client_stall = 300ms;
  Fixture f(o);
  net::io_context io;
  beast::websocket::stream<tcp::socket> stalled(connect_to(io, f.port()));
  stalled.next_layer().set_option(net::socket_base::receive_buffer_size(4096));
  stalled.handshake("127.0.0.1", "/ws?token=" + kToken);
  f.feed.flood(2, 64 * 1024);  // 128 KiB a poll: the socket buffers fill at once, the queue not
  SteadyClock clock;
  const Nanos start = clock.now();
  while (clock.now() - start < 5s && f.server.stats().dropped_clients == 0)
    std::this_thread::sleep_for(20ms);
  EXPECT_EQ(f.server.stats().dropped_clients, 1u);
  EXPECT_LT(clock.now() - start, 3s);
}

TEST(ConsoleServer, RefusesConnectionsBeyondItsLimit) {
  ConsoleServerOptions o;
  o.max_clients = 3;
  Fixture f(o);
  net::io_context io;
  std::vector<tcp::socket> held;
  for (int i = 0; i < 5; ++i) held.push_back(connect_to(io, f.port()));
  SteadyClock clock;
  const Nanos start = clock.now();
  while (clock.now() - start < 2s && f.server.stats().refused < 2)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(f.server.stats().refused, 2u);
  held.clear();  // they go; the server counts them out
  while (clock.now() - start < 4s && f.server.stats().clients > 0)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(f.server.stats().clients, 0u);
  EXPECT_EQ(status_of(exchange(f.port(), request("GET", "/api/state", "Bearer " + kToken))), 200);
}

TEST(ConsoleServer, APortInUseIsAnErrorNamingTheAddress) {
  Fixture f;
  ConsoleServerOptions o;
  o.port = f.port();
  TestFeed feed;
  SteadyClock clock;
  try {
    ConsoleServer second(o, ConsoleApi(kToken, false), feed, console_page(), clock);
    FAIL() << "bound twice";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(f.port())), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eyecontact::console
