#pragma once
// The operator log: one named spdlog logger per module, asynchronous so that no real-time
// thread ever waits on a log write (the queue overruns its oldest message instead of blocking).
// Levels use spdlog's syntax, "info" or "warn,laser=debug,ptu=trace", taken from the config,
// then SPDLOG_LEVEL, then --log-level (the last one wins).

#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <string_view>

namespace eyecontact::logging {

// The module loggers; one concept, one name: the same words appear in config, logs and docs.
// Each is used (a test greps the sources for every get() call).
inline constexpr std::string_view kLoggers[] = {
    "core", "loop", "record", "laser", "ptu", "camera", "head", "fdm",
    "body", "srm",  "fsm",    "eyes",  "speech", "sim",  "ros2"};

constexpr bool is_logger(std::string_view name) {
  for (std::string_view l : kLoggers)
    if (l == name) return true;
  return false;
}

// A logger's name, checked when the program is compiled: get("fmd") does not build.
class LoggerName {
 public:
  template <std::size_t N>
  consteval LoggerName(const char (&name)[N]) : name_(name, N - 1) {  // NOLINT: implicit
    if (!is_logger(name_)) throw "not one of logging::kLoggers";  // a compile error here
  }
  constexpr std::string_view view() const { return name_; }

 private:
  std::string_view name_;
};

struct Options {
  std::string levels = "info";  // config logging.level
  std::string cli_levels;       // --log-level, applied last
  std::string file;             // operator.log path, empty = stderr only
  // The fast lockstep simulation: no real-time thread to protect, so the loggers are synchronous
  // (no queue and no logging thread to make in every session a study forks, and no line is ever
  // lost); no once-a-second flushing thread (the session lasts well under a second; warnings
  // flush at once, the rest at shutdown).
  bool lockstep = false;
};

// Creates the loggers (idempotent: a second call re-applies levels and sinks).
void init(const Options& options);
// Validates a level specification; returns an error message, or empty when it is fine.
std::string check_levels(std::string_view spec);
// The named logger (creates a synchronous stderr logger if init() has not run, for tests).
std::shared_ptr<spdlog::logger> get(LoggerName name);
// Flushes every logger and stops the background thread (end of process).
void shutdown();

}  // namespace eyecontact::logging
