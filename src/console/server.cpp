#include "eyecontact/console/server.hpp"

#include <deque>
#include <optional>
#include <system_error>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>

namespace eyecontact::console {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace server_detail {

using Message = std::shared_ptr<const std::string>;

// Every connection, HTTP or WebSocket, for closing them all at stop and counting them.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual void close() = 0;
};

inline std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }
inline beast::string_view bsv(std::string_view s) { return {s.data(), s.size()}; }

}  // namespace server_detail
using server_detail::Connection;
using server_detail::Message;
using server_detail::sv;
using server_detail::bsv;

class ConsoleServer::Impl {
 public:
  Impl(ConsoleServerOptions options, ConsoleApi api, ConsoleFeed& feed, std::string_view page,
       const Clock& clock);

  void begin();        // console thread: accept, timer
  void close_all();    // console thread
  void accept();
  void on_timer();
  std::string state_json() const;
  void add(const std::shared_ptr<Connection>& c) { connections_.push_back(c); }
  std::size_t open_connections();

  class WsClient;
  void add_ws(const std::shared_ptr<WsClient>& c) { ws_.push_back(c); }
  void greet(WsClient& c);

  ConsoleServerOptions options_;
  ConsoleApi api_;
  ConsoleFeed& feed_;
  std::string_view page_;
  const Clock& clock_;
  net::io_context ioc_{1};
  tcp::acceptor acceptor_{ioc_};
  net::steady_timer timer_{ioc_};
  std::vector<std::weak_ptr<Connection>> connections_;
  std::vector<std::weak_ptr<WsClient>> ws_;
  // The session's story so far for a client that connects late: the last kHistory records that
  // are not one of the frequent types (body, ptu, head, truth, loop_stats).
  static constexpr std::size_t kHistory = 200;
  std::deque<Message> history_;
  Message latest_;       // the newest snapshot
  Message latest_image_;
  Message scene_;
  std::string snapshot_scratch_;
  std::vector<std::string> records_scratch_;
  std::string image_scratch_;
  Nanos next_image_{0};
  bool stopping_ = false;

  std::atomic<std::uint64_t> connections_total_{0}, refused_{0}, requests_{0}, bad_requests_{0},
      websockets_{0}, dropped_{0}, overrides_{0};
  std::atomic<std::size_t> open_{0};
};

namespace {

// One HTTP connection: requests read one at a time (keep-alive), each decided by ConsoleApi.
class HttpSession final : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ConsoleServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}
  ~HttpSession() override { server_.open_.fetch_sub(1, std::memory_order_relaxed); }

  void run() { read(); }
  void close() override {
    beast::error_code ec;
    stream_.socket().close(ec);
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(kMaxHeaderBytes));
    parser_->body_limit(kMaxBodyBytes);
    stream_.expires_after(server_.options_.http_idle);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       self->on_read(ec);
                     });
  }

  void on_read(beast::error_code ec);
  void answer(int status, std::string body, std::string_view content_type, bool keep_alive,
              std::string_view allow = {});
  void on_written(beast::error_code ec, bool keep_alive) {
    if (ec || !keep_alive || server_.stopping_) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    read();
  }

  beast::tcp_stream stream_;
  ConsoleServer::Impl& server_;
  beast::flat_buffer buffer_{kMaxHeaderBytes + kMaxBodyBytes};
  std::optional<http::request_parser<http::string_body>> parser_;
  http::response<http::string_body> response_;
};

}  // namespace

