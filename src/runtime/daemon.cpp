#include "eyecontact/runtime/daemon.hpp"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

#include "eyecontact/console/server.hpp"
#include "eyecontact/console/snapshot.hpp"
#include "eyecontact/runtime/console_feed.hpp"
#include "eyecontact/ros2/bridge.hpp"

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/core/logging.hpp"
#include "eyecontact/core/record_writer.hpp"
#include "eyecontact/core/sha256.hpp"
#include "eyecontact/core/version.hpp"
#include "eyecontact/behaviour/method_table.hpp"
#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/devices/ptu/driver.hpp"
#include "eyecontact/media/media.hpp"
#include "eyecontact/output/eye_display.hpp"
#include "eyecontact/output/speaker.hpp"
#include "eyecontact/runtime/behaviour_shell.hpp"
#include "eyecontact/runtime/daemon_tick.hpp"
#include "eyecontact/runtime/rig.hpp"
#include "eyecontact/runtime/pipeline.hpp"
#include "eyecontact/runtime/realtime.hpp"
#include "eyecontact/runtime/session.hpp"
#include "eyecontact/runtime/signals.hpp"
#include "eyecontact/runtime/systemd_notify.hpp"
#include "eyecontact/runtime/tick_loop.hpp"
#include "eyecontact/tracking/ellipse_body_tracker.hpp"

