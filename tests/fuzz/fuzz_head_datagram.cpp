// Arbitrary bytes into the head-pose datagram parser and the receiver: no crash, no UB, and an
// accepted datagram is within the documented ranges and survives encode → parse.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "eyecontact/vision/head_datagram.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace eyecontact;
  using namespace eyecontact::vision;
  const std::span<const char> bytes(reinterpret_cast<const char*>(data), size);
  HeadDatagram d;
  if (parse_head_datagram(bytes, d) == DatagramError::kNone) {
    if (!(std::abs(d.x_m) <= 100.0 && std::abs(d.y_m) <= 100.0 && std::abs(d.z_m) <= 100.0 &&
          std::abs(d.yaw_rad) <= kPi + 1e-9 && std::abs(d.pitch_rad) <= kPi / 2 + 1e-9 &&
          std::abs(d.roll_rad) <= kPi + 1e-9 && d.confidence >= 0.0 && d.confidence <= 1.0))
      std::abort();
    const std::string again = encode_head_datagram(d);
    HeadDatagram back;
    if (parse_head_datagram(std::span<const char>(again.data(), again.size()), back) !=
            DatagramError::kNone ||
        back.seq != d.seq || back.frame != d.frame || back.visible != d.visible)
      std::abort();
  }
  static HeadDatagramReceiver receiver(Pose3::from_ypr({1.5, 0, 1.2}, kPi, 0.1, 0.0));
  HeadObservation o;
  if (receiver.on_datagram(bytes, Nanos{0}, o) && o.visible &&
      !(std::isfinite(o.x_m) && std::isfinite(o.yaw_rad) && std::isfinite(o.pitch_rad)))
    std::abort();
  return 0;
}
