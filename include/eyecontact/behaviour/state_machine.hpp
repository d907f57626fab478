#pragma once
// A generic state-machine driver (in the manner of BehaviorTree.CPP's nodes): a state is a small object with
// enter / tick / exit hooks; the driver that calls them owns the states and knows nothing of eye
// contact. Transitions go by state name. Single-threaded; no heap after the states are added.
//
// Run to completion: when a tick asks for a transition, the driver exits the old state, enters the
// new one and ticks it within the same call, so a chain such as WAIT_SITUATION → ACT happens at
// the instant its cause was seen (exact timelines in records). A chain longer than kMaxChain is a
// programmer error (a cycle); the driver stops there and resumes on the next tick.

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace eyecontact {

template <class Ctx>
class State {
 public:
  virtual ~State() = default;
  virtual std::string_view name() const = 0;
  virtual void enter(Ctx&) {}
  // Returns the name of the next state, or an empty view to stay.
  virtual std::string_view tick(Ctx& ctx) = 0;
  virtual void exit(Ctx&) {}
};

class TransitionObserver {
 public:
  virtual ~TransitionObserver() = default;
  virtual void on_transition(std::string_view from, std::string_view to) = 0;
};

template <class Ctx>
class StateMachine {
 public:
  static constexpr int kMaxChain = 8;

  // Set-up (may allocate): the first state added is the initial one.
  void add(std::unique_ptr<State<Ctx>> state) {
    if (find(state->name()) != kNone)
      throw std::logic_error("state added twice: " + std::string(state->name()));
    states_.push_back(std::move(state));
  }
  void set_observer(TransitionObserver* observer) { observer_ = observer; }

  // Enters the initial state (without a transition record: nothing came before it).
  void start(Ctx& ctx) {
    if (states_.empty()) throw std::logic_error("state machine has no states");
    current_ = 0;
    states_[current_]->enter(ctx);
  }

  void tick(Ctx& ctx) {
    for (int i = 0; i < kMaxChain; ++i) {
      const std::string_view next = states_[current_]->tick(ctx);
      if (next.empty()) return;
      transition(ctx, next);
    }
  }

  // A transition from outside the states (operator overrides); the new state is ticked on the
  // next tick().
  void force(Ctx& ctx, std::string_view next) { transition(ctx, next); }

  std::string_view current() const { return states_[current_]->name(); }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  std::size_t find(std::string_view name) const {
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (states_[i]->name() == name) return i;
    return kNone;
  }

  void transition(Ctx& ctx, std::string_view next) {
    const std::size_t to = find(next);
    if (to == kNone) throw std::logic_error("transition to unknown state: " + std::string(next));
    const std::string_view from = states_[current_]->name();
    states_[current_]->exit(ctx);
    if (observer_) observer_->on_transition(from, states_[to]->name());
    current_ = to;
    states_[current_]->enter(ctx);
  }

  std::vector<std::unique_ptr<State<Ctx>>> states_;
  std::size_t current_ = 0;
  TransitionObserver* observer_ = nullptr;
};

}  // namespace eyecontact