// One WebSocket client: a slot for the newest snapshot (and image), a bounded record queue.
class ConsoleServer::Impl::WsClient final : public Connection,
                                            public std::enable_shared_from_this<WsClient> {
 public:
  WsClient(beast::tcp_stream&& stream, ConsoleServer::Impl& server)
      : ws_(std::move(stream)), server_(server) {}
  ~WsClient() override { server_.open_.fetch_sub(1, std::memory_order_relaxed); }

  void run(http::request<http::string_body> request) {
    request_ = std::move(request);
    beast::get_lowest_layer(ws_).expires_never();
    // A small kernel send buffer: what a client does not read stays in its bounded queue here
    // (and it is found out within seconds), not in megabytes of socket memory.
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(net::socket_base::send_buffer_size(64 * 1024),
                                                     ignored);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(4096);  // the page sends nothing; a client that floods is closed
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->server_.websockets_.fetch_add(1, std::memory_order_relaxed);
      self->server_.add_ws(self);
      self->server_.greet(*self);
      self->read();
    });
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }
  bool closed() const { return closed_; }
  // A send in flight for longer than client_stall: the client has stopped reading.
  bool stalled(Nanos now) const { return writing_ && now - write_started_ > server_.options_.client_stall; }
  void drop() {
    server_.dropped_.fetch_add(1, std::memory_order_relaxed);
    records_.clear();
    snapshot_.reset();
    image_.reset();
    queued_bytes_ = 0;
    close();
  }

  void send_snapshot(const Message& m) {
    snapshot_ = m;
    write_next();
  }
  void send_image(const Message& m) {
    image_ = m;
    write_next();
  }
  void send_record(const Message& m) {
    if (closed_) return;
    if (records_.size() >= server_.options_.client_queue_messages ||
        queued_bytes_ + m->size() > server_.options_.client_queue_bytes) {
      drop();  // it does not read (or not fast enough): its memory freed at once
      return;
    }
    queued_bytes_ += m->size();
    records_.push_back(m);
    write_next();
  }

 private:
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->close();
        return;
      }
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  void write_next() {
    if (writing_ || closed_) return;
    bool binary = false;
    if (snapshot_) {
      out_ = std::move(snapshot_);
      snapshot_.reset();
    } else if (!records_.empty()) {
      out_ = std::move(records_.front());
      records_.pop_front();
      queued_bytes_ -= out_->size();
    } else if (image_) {
      out_ = std::move(image_);
      image_.reset();
      binary = true;
    } else {
      return;
    }
    writing_ = true;
    write_started_ = server_.clock_.now();
    ws_.binary(binary);
    ws_.async_write(net::buffer(*out_), [self = shared_from_this()](beast::error_code ec,
                                                                    std::size_t) {
      self->writing_ = false;
      self->out_.reset();
      if (ec) {
        self->close();
        return;
      }
      self->write_next();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  ConsoleServer::Impl& server_;
  http::request<http::string_body> request_;  // the upgrade, alive until it is answered
  beast::flat_buffer in_;
  Message snapshot_, image_, out_;
  std::deque<Message> records_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  Nanos write_started_{0};
  bool closed_ = false;
};

namespace {

void HttpSession::on_read(beast::error_code ec) {
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == net::error::operation_aborted || ec == net::error::connection_reset ||
      ec == net::error::eof || server_.stopping_) {
    close();
    return;
  }
  if (ec) {
    server_.bad_requests_.fetch_add(1, std::memory_order_relaxed);
    const int status = ec == http::error::body_limit     ? 413
                       : ec == http::error::header_limit ? 431
                                                         : 400;
    answer(status,
           fmt::format("{{\"error\":\"{}\"}}",
                       status == 413   ? "the body is too large (at most 4096 bytes)"
                       : status == 431 ? "the header is too large (at most 8192 bytes)"
                                       : "malformed HTTP request"),
           "application/json", /*keep_alive=*/false);
    return;
  }
  auto& req = parser_->get();
  ApiRequest r;
  r.method = sv(req.method_string());
  r.target = sv(req.target());
  r.authorization = sv(req[http::field::authorization]);
  r.content_type = sv(req[http::field::content_type]);
  r.websocket_upgrade = websocket::is_upgrade(req);
  r.body = req.body();
  const ApiDecision d = server_.api_.decide(r);
  const bool keep = req.keep_alive();
  switch (d.route) {
    case Route::kError:
      server_.bad_requests_.fetch_add(1, std::memory_order_relaxed);
      answer(d.status, d.error, "application/json", keep && d.status != 401, d.allow);
      return;
    case Route::kPage:
      answer(200, req.method() == http::verb::head ? std::string() : std::string(server_.page_),
             "text/html; charset=utf-8", keep);
      return;
    case Route::kState:
      answer(200, server_.state_json(), "application/json", keep);
      return;
    case Route::kOverride: {
      std::string why;
      if (server_.feed_.request_override(*d.override_action, &why)) {
        server_.overrides_.fetch_add(1, std::memory_order_relaxed);
        answer(200, fmt::format("{{\"ok\":true,\"action\":\"{}\"}}", to_string(*d.override_action)),
               "application/json", keep);
      } else {
        answer(409, fmt::format("{{\"error\":\"{}\"}}", why), "application/json", keep);
      }
      return;
    }
    case Route::kReplay: {
      std::string why;
      if (server_.feed_.replay_control(*d.replay, server_.clock_.now(), &why))
        answer(200, "{\"ok\":true}", "application/json", keep);
      else
        answer(409, fmt::format("{{\"error\":\"{}\"}}", why), "application/json", keep);
      return;
    }
    case Route::kWebSocket: {
      server_.requests_.fetch_add(1, std::memory_order_relaxed);
      server_.open_.fetch_add(1, std::memory_order_relaxed);
      auto client = std::make_shared<ConsoleServer::Impl::WsClient>(std::move(stream_), server_);
      server_.add(client);
      client->run(parser_->release());
      return;
    }
  }
}

void HttpSession::answer(int status, std::string body, std::string_view content_type,
                         bool keep_alive, std::string_view allow) {
  server_.requests_.fetch_add(1, std::memory_order_relaxed);
  const bool head = parser_ && parser_->is_header_done() && parser_->get().method() == http::verb::head;
  const std::size_t length = head ? server_.page_.size() : body.size();
  response_ = {};
  response_.version(11);
  response_.result(static_cast<http::status>(status));
  response_.set(http::field::server, "eyecontactd-console");
  response_.set(http::field::content_type, bsv(content_type));
  response_.set(http::field::cache_control, "no-store");
  // The page carries the token in its URL: it must not leak through a Referer, be framed by
  // another site (clickjacking the buttons) or load anything from elsewhere.
  response_.set("Referrer-Policy", "no-referrer");
  response_.set("X-Frame-Options", "DENY");
  response_.set("X-Content-Type-Options", "nosniff");
  response_.set("Content-Security-Policy",
                "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                "img-src data:; connect-src 'self'; frame-ancestors 'none'");
  if (status == 401) response_.set(http::field::www_authenticate, "Bearer");
  if (!allow.empty()) response_.set(http::field::allow, bsv(allow));
  response_.keep_alive(keep_alive);
  response_.body() = std::move(body);
  response_.content_length(length);
  http::async_write(stream_, response_,
                    [self = shared_from_this(), keep_alive](beast::error_code ec, std::size_t) {
                      self->on_written(ec, keep_alive);
                    });
}

}  // namespace

ConsoleServer::Impl::Impl(ConsoleServerOptions options, ConsoleApi api, ConsoleFeed& feed,
                          std::string_view page, const Clock& clock)
    : options_(std::move(options)), api_(std::move(api)), feed_(feed), page_(page), clock_(clock) {
  beast::error_code ec;
  const net::ip::address address = net::ip::make_address(options_.address, ec);
  auto fail = [&](const beast::error_code& e, const char* what) {
    throw std::system_error(e, fmt::format("console: cannot {} {}:{}", what, options_.address,
                                           options_.port));
  };
  if (ec) fail(ec, "use the address");
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options_.port));
  acceptor_.open(endpoint.protocol(), ec);
  if (ec) fail(ec, "open a socket for");
  acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  acceptor_.bind(endpoint, ec);
  if (ec) fail(ec, "listen on");
  acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) fail(ec, "listen on");
  scene_ = std::make_shared<const std::string>(feed_.scene());
}

