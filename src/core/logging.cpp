#include "eyecontact/core/logging.hpp"

#include <spdlog/async.h>
#include <spdlog/cfg/helpers.h>
#include <spdlog/details/os.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <mutex>
#include <vector>

namespace eyecontact::logging {
namespace {
std::mutex g_mutex;
bool g_pool = false;  // the async loggers' thread pool is made

bool known_level(std::string_view s) {
  return s == "trace" || s == "debug" || s == "info" || s == "warn" || s == "warning" ||
         s == "err" || s == "error" || s == "critical" || s == "off";
}
}  // namespace

std::string check_levels(std::string_view spec) {
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    std::string_view part = spec.substr(start, end - start);
    std::string_view level = part;
    if (auto eq = part.find('='); eq != std::string_view::npos) {
      std::string_view name = part.substr(0, eq);
      level = part.substr(eq + 1);
      bool found = false;
      for (auto l : kLoggers) found = found || l == name;
      if (!found) {
        std::string names;
        for (auto l : kLoggers) names += (names.empty() ? "" : ", ") + std::string(l);
        return "unknown logger '" + std::string(name) + "'; loggers: " + names;
      }
    }
    if (!known_level(level)) {
      return "unknown level '" + std::string(level) +
             "'; levels: trace, debug, info, warn, error, critical, off";
    }
    start = end + 1;
  }
  return {};
}

void init(const Options& options) {
  std::lock_guard lock(g_mutex);
  if (!options.lockstep && !g_pool) {
    // 8192 queued messages, one background thread. overrun_oldest: a burst loses old log lines
    // rather than ever blocking a real-time thread.
    spdlog::init_thread_pool(8192, 1);
    g_pool = true;
  }
  spdlog::drop_all();
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!options.file.empty()) {
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(options.file, false));
  }
  for (auto name : kLoggers) {
    // Lockstep: synchronous loggers, written by the one thread that logs (no queue, no thread).
    std::shared_ptr<spdlog::logger> logger =
        options.lockstep
            ? std::make_shared<spdlog::logger>(std::string(name), sinks.begin(), sinks.end())
            : std::make_shared<spdlog::async_logger>(std::string(name), sinks.begin(),
                                                     sinks.end(), spdlog::thread_pool(),
                                                     spdlog::async_overflow_policy::overrun_oldest);
    logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%-5l%$ [%n] %v");
    logger->flush_on(spdlog::level::warn);
    spdlog::register_logger(logger);
  }
  spdlog::set_level(spdlog::level::info);
  spdlog::cfg::helpers::load_levels(options.levels);
  if (const char* env = std::getenv("SPDLOG_LEVEL"); env && *env) {
    spdlog::cfg::helpers::load_levels(env);
  }
  if (!options.cli_levels.empty()) spdlog::cfg::helpers::load_levels(options.cli_levels);
  // Real time: a thread flushes every second (warnings flush at once). A lockstep session lasts
  // well under a second of wall time: it flushes at shutdown, and needs no thread for it.
  if (!options.lockstep) spdlog::flush_every(std::chrono::seconds(1));
}

std::shared_ptr<spdlog::logger> get(LoggerName name) {
  std::string n(name.view());
  if (auto l = spdlog::get(n)) return l;
  std::lock_guard lock(g_mutex);
  if (auto l = spdlog::get(n)) return l;
  auto l = spdlog::stderr_color_mt(n);
  return l;
}

void shutdown() {
  std::lock_guard lock(g_mutex);
  spdlog::shutdown();
  g_pool = false;
}

}  // namespace eyecontact::logging
