// `eyecontact study --participants N --seed S --out DIR [--jobs J]`: the paper's study (§6) in fast
// simulation. A 4 × 4 mixed design: the situation varies between participants (participant i
// attends to situation i mod 4, so N/4 per situation), the method within (every participant runs
// M1–M4, in the order of one row of a balanced Latin square, so each method is equally often
// first, second, … and follows every other method equally often). Each session is one
// `eyecontactd --sim --fast` run in its own folder DIR/<participant>-<method>/, forked from this
// process (the libraries are loaded once; a fresh exec per session would cost more than the
// session). DIR/study.json records the design; review with `tools/eyecontact-review DIR`.
//
// Exit 0 when every session ended cleanly, 1 when one failed (the summary names it), 2 bad flags,
// 73 DIR cannot be made or is in use, 130 interrupted (Ctrl-C stops the running sessions cleanly).

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "../launch.hpp"
#include "eyecontact/runtime/daemon.hpp"
#include "eyecontact/sim/random.hpp"
#include "registry.hpp"

namespace {

namespace fs = std::filesystem;
using eyecontact::Condition;
using eyecontact::Situation;

struct StudyOptions {
  int participants = 48;
  std::uint64_t seed = 1;
  std::string out;
  int jobs = 0;  // 0: one per CPU
  std::string config;
  double duration_s = 0.0;  // 0: the config's session.duration_s
  bool capture = false;
  bool quiet = false;
};

constexpr std::array<Condition, 4> kMethods{Condition::M1, Condition::M2, Condition::M3,
                                            Condition::M4};
constexpr std::array<Situation, 4> kSituations{Situation::CFOV, Situation::NPFOV,
                                               Situation::FPFOV, Situation::OFOV};
// Balanced Latin square for four treatments (Williams design): rows are orders of method indices.
constexpr std::array<std::array<int, 4>, 4> kOrders{{{0, 1, 3, 2}, {1, 2, 0, 3}, {2, 3, 1, 0},
                                                     {3, 0, 2, 1}}};

struct Session {
  std::string participant;
  Situation situation = Situation::CFOV;
  Condition method = Condition::M1;
  int position = 0;  // 1..4 in the participant's order
  std::uint64_t seed = 0;
  std::string id;
  int exit_code = -1;
  std::string outcome;  // from the episode record
};

std::vector<Session> design(const StudyOptions& o) {
  std::vector<Session> sessions;
  const int width = std::max(2, static_cast<int>(std::to_string(o.participants).size()));
  for (int i = 0; i < o.participants; ++i) {
    const std::string p = fmt::format("P{:0{}d}", i + 1, width);
    const Situation situation = kSituations[static_cast<std::size_t>(i % 4)];
    // Participants of one situation walk through the square's rows in turn, each situation
    // starting one row later: every four participants hold all four orders, and every
    // situation's 4k participants hold each order k times.
    const auto& order = kOrders[static_cast<std::size_t>((i % 4 + i / 4) % 4)];
    for (int k = 0; k < 4; ++k) {
      Session s;
      s.participant = p;
      s.situation = situation;
      s.method = kMethods[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
      s.position = k + 1;
      s.seed = eyecontact::sim::splitmix64(eyecontact::sim::splitmix64(o.seed) ^ (static_cast<std::uint64_t>(i) << 8 |
                                  static_cast<std::uint64_t>(order[static_cast<std::size_t>(k)])));
      s.id = fmt::format("{}-{}", p, eyecontact::to_string(s.method));
      sessions.push_back(s);
    }
  }
  return sessions;
}

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void study_on_interrupt(int) { g_interrupted = 1; }

// The child: one fast session, its own output silenced (everything is in its folder).
[[noreturn]] void run_child(const StudyOptions& o, const Session& s,
                            const std::shared_ptr<const eyecontact::Config>& config) {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (std::FILE* null = std::fopen("/dev/null", "w")) {
    // Warnings go to the session's operator.log; the terminal keeps the progress bar.
    ::dup2(fileno(null), STDOUT_FILENO);
    ::dup2(fileno(null), STDERR_FILENO);
  }
  eyecontact::DaemonOptions d;
  if (!o.config.empty()) d.config_path = o.config;
  d.parsed_config = config;  // parsed once by the parent
  d.sim = true;
  d.fast = true;
  d.condition = s.method;
  d.participant = s.participant;
  d.session_id = s.id;
  d.log_dir = o.out;
  d.seed = s.seed;
  d.situation = s.situation;
  if (o.duration_s > 0.0) d.duration_s = o.duration_s;
  d.capture = o.capture;
  d.log_levels = "warn";
  int code = eyecontact::kExitSoftware;
  try {
    code = eyecontact::apps::run_daemon(d);
  } catch (...) {
    code = eyecontact::kExitSoftware;
  }
  std::fflush(nullptr);
  ::_exit(code);
}

// The outcome of the last episode record in `lines` (whole lines), or nullopt when none has one.
std::optional<std::string> last_outcome(std::string_view lines) {
  std::optional<std::string> outcome;
  while (!lines.empty()) {
    const std::size_t end = lines.find('\n');
    const std::string_view line = lines.substr(0, end);
    lines.remove_prefix(end == std::string_view::npos ? lines.size() : end + 1);
    if (line.find("\"type\":\"episode\"") == std::string_view::npos) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.contains("outcome") && j["outcome"].is_string())
      outcome = j["outcome"].get<std::string>();
  }
  return outcome;
}

// The session's outcome: its last episode record's. The episode closes a session's record, so
// the file's last 64 KiB are read first (the whole ≈ 650 KB only when they hold none).
std::string episode_outcome(const fs::path& events) {
  std::ifstream in(events, std::ios::binary | std::ios::ate);
  if (!in) return "none";
  const std::streamoff size = in.tellg();
  constexpr std::streamoff kTail = 64 * 1024;
  for (const std::streamoff from : {std::max<std::streamoff>(0, size - kTail), std::streamoff{0}}) {
    std::string text(static_cast<std::size_t>(size - from), '\0');
    in.clear();
    in.seekg(from);
    if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) return "none";
    std::string_view whole(text);
    if (from > 0) {  // from the first line that starts inside the tail
      const std::size_t nl = whole.find('\n');
      whole.remove_prefix(nl == std::string_view::npos ? whole.size() : nl + 1);
    }
    if (auto outcome = last_outcome(whole)) return *outcome;
    if (from == 0) break;
  }
  return "none";
}