void ConsoleServer::Impl::begin() {
  accept();
  on_timer();
}

std::size_t ConsoleServer::Impl::open_connections() {
  return open_.load(std::memory_order_relaxed);
}

void ConsoleServer::Impl::accept() {
  acceptor_.async_accept(ioc_, [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == net::error::operation_aborted || stopping_) return;
      accept();  // EMFILE and the like: try the next one
      return;
    }
    connections_total_.fetch_add(1, std::memory_order_relaxed);
    if (open_connections() >= options_.max_clients) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      beast::error_code ignored;
      socket.close(ignored);
    } else {
      open_.fetch_add(1, std::memory_order_relaxed);
      auto session = std::make_shared<HttpSession>(std::move(socket), *this);
      add(session);
      session->run();
    }
    accept();
  });
}

namespace {
bool frequent_record(const std::string& r) {
  // Records begin {"t":…,"type":"…" (core/record.hpp); look only at the first bytes.
  const std::string_view head(r.data(), std::min<std::size_t>(r.size(), 48));
  for (const std::string_view t : {"\"type\":\"body\"", "\"type\":\"ptu\"", "\"type\":\"head\"",
                                   "\"type\":\"truth\"", "\"type\":\"loop_stats\""})
    if (head.find(t) != std::string_view::npos) return true;
  return false;
}
}  // namespace

void ConsoleServer::Impl::greet(WsClient& c) {
  c.send_record(scene_);
  for (const Message& m : history_) c.send_record(m);
  if (latest_) c.send_snapshot(latest_);
}

