#include "eyecontact/output/blink_animation.hpp"

#include <algorithm>
#include <stdexcept>

namespace eyecontact::output {

std::string_view to_string(BlinkFrame f) {
  switch (f) {
    case BlinkFrame::kOpen: return "open";
    case BlinkFrame::kPartiallyClosed: return "partially closed";
    case BlinkFrame::kClosed: return "closed";
    case BlinkFrame::kPartiallyOpen: return "partially open";
  }
  return "?";
}

BlinkAnimation::BlinkAnimation(const BlinkParams& params) : params_(params) {
  if (!(params.rate_hz > 0.0) || !(params.duration_s >= 0.0) || !(params.phase_s > 0.0))
    throw std::invalid_argument("BlinkAnimation: rate_hz and phase_s must be > 0, duration_s >= 0");
  period_ = from_seconds(1.0 / params.rate_hz);
  // Three phases, and at least one open instant between two blinks.
  phase_ = std::min(from_seconds(params.phase_s), period_ / 4);
  duration_ = from_seconds(params.duration_s);
  // Blinks start at k·period for every k·period < duration.
  blinks_ = duration_ <= Nanos{0}
                ? 0
                : static_cast<int>((duration_.count() + period_.count() - 1) / period_.count());
}

BlinkFrame BlinkAnimation::frame_at(Nanos since_start) const {
  if (since_start < Nanos{0} || since_start >= duration_) return BlinkFrame::kOpen;
  const Nanos in_period{since_start.count() % period_.count()};
  if (in_period < phase_) return BlinkFrame::kPartiallyClosed;
  if (in_period < 2 * phase_) return BlinkFrame::kClosed;
  if (in_period < 3 * phase_) return BlinkFrame::kPartiallyOpen;
  return BlinkFrame::kOpen;
}

double BlinkAnimation::closure_of(BlinkFrame f) const {
  switch (f) {
    case BlinkFrame::kOpen: return 0.0;
    case BlinkFrame::kPartiallyClosed: return params_.partially_closed;
    case BlinkFrame::kClosed: return 1.0;
    case BlinkFrame::kPartiallyOpen: return params_.partially_open;
  }
  return 0.0;
}

}  // namespace eyecontact::output
