// `eyecontact replay SESSION_DIR --console [ADDR:]PORT`: the operator console's page over a
// recorded session (docs/console.md): play, pause, seek and speed in the browser. Runs until
// SIGINT / SIGTERM. Exit 0 ok, 1 the session cannot be read, 2 bad command line, 73 the console
// cannot listen.

#include <atomic>
#include <filesystem>
#include <iostream>

#include "eyecontact/console/http_api.hpp"
#include "eyecontact/console/replay.hpp"
#include "eyecontact/console/server.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/tracking/body_tracker_params.hpp"
#include "eyecontact/tracking/scan_points.hpp"
#include "registry.hpp"

namespace {

struct ReplayOptions {
  std::string dir;
  std::string console = "127.0.0.1:0";
  double start_s = 0.0;
  double speed = 1.0;
  bool paused = false;
};

int run_replay(const ReplayOptions& o) {
  namespace fs = std::filesystem;
  using namespace eyecontact;
  const char* me = "eyecontact replay";
  console::ReplayTimeline timeline;
  try {
    timeline = console::ReplayTimeline::load(o.dir);
  } catch (const std::exception& e) {
    std::cerr << me << ": " << e.what() << "\n";
    return 1;
  }
  if (timeline.records().empty()) {
    std::cerr << me << ": " << (fs::path(o.dir) / "events.jsonl").string()
              << " holds no records\n";
    return 1;
  }
  // The room and the devices' poses from the session's own config.yaml (its defaults when the
  // folder has none or it does not parse).
  Config config;
  const fs::path config_file = fs::path(o.dir) / "config.yaml";
  if (fs::exists(config_file)) {
    try {
      config = load_config_file(config_file.string());
    } catch (const ConfigError& e) {
      std::cerr << me << ": " << config_file.string()
                << " does not parse; the room is drawn on the defaults:\n" << e.what() << "\n";
    }
  }
  const std::optional<ConsoleBind> bind = parse_console_bind(o.console);
  const console::ConsoleScene scene = console::scene_from_config(
      config, timeline.sim(), timeline.session(), timeline.condition());
  const std::size_t records = timeline.records().size(), skipped = timeline.skipped_lines();
  const double duration = timeline.duration_s();
  std::string scans_note;
  console::ReplayScans scans = console::ReplayScans::load(
      o.dir, timeline.clock_origin_ns(), LaserGeometry::from(BodyTrackerParams::from_config(config)),
      &scans_note);
  console::ReplayFeed feed(std::move(timeline), scene, std::move(scans));
  SteadyClock clock;
  console::ReplayControl start;
  start.t_s = o.start_s;
  start.speed = o.speed;
  start.playing = !o.paused;
  feed.replay_control(start, clock.now(), nullptr);
  std::unique_ptr<console::ConsoleServer> server;
  try {
    console::ConsoleServerOptions so;
    so.address = bind->address;
    so.port = bind->port;
    server = std::make_unique<console::ConsoleServer>(
        so, console::ConsoleApi(console::random_token(), /*replay=*/true), feed,
        console::console_page(), clock);
  } catch (const std::exception& e) {
    std::cerr << me << ": --console " << o.console << ": " << e.what() << "\n";
    return kExitCantCreate;
  }
  const eyecontact::apps::StopSignals stop_signals;
  server->start();
  std::cerr << me << ": " << o.dir << ": " << records << " records over " << duration << " s"
            << (skipped ? ", " + std::to_string(skipped) + " lines skipped (not whole records)" : "")
            << "; " << scans_note << "\n"
            << me << ": console: " << server->url() << "\n";
  while (!stop_signals.stopped()) clock.sleep_until(clock.now() + std::chrono::milliseconds(100));
  server->stop();
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_replay) {
  static ReplayOptions o;
  auto* cmd = root.add_subcommand(
      "replay", "the operator console over a recorded session: play, pause, seek in a browser");
  cmd->add_option("SESSION_DIR", o.dir, "a session folder (events.jsonl; config.yaml for the room)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--console", o.console,
                  "serve the console on [ADDR:]PORT (127.0.0.1 unless ADDR is given; PORT 0: any "
                  "free port; default 127.0.0.1:0); the URL with its token goes to stderr")
      ->check(CLI::Validator(
          [](const std::string& s) {
            return eyecontact::parse_console_bind(s) ? std::string{}
                                                     : eyecontact::check_console_bind(s);
          },
          ""))
      ->type_name("[ADDR:]PORT");
  cmd->add_option("--start", o.start_s, "session time to start at, seconds")
      ->check(CLI::Range(0.0, 1e9))
      ->type_name("SECONDS");
  cmd->add_option("--speed", o.speed, "playback speed, times real time (0.1-20)")
      ->check(CLI::Range(0.1, 20.0));
  cmd->add_flag("--paused", o.paused, "start paused");
  cmd->footer(
      "\nRuns until Ctrl-C (SIGINT) or SIGTERM. The page is the live console's (docs/console.md) "
      "with play/pause, seek and speed instead of Next/Abort. A truncated events.jsonl (a session "
      "that was killed) replays up to its last whole record.\n"
      "Exit codes: 0 ok; 1 the session cannot be read; 2 bad command line; 73 the console cannot "
      "listen.");
  cmd->callback([&ctx] { ctx.exit_code = run_replay(o); });
}