void ConsoleServer::Impl::on_timer() {
  if (stopping_) return;
  const Nanos now = clock_.now();
  records_scratch_.clear();
  bool fresh = false;
  try {
    fresh = feed_.poll(now, snapshot_scratch_, records_scratch_);
  } catch (const std::exception&) {
    // A feed that cannot make this snapshot (out of memory, a record it cannot render) sends
    // nothing this time; the timer runs on.
    fresh = false;
  }
  // Drop the clients that have stopped reading; forget the ones that have gone.
  for (const auto& w : ws_)
    if (const auto c = w.lock(); c && !c->closed() && c->stalled(now)) c->drop();
  std::erase_if(ws_, [](const std::weak_ptr<WsClient>& w) {
    const auto c = w.lock();
    return !c || c->closed();
  });
  std::erase_if(connections_, [](const std::weak_ptr<Connection>& w) { return w.expired(); });
  for (std::string& r : records_scratch_) {
    const Message m = std::make_shared<const std::string>(std::move(r));
    if (m->rfind("{\"type\":\"reset\"", 0) == 0) {
      history_.clear();  // a replay's seek: the story starts again (and so do the clients')
    } else if (!frequent_record(*m)) {
      history_.push_back(m);
      if (history_.size() > kHistory) history_.pop_front();
    }
    for (const auto& w : ws_)
      if (const auto c = w.lock()) c->send_record(m);
  }
  if (fresh) {
    latest_ = std::make_shared<const std::string>(snapshot_scratch_);
    for (const auto& w : ws_)
      if (const auto c = w.lock()) c->send_snapshot(latest_);
  }
  if (now >= next_image_) {
    next_image_ = now + options_.image_period;
    bool image = false;
    try {
      image = feed_.eye_image(image_scratch_);
    } catch (const std::exception&) {
      image = false;
    }
    if (image) {
      latest_image_ = std::make_shared<const std::string>(image_scratch_);
      for (const auto& w : ws_)
        if (const auto c = w.lock()) c->send_image(latest_image_);
    }
  }
  timer_.expires_after(std::chrono::nanoseconds(options_.poll_period));
  timer_.async_wait([this](beast::error_code ec) {
    if (!ec) on_timer();
  });
}

std::string ConsoleServer::Impl::state_json() const {
  if (!latest_) return fmt::format("{{\"type\":\"snapshot\",\"t_s\":null,\"scene\":{}}}", *scene_);
  std::string s = *latest_;
  if (!s.empty() && s.back() == '}') {
    s.pop_back();
    s += ",\"scene\":";
    s += *scene_;
    s += '}';
  }
  return s;
}

void ConsoleServer::Impl::close_all() {
  stopping_ = true;
  beast::error_code ec;
  acceptor_.close(ec);
  timer_.cancel();
  for (const auto& w : connections_)
    if (const auto c = w.lock()) c->close();
}

ConsoleServer::ConsoleServer(ConsoleServerOptions options, ConsoleApi api, ConsoleFeed& feed,
                             std::string_view page, const Clock& clock)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(api), feed, page, clock)) {
  port_ = impl_->acceptor_.local_endpoint().port();
}

ConsoleServer::~ConsoleServer() {
  stop();
  // The handlers still pending (aborted by close_all) run here, on this thread, while every
  // member they touch is alive; none starts another operation.
  impl_->close_all();
  impl_->ioc_.restart();
  while (impl_->ioc_.poll() > 0) {
  }
}

void ConsoleServer::start() {
  if (started_) return;
  started_ = true;
  net::post(impl_->ioc_, [this] { impl_->begin(); });
  thread_ = std::thread([this] {
    for (;;) {
      try {
        impl_->ioc_.run();
        return;
      } catch (const std::exception&) {
        // A handler threw (out of memory, a bug): the server carries on with the next one.
      }
    }
  });
}

void ConsoleServer::stop() {
  if (!started_) return;
  started_ = false;
  net::post(impl_->ioc_, [this] {
    impl_->close_all();
    impl_->ioc_.stop();
  });
  if (thread_.joinable()) thread_.join();
}

std::string ConsoleServer::url() const {
  return fmt::format("http://{}:{}/?token={}", impl_->options_.address, port_, impl_->api_.token());
}

ConsoleServerStats ConsoleServer::stats() const {
  ConsoleServerStats s;
  s.connections = impl_->connections_total_.load(std::memory_order_relaxed);
  s.refused = impl_->refused_.load(std::memory_order_relaxed);
  s.requests = impl_->requests_.load(std::memory_order_relaxed);
  s.bad_requests = impl_->bad_requests_.load(std::memory_order_relaxed);
  s.websockets = impl_->websockets_.load(std::memory_order_relaxed);
  s.dropped_clients = impl_->dropped_.load(std::memory_order_relaxed);
  s.overrides = impl_->overrides_.load(std::memory_order_relaxed);
  s.clients = impl_->open_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace eyecontact::console
