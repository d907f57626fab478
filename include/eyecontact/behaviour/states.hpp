#pragma once
// The states of the eye-contact FSM (fsm.hpp has the transition table and the decisions behind
// it). Each is a small object with enter / tick / exit; StateMachine drives them. A new state is
// one class here plus its line in add_eye_contact_states(); a new method is data (method_table).

#include <string_view>

#include "eyecontact/behaviour/fsm.hpp"

namespace eyecontact::states {

// The names are the `from` / `to` values of `state` records.
inline constexpr std::string_view kIdle = "IDLE";
inline constexpr std::string_view kObserve = "OBSERVE";
inline constexpr std::string_view kWaitSituation = "WAIT_SITUATION";
inline constexpr std::string_view kAct = "ACT";
inline constexpr std::string_view kWaitResponse = "WAIT_RESPONSE";
inline constexpr std::string_view kAware = "AWARE";
inline constexpr std::string_view kAway = "AWAY";
inline constexpr std::string_view kDone = "DONE";

using EcState = State<EcContext>;

class Idle final : public EcState {
 public:
  std::string_view name() const override { return kIdle; }
  std::string_view tick(EcContext& ctx) override;
};

class Observe final : public EcState {
 public:
  std::string_view name() const override { return kObserve; }
  std::string_view tick(EcContext& ctx) override;
};

class WaitSituation final : public EcState {
 public:
  std::string_view name() const override { return kWaitSituation; }
  std::string_view tick(EcContext& ctx) override;
};

class Act final : public EcState {
 public:
  std::string_view name() const override { return kAct; }
  void enter(EcContext& ctx) override;
  std::string_view tick(EcContext& ctx) override;
  void exit(EcContext& ctx) override;
};

class WaitResponse final : public EcState {
 public:
  std::string_view name() const override { return kWaitResponse; }
  std::string_view tick(EcContext& ctx) override;
};

class Aware final : public EcState {
 public:
  std::string_view name() const override { return kAware; }
  void enter(EcContext& ctx) override;
  std::string_view tick(EcContext& ctx) override;
  void exit(EcContext& ctx) override;
};

class Away final : public EcState {
 public:
  std::string_view name() const override { return kAway; }
  void enter(EcContext& ctx) override;
  std::string_view tick(EcContext& ctx) override;
  void exit(EcContext& ctx) override;
};

class Done final : public EcState {
 public:
  std::string_view name() const override { return kDone; }
  std::string_view tick(EcContext& ctx) override;
};

// Adds all of the above, IDLE first (the initial state).
void add_eye_contact_states(StateMachine<EcContext>& machine);

}  // namespace eyecontact::states