void progress(std::size_t done, std::size_t total, double elapsed_s, bool tty) {
  if (tty) {
    constexpr int kWidth = 32;
    const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
    std::cerr << fmt::format("\r[{}{}] {}/{} sessions, {:.1f} s", std::string(filled, '#'),
                             std::string(kWidth - filled, '.'), done, total, elapsed_s)
              << std::flush;
    if (done == total) std::cerr << "\n";
  } else if (done == total || done % std::max<std::size_t>(1, total / 10) == 0) {
    std::cerr << fmt::format("study: {}/{} sessions, {:.1f} s\n", done, total, elapsed_s);
  }
}

void write_manifest(const StudyOptions& o, const std::vector<Session>& sessions, bool final,
                    double elapsed_s) {
  nlohmann::json j;
  j["design"] = "4x4 mixed: situation between participants, method within (balanced Latin square)";
  j["participants"] = o.participants;
  j["seed"] = o.seed;
  j["config"] = o.config.empty() ? "<embedded config/sim.yaml>" : o.config;
  j["complete"] = final;
  if (final) j["elapsed_s"] = elapsed_s;
  auto& list = j["sessions"] = nlohmann::json::array();
  for (const Session& s : sessions) {
    nlohmann::json e{{"session", s.id},
                     {"participant", s.participant},
                     {"situation", eyecontact::to_string(s.situation)},
                     {"method", eyecontact::to_string(s.method)},
                     {"position", s.position},
                     {"seed", s.seed}};
    if (final) {
      e["exit_code"] = s.exit_code;
      e["outcome"] = s.outcome;
    }
    list.push_back(e);
  }
  std::ofstream(fs::path(o.out) / "study.json") << j.dump(1) << "\n";
}

