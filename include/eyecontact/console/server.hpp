#pragma once
// The operator console's server: HTTP and WebSocket (Boost.Beast on Asio) on one thread of its
// own. It never touches the 30 Hz tick: what it shows comes from a ConsoleFeed, which takes the
// loop's newest snapshot and the records as written through lock-free hand-offs (a live
// session, runtime/console_feed.hpp) or from a recorded session (console/replay.hpp).
//
// Bounded everywhere: at most max_clients connections (more are closed at once); a request's
// header and body are limited (console/http_api.hpp); an idle HTTP connection is closed after
// 15 s; every WebSocket client has one slot for the newest snapshot (a newer one replaces an
// unsent one) and a queue of at most client_queue_messages records and client_queue_bytes
// bytes; a client whose queue overflows, or whose send has not completed for client_stall — one
// that does not read — is dropped.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "eyecontact/console/http_api.hpp"
#include "eyecontact/core/clock.hpp"

namespace eyecontact::console {

// Where the server's messages come from. Every call is on the console thread.
class ConsoleFeed {
 public:
  virtual ~ConsoleFeed() = default;
  // What happened since the last call: `snapshot` set to the newest snapshot's JSON and true
  // returned when there is a new one; the records written since appended to `records` (each one
  // JSON object text).
  virtual bool poll(Nanos now, std::string& snapshot, std::vector<std::string>& records) = 0;
  // The scene (console/snapshot.hpp: scene_json), sent first to every WebSocket client.
  virtual const std::string& scene() const = 0;
  // POST /api/override. False (and *why) when it cannot be taken: the server answers 409.
  virtual bool request_override(OverrideAction action, std::string* why) = 0;
  // POST /api/replay. False (and *why) when this feed is not a replay or cannot do it.
  virtual bool replay_control(const ReplayControl& control, Nanos now, std::string* why) {
    (void)control;
    (void)now;
    if (why) *why = "this session is live, not a replay";
    return false;
  }
  // The eye display's newest image as a binary WebSocket message (docs/console.md), when there
  // is a new one since the last call; the server asks at most `image_period` apart.
  virtual bool eye_image(std::string& message) {
    (void)message;
    return false;
  }
};

struct ConsoleServerOptions {
  std::string address = "127.0.0.1";
  int port = 0;  // 0: any free port (port() says which)
  std::size_t max_clients = 32;
  Nanos poll_period = std::chrono::milliseconds(80);     // snapshots at 12.5 Hz
  Nanos image_period = std::chrono::milliseconds(250);   // the eyes at 4 Hz
  std::size_t client_queue_messages = 512;
  std::size_t client_queue_bytes = 4u << 20;
  Nanos http_idle = std::chrono::seconds(15);
  // A WebSocket client whose send has not completed for this long has stopped reading: dropped.
  Nanos client_stall = std::chrono::seconds(5);
};

struct ConsoleServerStats {
  std::uint64_t connections = 0;      // accepted
  std::uint64_t refused = 0;          // closed at once: max_clients reached
  std::uint64_t requests = 0;         // HTTP requests answered
  std::uint64_t bad_requests = 0;     // answered with 4xx, or closed for a malformed request
  std::uint64_t websockets = 0;       // upgraded
  std::uint64_t dropped_clients = 0;  // WebSocket clients dropped for not reading
  std::uint64_t overrides = 0;        // POST /api/override taken
  std::size_t clients = 0;            // connections open now
};

class ConsoleServer {
 public:
  // Binds and listens at once (throws std::system_error naming the address when it cannot);
  // serving starts with start(). `page`: the HTML of GET / (static storage).
  ConsoleServer(ConsoleServerOptions options, ConsoleApi api, ConsoleFeed& feed,
                std::string_view page, const Clock& clock);
  ~ConsoleServer();
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  void start();  // the console thread
  void stop();   // closes every connection, joins; idempotent

  int port() const { return port_; }
  // http://ADDRESS:PORT/?token=TOKEN (0.0.0.0 is shown as it is: the operator knows the host).
  std::string url() const;
  ConsoleServerStats stats() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  int port_ = 0;
  bool started_ = false;
};

// The page (src/console/page/index.html, compiled in by cmake/EmbedText.cmake).
extern const std::string_view kConsolePage;
inline std::string_view console_page() { return kConsolePage; }

}  // namespace eyecontact::console
