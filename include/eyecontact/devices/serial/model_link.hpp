#pragma once
// ModelLink: an in-process serial line to a sans-IO device model (UrgModel, PtuModel) — the
// transport of the fast lockstep simulation. The driver on one end is the very driver of the
// robot (same codec, same dialogue policy); the model on the other end is the very model inside
// the pseudo-terminal emulators. Only the bytes' path differs: no kernel, no thread.
//
// Time: the link runs on the device's Clock (a DeviceClock in lockstep). A write reaches the
// model at now(); a read first collects what the model has produced by now(), and when there is
// nothing it waits like a real line would — in 1 ms steps of the device clock up to the
// timeout, returning as soon as the model speaks. read(…, 0 ms) never moves the clock.
//
// Model concept: receive(std::string_view, Nanos), advance(Nanos), take_output() -> std::string.
// One thread at a time (the driver's).

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/devices/serial/link.hpp"

namespace eyecontact::serial {

template <class Model>
class ModelLink final : public Link {
 public:
  ModelLink(Model& model, Clock& clock, std::string name)
      : model_(model), clock_(clock), name_(std::move(name)) {}

  bool open() override {
    // What the device said while nobody listened is gone (as on a real line).
    model_.advance(clock_.now());
    (void)model_.take_output();
    pending_.clear();
    head_ = 0;
    open_ = true;
    return true;
  }
  void close() override {
    open_ = false;
    pending_.clear();
    head_ = 0;
  }
  bool is_open() const override { return open_; }

  ReadResult read(std::span<char> buffer, std::chrono::milliseconds timeout) override {
    if (!open_) return {ReadStatus::kClosed, 0};
    if (buffer.empty()) return {ReadStatus::kTimeout, 0};
    const Nanos end = clock_.now() + timeout;
    for (Nanos t = clock_.now();;) {
      collect(t);
      if (head_ < pending_.size()) {
        const std::size_t n = std::min(buffer.size(), pending_.size() - head_);
        std::memcpy(buffer.data(), pending_.data() + head_, n);
        head_ += n;
        if (head_ == pending_.size()) {
          pending_.clear();
          head_ = 0;
        }
        return {ReadStatus::kData, n};
      }
      if (t >= end) return {ReadStatus::kTimeout, 0};
      t = std::min(end, t + kWaitStep);
      clock_.sleep_until(t);
    }
  }

  bool write(std::string_view bytes, std::chrono::milliseconds) override {
    if (!open_) {
      error_ = name_ + " is not open";
      return false;
    }
    model_.receive(bytes, clock_.now());
    return true;
  }

  void drain_input() override {
    collect(clock_.now());
    pending_.clear();
    head_ = 0;
  }
  bool set_baud(unsigned) override { return true; }  // bytes take no time in-process
  const std::string& error() const override { return error_; }
  std::string describe() const override { return name_; }

 private:
  static constexpr Nanos kWaitStep = std::chrono::milliseconds(1);

  void collect(Nanos t) {
    model_.advance(t);
    std::string out = model_.take_output();
    if (out.empty()) return;
    if (head_ > 0 && head_ == pending_.size()) {
      pending_.clear();
      head_ = 0;
    }
    pending_ += out;
  }

  Model& model_;
  Clock& clock_;
  std::string name_;
  std::string pending_;
  std::size_t head_ = 0;
  std::string error_;
  bool open_ = false;
};

}  // namespace eyecontact::serial