int run_study(StudyOptions o) {
  using namespace eyecontact;
  if (o.jobs <= 0) o.jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) {
    std::cerr << "eyecontact study: cannot create " << o.out << ": " << ec.message() << "\n";
    return eyecontact::kExitCantCreate;
  }
  if (fs::exists(fs::path(o.out) / "study.json")) {
    std::cerr << "eyecontact study: " << o.out
              << " holds a study already (study.json); choose another --out\n";
    return eyecontact::kExitCantCreate;
  }
  // The config is read and checked once here, so that a bad file is one message, not N×4, and
  // each session starts from the parsed copy; what every session would do first with it
  // (OpenCV's pool off, espeak-ng started and the RT utterance synthesised) is done here once
  // and inherited by the forks.
  std::shared_ptr<const Config> config;
  try {
    DaemonOptions probe;
    if (!o.config.empty()) probe.config_path = o.config;
    probe.sim = true;
    config = std::make_shared<const Config>(effective_config(probe));
    prepare_forked_sessions(*config);
  } catch (const ConfigError& e) {
    std::cerr << "eyecontact study: invalid configuration:\n" << e.what() << "\n";
    return eyecontact::kExitConfig;
  }
  std::vector<Session> sessions = design(o);
  write_manifest(o, sessions, false, 0.0);
  if (o.participants % 4 != 0)
    std::cerr << fmt::format("eyecontact study: {} participants do not split evenly over the four "
                             "situations\n", o.participants);

  struct sigaction sa {};
  sa.sa_handler = study_on_interrupt;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  SteadyClock clock;
  const Nanos t0 = clock.now();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  std::fflush(nullptr);
  while (done < sessions.size()) {
    while (!g_interrupted && next < sessions.size() &&
           running.size() < static_cast<std::size_t>(o.jobs)) {
      const pid_t pid = ::fork();
      if (pid < 0) {
        std::cerr << "eyecontact study: fork failed\n";
        g_interrupted = 1;
        break;
      }
      if (pid == 0) run_child(o, sessions[next], config);
      running[pid] = next++;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) continue;  // EINTR: Ctrl-C; the children got it too and end cleanly
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Session& s = sessions[it->second];
    running.erase(it);
    s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    s.outcome = episode_outcome(fs::path(o.out) / s.id / "events.jsonl");
    ++done;
    if (!o.quiet) progress(done, sessions.size(), to_seconds(clock.now() - t0), tty);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  const double elapsed_s = to_seconds(clock.now() - t0);
  write_manifest(o, sessions, true, elapsed_s);

  // The summary: outcomes per method (success over finished episodes) and the failures.
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  std::map<std::string, std::array<int, 3>> per_method;  // success, failure, other
  std::vector<const Session*> failed;
  for (const Session& s : sessions) {
    if (s.exit_code < 0) continue;
    auto& c = per_method[std::string(to_string(s.method))];
    if (s.outcome == "success") ++c[0];
    else if (s.outcome == "failure") ++c[1];
    else ++c[2];
    if (s.exit_code != 0) failed.push_back(&s);
  }
  std::cout << fmt::format("study: {} participants × 4 methods = {} sessions ({} run) in {:.1f} s "
                           "with {} jobs; {:.3f} s CPU per session\n",
                           o.participants, sessions.size(), done, elapsed_s, o.jobs,
                           done ? cpu_s / static_cast<double>(done) : 0.0);
  for (const auto& [m, c] : per_method) {
    const int finished = c[0] + c[1];
    std::cout << fmt::format("  {}: success {}/{} ({:.0f} %){}\n", m, c[0], finished,
                             finished ? 100.0 * c[0] / finished : 0.0,
                             c[2] ? fmt::format(", {} without a finished episode", c[2]) : "");
  }
  for (const Session* s : failed)
    std::cout << fmt::format("  FAILED {} (exit {}): see {}\n", s->id, s->exit_code,
                             (fs::path(o.out) / s->id / "operator.log").string());
  std::cout << "review: tools/eyecontact-review " << o.out << "\n";
  if (g_interrupted) {
    std::cout << "study: interrupted; " << done << " of " << sessions.size() << " sessions ran\n";
    return 130;
  }
  return failed.empty() ? 0 : 1;
}

}  // namespace

EYECONTACT_COMMAND(add_study) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = root.add_subcommand(
      "study", "run the paper's 4×4 study (situation between, method within) in fast simulation");
  cmd->add_option("--participants", o->participants, "virtual participants (N/4 per situation)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "study seed (every session's seed derives from it)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "folder for the session folders and study.json")->required();
  cmd->add_option("--jobs", o->jobs, "sessions at once (default: one per CPU)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--config", o->config, "simulation config (default: the embedded config/sim.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", o->duration_s, "session length in s (default: the config's)")
      ->check(CLI::Range(1.0, 86400.0));
  cmd->add_flag("--capture", o->capture, "keep each session's laser.scip and ptu.log");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([o, &ctx] { ctx.exit_code = run_study(*o); });
}
