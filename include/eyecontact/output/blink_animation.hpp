#pragma once
// BlinkAnimation: the EBM's blink as a pure function of time (paper §4.3, Figs. 5(b)–(d)).
//
// One blink shows the paper's frames in order: open → partially closed → closed → partially
// open → open. While a BLINK action runs, a blink starts every 1/rate_hz seconds (paper Table 1:
// "eye blinks rate 1/seconds") for duration_s (paper §6.4: the robot "blinks its eyes about
// 3s"), so the default awareness action is three blinks starting at 0, 1 and 2 s. Between blinks
// and after the action the eyes are open. Deterministic: the same elapsed time always gives the
// same frame, so the renderer, the video and the tests agree on every frame.

#include <cstdint>
#include <string_view>

#include "eyecontact/core/clock.hpp"

namespace eyecontact::output {

enum class BlinkFrame : std::uint8_t { kOpen, kPartiallyClosed, kClosed, kPartiallyOpen };
std::string_view to_string(BlinkFrame f);

struct BlinkParams {
  double rate_hz = 1.0;       // blinks per second (paper Table 1)
  double duration_s = 3.0;    // the whole BLINK action (paper §6.4)
  // One blink lasts phase_s per frame: partially closed, closed, partially open. A human blink
  // takes about 0.3 s; three 0.1 s phases are three frames each at 30 Hz. Shortened to fit
  // into one period at high rates.
  double phase_s = 0.1;
  double partially_closed = 0.5;  // eyelid closure of the partial frames (0 open … 1 closed)
  double partially_open = 0.5;
};

class BlinkAnimation {
 public:
  explicit BlinkAnimation(const BlinkParams& params = {});

  // The frame shown `since_start` after the BLINK action began (negative = before: open).
  BlinkFrame frame_at(Nanos since_start) const;
  // Eyelid closure for the frame at that time: 0 fully open … 1 fully closed.
  double closure_at(Nanos since_start) const { return closure_of(frame_at(since_start)); }
  double closure_of(BlinkFrame f) const;
  // True once the action is over (since_start >= duration).
  bool finished(Nanos since_start) const { return since_start >= duration_; }

  // Blinks the action shows: every period that starts before the end of the action.
  int blink_count() const { return blinks_; }
  Nanos period() const { return period_; }
  Nanos phase() const { return phase_; }
  Nanos duration() const { return duration_; }

 private:
  BlinkParams params_;
  Nanos period_;
  Nanos phase_;
  Nanos duration_;
  int blinks_ = 0;
};

}  // namespace eyecontact::output