namespace eyecontact {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

Config effective_config(const DaemonOptions& o, std::string* source_name) {
  Config c;
  std::string source;
  if (o.parsed_config) {
    c = *o.parsed_config;
    source = o.config_path ? *o.config_path
                           : std::string(o.sim ? embedded::kSimName : embedded::kRobotName);
  } else if (o.config_path) {
    source = *o.config_path;
    c = load_config_file(source);
  } else if (o.sim) {
    source = std::string(embedded::kSimName);
    c = parse_config(embedded::kSimYaml, source);
  } else {
    source = std::string(embedded::kRobotName);
    c = parse_config(embedded::kRobotYaml, source);
  }
  if (o.condition) c.session.condition = *o.condition;
  if (o.participant) c.session.participant = *o.participant;
  if (o.log_dir) {
    c.session.log_dir = *o.log_dir;
  } else if (const char* logs = std::getenv("LOGS_DIRECTORY"); logs && *logs && !o.sim) {
    // systemd's LogsDirectory= (may list several, separated by ':'; the first is ours).
    std::string first(logs);
    c.session.log_dir = first.substr(0, first.find(':'));
  }
  if (o.duration_s) c.session.duration_s = *o.duration_s;
  if (o.capture) c.devices.capture = *o.capture;
  if (o.seed) c.sim.seed = *o.seed;
  if (o.situation) c.sim.situation = *o.situation;
  // Device overrides. eyecontactd's command line has checked them already (exit 2); checked
  // again here, as the config reader checks a file, for any other caller.
  std::vector<ConfigIssue> issues;
  auto check = [&](const char* flag, const char* key, const std::string& value, std::string why) {
    if (!why.empty())
      issues.push_back({"command line", 0, 0, key, fmt::format("{} '{}': {}", flag, value, why)});
  };
  if (o.laser_port) check("--laser-port", "devices.laser.port", *o.laser_port,
                          check_device_port(*o.laser_port));
  if (o.ptu_port) check("--ptu-port", "devices.ptu.port", *o.ptu_port,
                        check_device_port(*o.ptu_port));
  if (o.camera && o.sim)
    check("--camera", "sim.camera", *o.camera,
          *o.camera == "rendered" || *o.camera == "model"
              ? ""
              : "with --sim: allowed: rendered (the participant's head drawn, the real HDTM and "
                "FDM on the images), model (pose-level)");
  else if (o.camera)
    check("--camera", "vision.camera.device", *o.camera,
          o.camera->empty()            ? "must not be empty"
          : *o.camera == "rendered"    ? "rendered is the simulated lab's camera: give --sim"
                                       : "");
  if (o.head_udp_port)
    check("--head-udp", "vision.udp.port", std::to_string(*o.head_udp_port),
          *o.head_udp_port < 1 || *o.head_udp_port > 65535 ? "allowed: 1-65535" : "");
  if (o.console) check("--console", "console.bind", *o.console, check_console_bind(*o.console));
  if (o.camera && o.head_udp_port)
    check("--camera", "vision.source", *o.camera, "give --camera or --head-udp, not both");
  if (!issues.empty()) throw ConfigError(std::move(issues));
  if (o.laser_port) c.devices.laser.port = *o.laser_port;
  if (o.ptu_port) c.devices.ptu.port = *o.ptu_port;
  if (o.camera && o.sim) {
    c.sim.camera = *o.camera == "rendered" ? SimCamera::kRendered : SimCamera::kModel;
  } else if (o.camera) {
    if (*o.camera == "none") {
      c.vision.source = HeadInput::kNone;
    } else {
      c.vision.source = HeadInput::kCamera;
      c.vision.camera.device = *o.camera;
    }
  }
  if (o.console) c.console.bind = *o.console;
  if (o.head_udp_port) {
    c.vision.source = HeadInput::kUdp;
    c.vision.udp.port = *o.head_udp_port;
  }
  if (source_name) *source_name = source;
  return c;
}

namespace {

// Whether a session with this config uses OpenCV's camera, window or video code (the media
// plugin): real cameras (a simulated session's camera is a pose-level model), eyes.avi, a display.
bool session_needs_media(const Config& cfg, bool simulated) {
  if (simulated && cfg.sim.camera == SimCamera::kRendered) return true;  // the portraits
  const bool cameras = !simulated && (cfg.vision.source == HeadInput::kCamera ||
                                      cfg.vision.fdm.device != "none");
  return cameras || cfg.output.eyes.record_video || cfg.output.eyes.display != "none";
}

std::string utc_stamp(Nanos wall, const char* format) {
  const std::time_t secs = static_cast<std::time_t>(wall.count() / 1'000'000'000LL);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

void add_duration_stats(Record& r, const char* key, const DurationStats& d) {
  r.begin_object(key)
      .field("mean_ms", d.mean_ms(), 4)
      .field("stddev_ms", d.stddev_ms(), 4)
      .field("min_ms", d.min_ms(), 4)
      .field("max_ms", d.max_ms(), 4)
      .field("p99_ms", d.quantile_ms(0.99), 4)
      .end_object();
}

// How long the daemon waits for the PTU before its session starts: enough for the emulated
// unit's homing (sim.homing_s) and a unit that has been on for a while; a unit still homing after
// power-up comes up later, with its figures in the operator log only.
constexpr Nanos kPtuBringUpBudget = 5s;

// session_start's `ptu`: what the unit reported at bring-up (pan axis, degrees) and what each
// configured head motion can reach on it (ptu/reach.hpp); null when no PTU was up.
void add_ptu_fields(Record& r, const ptu::PtuDriver* driver) {
  if (driver == nullptr || !driver->connected()) {
    r.null_field("ptu");
    return;
  }
  const ptu::PtuUnitInfo& u = driver->unit();
  const double k = rad_to_deg(u.scale.pan.rad_per_pos);
  r.begin_object("ptu")
      .field("firmware", u.firmware)
      .field("pan_resolution_arcsec", u.pan_resolution_arcsec, 4)
      .field("pan_min_deg", u.pan_min_pos * k, 2)
      .field("pan_max_deg", u.pan_max_pos * k, 2)
      .field("pan_upper_speed_deg_s", u.pan_upper_speed_pos_s * k, 2)
      .field("pan_base_speed_deg_s", u.pan_base_speed_pos_s * k, 2)
      .field("pan_accel_deg_s2", u.pan_accel_pos_s2 * k, 1)
      .begin_object("reach");
  for (const ptu::MotionReach& m : driver->reach()) {
    r.begin_object(m.name)
        .field("speed_deg_s", rad_to_deg(m.speed_rad_s), 2)
        .field("peak_speed_deg_s", rad_to_deg(m.peak_rad_s), 2)
        .field("ramp_travel_deg", rad_to_deg(m.ramp_travel_rad), 2);
    if (m.travel_rad > 0.0) r.field("swing_deg", rad_to_deg(m.travel_rad), 2);
    r.field("reachable", m.reachable).end_object();
  }
  r.end_object().end_object();
}

// <session>/console.url: one line, the page's URL with its token; only the owner may read it.
bool write_console_url(const fs::path& path, const std::string& url) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return false;
  const std::string line = url + "\n";
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  return ::close(fd) == 0 && ok;
}

}  // namespace

std::variant<SessionSetup, int> prepare_session(const DaemonOptions& o) {
  // Signals first: a SIGTERM during start-up ends the session cleanly (the loop checks the flag
  // before its first tick), it never kills the process half-way through writing its folder.
  install_stop_signals();
  // 1. Configuration: refuse to start on any error.
  std::string source;
  Config cfg;
  try {
    cfg = effective_config(o, &source);
  } catch (const ConfigError& e) {
    std::cerr << "eyecontactd: invalid configuration:\n" << e.what() << "\n";
    return kExitConfig;
  }
  // The study condition's method: built in (M1–M4), or from behaviour.methods_file.
  MethodTable methods = default_method_table();
  try {
    if (cfg.behaviour.methods_file != "none")
      methods = load_method_table_file(cfg.behaviour.methods_file);
  } catch (const ConfigError& e) {
    std::cerr << "eyecontactd: invalid methods file (behaviour.methods_file):\n" << e.what() << "\n";
    return kExitConfig;
  }
  const MethodSpec* method = methods.find(to_string(cfg.session.condition));
  if (method == nullptr) {
    std::cerr << "eyecontactd: session.condition " << to_string(cfg.session.condition)
              << " names no method\n";
    return kExitConfig;
  }
  const std::string effective = emit_config(cfg);
  const std::string config_sha = Sha256::hex(effective);
  if (o.check_config) {
    std::cout << "config OK: " << source << " (sha256 " << config_sha << ")\n" << effective;
    // A robot config that needs OpenCV's camera, window or video code: say where it comes from
    // (a missing plugin costs the camera and the eye window, which the daemon survives).
    if (session_needs_media(cfg, o.sim)) {
      std::string why;
      if (media::plugin(&why) != nullptr)
        std::cerr << "media plugin: " << media::loaded_path() << "\n";
      else
        std::cerr << "eyecontactd: warning: no media plugin, so no camera, eye window or "
                     "eyes.avi: " << why << "\n";
    }
    return kExitOk;
  }

  // 2. The session folder: <log_dir>/<session-id>/, never reused.
  WallClock wall;
  const Nanos wall_start = wall.now();
  std::string session_id = o.session_id.value_or(
      fmt::format("{}-{}-{}", utc_stamp(wall_start, "%Y%m%dT%H%M%SZ"), cfg.session.participant,
                  to_string(cfg.session.condition)));
  fs::path folder = fs::path(cfg.session.log_dir) / session_id;
  try {
    fs::create_directories(cfg.session.log_dir);
    if (!o.session_id) {
      for (int n = 2; fs::exists(folder); ++n) folder = fs::path(cfg.session.log_dir) /
                                                        fmt::format("{}-{}", session_id, n);
      session_id = folder.filename().string();
    }
    if (!fs::create_directory(folder)) {
      std::cerr << "eyecontactd: the session folder " << folder.string()
                << " exists already; choose another --session (records are never mixed)\n";
      return kExitCantCreate;
    }
  } catch (const fs::filesystem_error& e) {
    std::cerr << "eyecontactd: cannot create the session folder " << folder.string() << ": "
              << e.code().message() << "\n";
    return kExitCantCreate;
  }

  // 3. Operator log, config copy.
  logging::init({cfg.logging.level, o.log_levels,
                 cfg.logging.to_file ? (folder / "operator.log").string() : std::string(),
                 /*lockstep=*/o.sim && o.fast});
  auto log = logging::get("core");
  {
    std::ofstream copy(folder / "config.yaml");
    copy << "# effective configuration of session " << session_id << ", started "
         << utc_stamp(wall_start, "%Y-%m-%dT%H:%M:%SZ") << "\n# from " << source
         << " with command-line overrides applied\n"
         << effective;
    if (!copy) {
      std::cerr << "eyecontactd: cannot write " << (folder / "config.yaml").string() << "\n";
      logging::shutdown();
      return kExitCantCreate;
    }
  }

  SessionSetup setup;
  setup.config = std::move(cfg);
  setup.source = std::move(source);
  setup.config_sha = config_sha;
  setup.method = *method;
  setup.id = std::move(session_id);
  setup.folder = std::move(folder);
  setup.wall_start = wall_start;
  return setup;
}

void single_threaded_opencv() {
  // Once per process: the first call starts TBB (it loads its allocator and looks for its
  // thread server: ≈ 10 ms); a session forked after it (eyecontact study) inherits the setting.
  static std::once_flag once;
  std::call_once(once, [] { cv::setNumThreads(1); });
}

void prepare_forked_sessions(const Config& config) {
  single_threaded_opencv();
  // Speech: espeak-ng started, the voice checked and the RT utterance synthesised here, once,
  // instead of in every session (the samples are the same; a failure is the sessions' to report).
  (void)output::prepare_speech(config.output.speech.text, config.output.speech.voice,
                               config.output.speech.rate_wpm);
}

int refuse_devices(const std::string& why) {
  // The logger is held past shutdown(): its last reference then goes after the log thread has
  // been joined, never while that thread may still be formatting this line.
  const auto log = logging::get("core");
  log->critical("cannot set up the devices: {}", why);
  logging::shutdown();
  std::cerr << "eyecontactd: cannot set up the devices: " << why << "\n";
  return kExitCantCreate;
}

int run_session(const SessionSetup& setup, Rig& rig, const RunMode& mode) {
  const Config& cfg = setup.config;
  const std::string& session_id = setup.id;
  const fs::path& folder = setup.folder;
  const std::string& source = setup.source;
  const std::string& config_sha = setup.config_sha;
  const Nanos wall_start = setup.wall_start;
  auto log = logging::get("core");
  // OpenCV's own thread pool stays off: vision runs on the camera-capture and FDM threads only,
  // so no pool of TBB workers competes with the 30 Hz loop for the robot PC's cores, the CPU
  // figures are per thread, and ThreadSanitizer sees every hand-off (it cannot see TBB's).
  single_threaded_opencv();
  // OpenCV's camera, window and video code (the media plugin) is loaded now, before any worker
  // thread or the loop runs, when this session will use it: a dlopen later, from the camera
  // thread's first open, holds the dynamic loader's lock for a quarter of a second, and a loop
  // that meets a not yet bound function then waits for it.
  if (session_needs_media(cfg, mode.simulated)) {
    std::string why;
    if (media::plugin(&why) != nullptr)
      log->info("media plugin: {}", media::loaded_path());
  }

  // 4. The session clock (the rig's), the PTU brought up (so that session_start can say what it
  // can do), the experiment record.
  Clock& session_clock = *mode.session_clock;
  SteadyClock steady;  // speech and the eyes pace themselves in real time
  rig.bring_up_ptu(kPtuBringUpBudget);
  const Nanos origin = session_clock.now();
  // The operator console (docs/console.md): bound now, so that a port in use refuses the
  // session before anything is recorded; served once the threads run. Not in lockstep: a fast
  // session is over before anyone could look.
  std::unique_ptr<ConsoleLink> console_link;
  std::unique_ptr<LiveConsoleFeed> console_feed;
  std::unique_ptr<console::ConsoleServer> console_server;
  if (cfg.console.bind != "none" && mode.lockstep) {
    log->warn("console.bind {}: the console does not run in a fast (lockstep) session",
              cfg.console.bind);
  } else if (cfg.console.bind != "none") {
    const std::optional<ConsoleBind> bind = parse_console_bind(cfg.console.bind);
    try {
      console_link = std::make_unique<ConsoleLink>();
      std::unique_ptr<ConsoleEyes> console_eyes;
      if (mode.eyes) {
        // The eye display's look at a tenth of its area (a few frames a second to each client).
        output::EyeRendererParams rp;
        rp.width_px = std::max(16, cfg.output.eyes.width_px / 3);
        rp.height_px = std::max(9, cfg.output.eyes.height_px / 3);
        rp.max_eye_turn_rad = cfg.output.eyes.max_eye_turn_rad;
        rp.mirror = cfg.output.eyes.mirror;
        output::BlinkParams bp;
        bp.rate_hz = cfg.output.eyes.blink_rate_hz;
        bp.duration_s = cfg.output.eyes.blink_duration_s;
        console_eyes = std::make_unique<ConsoleEyes>(rp, bp);
      }
      console_feed = std::make_unique<LiveConsoleFeed>(
          *console_link, nullptr, LaserGeometry::from(BodyTrackerParams::from_config(cfg)),
          console::scene_json(console::scene_from_config(cfg, mode.simulated, session_id,
                                                         std::string(to_string(cfg.session.condition)))),
          std::move(console_eyes));
      console::ConsoleServerOptions co;
      co.address = bind->address;
      co.port = bind->port;
      console_server = std::make_unique<console::ConsoleServer>(
          co, console::ConsoleApi(console::random_token(), /*replay=*/false), *console_feed,
          console::console_page(), steady);
    } catch (const std::exception& e) {
      log->critical("console.bind {}: {}", cfg.console.bind, e.what());
      logging::shutdown();
      std::cerr << "eyecontactd: console.bind " << cfg.console.bind << ": " << e.what() << "\n";
      return kExitCantCreate;
    }
    const std::string url = console_server->url();
    if (!write_console_url(folder / "console.url", url)) {
      std::cerr << "eyecontactd: cannot write " << (folder / "console.url").string() << "\n";
      logging::shutdown();
      return kExitCantCreate;
    }
    std::cerr << "eyecontactd: console: " << url << "\n";
    log->info("console on http://{}:{}/ (the URL with its token is in {})", bind->address,
              console_server->port(), (folder / "console.url").string());
  }
  // The ROS 2 bridge (docs/ros2.md): its DDS participant made now (a refused interface or port
  // refuses the session before anything is recorded), its thread started with the others. Off
  // (ros2.enabled: false), nothing of DDS is made. Not in lockstep: no real time to publish in.
  std::unique_ptr<ros2::Ros2Link> ros2_link;
  std::unique_ptr<ros2::Bridge> ros2_bridge;
  if (cfg.ros2.enabled && mode.lockstep) {
    log->warn("ros2.enabled: the ROS 2 bridge does not run in a fast (lockstep) session");
  } else if (cfg.ros2.enabled) {
    ros2::BridgeOptions bo;
    bo.config = cfg.ros2;
    bo.frames = cfg.frames;
    bo.camera_pitch_rad = cfg.vision.camera.pitch_rad;
    WallClock wall;
    bo.stamps = ros2::make_stamp_map(origin, session_clock.now(), wall.now());
    bo.on_override = [](OperatorOverride op) {
      raise_operator_override(op, OverrideSource::kRos2);
    };
    bo.heads_in = cfg.vision.source == HeadInput::kRos2;
    try {
      ros2_link = std::make_unique<ros2::Ros2Link>();
      ros2_bridge = std::make_unique<ros2::Bridge>(std::move(bo), *ros2_link, session_clock);
    } catch (const std::exception& e) {
      log->critical("ros2: {}", e.what());
      logging::shutdown();
      std::cerr << "eyecontactd: " << e.what() << "\n";
      return kExitCantCreate;
    }
    log->info("ros2: DDS domain {}, namespace {}, interface {}, peers {}", cfg.ros2.domain_id,
              cfg.ros2.name_space, cfg.ros2.interface, cfg.ros2.peers);
  }
  if (cfg.vision.source == HeadInput::kRos2 && !ros2_bridge) {
    log->critical("vision.source ros2 needs the ROS 2 bridge (ros2.enabled: true, not --fast)");
    logging::shutdown();
    std::cerr << "eyecontactd: vision.source ros2 needs ros2.enabled: true (and no --fast)\n";
    return kExitConfig;
  }
  std::unique_ptr<RecordWriter> records;
  try {
    records = std::make_unique<RecordWriter>(
        RecordWriter::Options{(folder / "events.jsonl").string(),
                              static_cast<std::size_t>(cfg.record.queue_capacity),
                              from_seconds(cfg.record.fsync_interval_s),
                              std::chrono::milliseconds(200),
                              /*wait_when_full=*/mode.record_waits_when_full,
                              /*batch_bytes=*/mode.record_batches
                                  ? RecordWriter::kLockstepBatchBytes
                                  : std::size_t{0}},
        session_clock, origin);
  } catch (const RecordError& e) {
    std::cerr << "eyecontactd: " << e.what() << "\n";
    logging::shutdown();
    return kExitCantCreate;
  }
  if (console_link) records->tap(&console_link->records);
  if (ros2_link) records->tap(&ros2_link->records);
  records->start();

  SessionInfo info;
  info.id = session_id;
  info.participant = cfg.session.participant;
  info.condition = cfg.session.condition;
  info.sim = mode.simulated;
  info.fast = mode.lockstep;
  info.seed = cfg.sim.seed;
  if (mode.simulated) info.situation = cfg.sim.situation;
  info.duration = from_seconds(cfg.session.duration_s);
  info.observe = from_seconds(cfg.session.observe_s);

  {
    Record r(0.0, "session_start");
    r.field("condition", to_string(info.condition))
        .field("participant", info.participant)
        .field("session", info.id)
        .field("seed", info.seed)
        .field("version", kVersion)
        .field("config_sha256", config_sha)
        .field("sim", info.sim)
        // The session clock at t = 0: what relates the device captures' host times
        // (laser.scip.times) to session time (eyecontact replay draws the scans with it).
        .field("clock_origin_ns", static_cast<std::int64_t>(origin.count()));
    if (info.situation) r.field("situation", to_string(*info.situation));
    else r.null_field("situation");
    r.field("fast", info.fast);
    // A lockstep session is a pure function of its config and seed: its record carries no wall
    // time (byte-identical reruns); the date is in config.yaml's header and the operator log.
    if (mode.wall_time_in_record) r.field("wall_time_utc", utc_stamp(wall_start, "%Y-%m-%dT%H:%M:%SZ"));
    else r.null_field("wall_time_utc");
    r.field("rate_hz", cfg.loop.rate_hz)
        .field("duration_s", cfg.session.duration_s)
        .field("observe_s", cfg.session.observe_s)
        .field("config_source", source);
    // The vision models this session loaded (keys under vision.models): only those the person
    // camera's head tracker and the FDM use; none in a simulated lab or without either.
    r.begin_array("vision_models");
    for (const std::string& m : rig.vision_models()) r.element(m);
    r.end_array();
    add_ptu_fields(r, rig.ptu_driver());
    records->submit(r);
  }

  // 5. Threads.
  // The body tracker (the particle-filter stage's) and the SRM (its own stage) are the
  // session's; the rig gives the laser, the head input and the PTU. Speech and eyes have their
  // own threads (in lockstep speech is synthesised in the loop and the eyes are off).
  EllipseBodyTracker tracker(BodyTrackerParams::from_config(cfg));
  Srm srm(SrmParams::from_config(cfg));
  Components components = rig.components();
  components.body_tracker = &tracker;
  components.srm = &srm;
  // vision.source ros2: the head poses come from the bridge (a simulated lab's world still steps).
  std::unique_ptr<ros2::Ros2HeadSource> ros2_heads;
  if (ros2_link && cfg.vision.source == HeadInput::kRos2) {
    ros2_heads = std::make_unique<ros2::Ros2HeadSource>(*ros2_link, components.head);
    components.head = ros2_heads.get();
  }
  Pipeline pipeline(cfg.queues, components, session_clock, records.get(), origin,
                    from_seconds(1.0 / cfg.loop.rate_hz));
  std::unique_ptr<output::Speaker> speaker;
  std::unique_ptr<output::EyeDisplay> eyes;
  try {
    output::SpeakerParams sp;
    sp.wav_dir = folder.string();
    sp.voice = cfg.output.speech.voice;
    sp.rate_wpm = cfg.output.speech.rate_wpm;
    sp.playback = cfg.output.speech.playback && mode.speech_in_real_time;
    sp.device = cfg.output.speech.device;
    sp.pace_without_playback = mode.speech_in_real_time;
    sp.heard = &pipeline.channels().speech_heard;  // what a simulated lab's participant hears
    speaker = std::make_unique<output::Speaker>(sp, steady);
    speaker->start();
  } catch (const std::exception& e) {
    log->critical("speech: {}", e.what());
    records->stop();
    logging::shutdown();
    std::cerr << "eyecontactd: output.speech: " << e.what() << "\n";
    return kExitConfig;
  }
  if (mode.eyes) {
    output::EyeDisplayParams ep;
    ep.renderer.width_px = cfg.output.eyes.width_px;
    ep.renderer.height_px = cfg.output.eyes.height_px;
    ep.renderer.max_eye_turn_rad = cfg.output.eyes.max_eye_turn_rad;
    ep.renderer.mirror = cfg.output.eyes.mirror;
    ep.blink.rate_hz = cfg.output.eyes.blink_rate_hz;
    ep.blink.duration_s = cfg.output.eyes.blink_duration_s;
    ep.fps = cfg.output.eyes.fps;
    ep.display = cfg.output.eyes.display;
    if (cfg.output.eyes.record_video) ep.video_path = (folder / "eyes.avi").string();
    ep.shown = &pipeline.channels().eyes_shown;  // what a simulated lab's participant sees
    eyes = std::make_unique<output::EyeDisplay>(ep, steady);
    eyes->start();
  }
  rig.attach(pipeline.channels(), records.get(), origin);  // the FDM or the virtual participant
  if (console_feed) {
    pipeline.channels().console_scans = true;
    console_feed->scans(&pipeline.channels().scans_to_console);
  }
  if (ros2_link) {
    pipeline.channels().scans_to_ros2 = &ros2_link->scans;
    pipeline.channels().ros2_bell = &ros2_link->bell;
  }
  if (!mode.lockstep) pipeline.start_threads();
  if (ros2_bridge) ros2_bridge->start();
  if (console_server) console_server->start();
  log->info("session {} ({}, {}{}), folder {}", session_id, to_string(info.condition),
            mode.simulated ? "simulation" : "robot", mode.lockstep ? ", fast lockstep" : "",
            folder.string());
  log->info("devices: {}, body tracker on", rig.describe());
  {
    std::string models;
    for (const std::string& m : rig.vision_models())
      models += fmt::format("{}{}", models.empty() ? "" : ", ", m);
    log->info("vision models: {}", models.empty() ? std::string("none") : models);
  }

  // 6. Real time for the loop thread (after the workers are started: they must not inherit it).
  // Not in lockstep: it runs as fast as it can, often several at once (the study runner).
  const RealtimeResult rt = mode.realtime_requests
                                ? request_realtime(cfg.loop.realtime_priority, cfg.loop.lock_memory)
                                : RealtimeResult{};
  warn_realtime_refusals(rt, cfg.loop.realtime_priority);
  if (rt.memlock_granted)
    log->info("memory locked{}", rt.memlock_on_fault
                                     ? " as it is touched (MCL_ONFAULT); the daemon's own image "
                                       "and the loop's stack at once"
                                     : ": every mapped page");

  // 7. The loop.
  TickLoop loop(session_clock, {from_seconds(1.0 / cfg.loop.rate_hz),
                                from_seconds(cfg.loop.overrun_warn_interval_s)});
  Session session(info, pipeline.channels(), *records, origin);
  BehaviourShell behaviour(cfg, setup.method, pipeline.channels(), *records,
                      BehaviourPorts{speaker.get(), eyes.get(), mode.lockstep}, origin);
  session.attach(&behaviour);
  if (console_link) behaviour.console_eyes(&console_link->eyes);
  {
    FaultMonitorParams fp;
    fp.settle_s = cfg.behaviour.fault_settle_s;
    session.watch(rig.health(), fp);
  }
  SystemdNotifier notifier;
  DaemonTick body(session, pipeline, loop, notifier, *records, mode.lockstep);
  body.console(console_link.get());
  notifier.ready();
  int exit_code = kExitOk;
  std::string reason = "duration";
  try {
    loop.run(body, stop_flag());
    if (stop_flag().load()) reason = "signal";
  } catch (const std::exception& e) {
    log->critical("the loop failed: {}", e.what());
    reason = "error";
    exit_code = kExitSoftware;
  }
  notifier.stopping();
  if (console_server) console_server->stop();  // nobody takes the console's hand-offs after this
  records->flush();  // batched (lockstep): the loop's records on disk before the shutdown's steps
  const Nanos end = session_clock.now();
  rig.end_faults();  // simulated devices come back before the shutdown

  // 8. Orderly shutdown: the head goes home, threads stop, then the closing record, the writer.
  pipeline.send_home(end, steady);
  pipeline.stop_threads();
  if (eyes) eyes->stop();
  if (speaker) speaker->stop();
  rig.stop();  // drivers close their links (QT to the laser); a simulated lab's emulators go away
  const LoopStats& ls = loop.stats();
  const Channels& ch = pipeline.channels();
  {
    const RecordWriter::Stats rs = records->stats();
    Record r(to_seconds(end - origin), "session_end");
    r.field("reason", reason)
        .field("ticks", ls.ticks)
        .field("overruns", ls.overruns)
        .field("missed_ticks", ls.missed_ticks);
    if (stop_signal() != 0) r.field("signal", stop_signal());
    add_duration_stats(r, "period", ls.period);
    add_duration_stats(r, "cost", ls.cost);
    r.begin_object("queue_drops")
        .field("scans", ch.scans.dropped())
        .field("bodies", ch.bodies_to_srm.dropped())
        .field("heads", ch.heads_to_srm.dropped())
        .field("ptu_commands", ch.ptu_commands.dropped())
        .end_object();
    r.field("records_lost", rs.lost());
    r.field("faults", session.faults() ? session.faults()->faults() : std::uint64_t{0});
    r.field("realtime", rt.fifo_granted).field("memory_locked", rt.memlock_granted);
    records->submit(r);
  }
  records->stop();
  if (ros2_bridge) {
    ros2_bridge->stop();  // after the writer: the last records (session_end) go out too
    const ros2::Bridge::Stats bs = ros2_bridge->stats();
    log->info("ros2: published {} scans, {} tf, {} records; took {} overrides, {} head poses, "
              "{} rejected; dropped {} scans, {} records", bs.scans, bs.tf, bs.records,
              bs.overrides, bs.heads_in, bs.rejected_in, ros2_link->scans.dropped(),
              ros2_link->records.dropped());
  }
  const RecordWriter::Stats rs = records->stats();
  std::cout << fmt::format(
      "session {}: {:.1f} s ({}), {} ticks, {} overruns, period {:.2f} ± {:.2f} ms (max {:.2f}); "
      "{} records written, {} lost -> {}\n",
      session_id, to_seconds(end - origin), reason, ls.ticks, ls.overruns, ls.period.mean_ms(),
      ls.period.stddev_ms(), ls.period.max_ms(), rs.written, rs.lost(),
      (folder / "events.jsonl").string());
  {
    // The episode in one line, for whoever watches the terminal (the record has it all).
    const EcContext::Episode& ep = behaviour.fsm().episode();
    std::string actions;
    for (std::size_t i = 0; i < ep.action_count; ++i)
      actions += (i ? "→" : "") + std::string(to_string(ep.actions[i]));
    if (!ep.started) {
      std::cout << "episode: none (" << (session.t(end) < cfg.session.observe_s
                                             ? "the session ended while observing"
                                             : "no situation with a ladder was recognised")
                << ")\n";
    } else {
      std::cout << fmt::format("episode: {} in {}, {} → {}", to_string(info.condition),
                               to_string(ep.situation), actions.empty() ? "-" : actions,
                               ep.outcome == Outcome::kNone ? "unfinished"
                                                            : to_string(ep.outcome));
      if (ep.responded) {
        std::cout << fmt::format(", answered {} after {:.2f} s", to_string(ep.response_action),
                                 to_seconds(ep.response_latency));
        if (ep.gaze_ended)
          std::cout << fmt::format(", gazed {:.2f} s", to_seconds(ep.gaze_end - ep.gaze_start));
      }
      std::cout << "\n";
    }
  }
  if (rs.lost() > 0) {
    log->error("{} records could not be written to {}", rs.lost(), records->path());
    if (exit_code == kExitOk) exit_code = kExitIoError;
  }
  log->info("session {} ended ({})", session_id, reason);
  logging::shutdown();
  return exit_code;
}

}  // namespace eyecontact
