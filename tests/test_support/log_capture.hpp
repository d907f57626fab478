#pragma once
// Captures what a module logger says (tests): a sink on logging::get(name) for the lifetime of
// the object. Meant for the synchronous loggers of unit tests (logging::init() not called), where
// a message is in messages() as soon as the call that logged it returns.

#include <spdlog/sinks/base_sink.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/core/logging.hpp"

namespace eyecontact::test_support {

class LogCapture {
 public:
  struct Message {
    spdlog::level::level_enum level;
    std::string text;
  };

  explicit LogCapture(logging::LoggerName logger)
      : logger_(logging::get(logger)), sink_(std::make_shared<Sink>()) {
    logger_->sinks().push_back(sink_);
  }
  ~LogCapture() {
    auto& sinks = logger_->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  std::vector<Message> messages() const {
    std::lock_guard lock(sink_->mutex);
    return sink_->messages;
  }
  std::vector<Message> at(spdlog::level::level_enum level) const {
    std::vector<Message> out;
    for (auto& m : messages())
      if (m.level == level) out.push_back(m);
    return out;
  }

 private:
  struct Sink final : spdlog::sinks::base_sink<std::mutex> {
    void sink_it_(const spdlog::details::log_msg& msg) override {
      std::lock_guard lock(mutex);
      messages.push_back({msg.level, std::string(msg.payload.data(), msg.payload.size())});
    }
    void flush_() override {}
    mutable std::mutex mutex;  // messages(), apart from base_sink's own lock
    std::vector<Message> messages;
  };

  std::shared_ptr<spdlog::logger> logger_;
  std::shared_ptr<Sink> sink_;
};

}  // namespace eyecontact::test_support
