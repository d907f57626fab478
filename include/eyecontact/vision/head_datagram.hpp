#pragma once
// External head-pose input (HDTM alternative): the datagram format another tracker (OpenFace, a
// motion-capture rig, the simulator) sends over UDP, its strict parser and encoder, and the
// receiver that turns accepted datagrams into room-frame HeadObservations. Sans-IO: bytes in,
// values out; the socket lives in UdpHeadSource. Fuzzed (tests/fuzz/fuzz_head_datagram.cpp).
//
// One datagram = one line of ASCII, at most 256 bytes, twelve fields separated by one space,
// optionally ended by a single '\n':
//
//   ECHEAD 1 <seq> <frame> <visible> <x_m> <y_m> <z_m> <yaw_deg> <pitch_deg> <roll_deg> <confidence>
//
//   ECHEAD 1     magic and format version
//   seq          0 … 4294967295, increasing by one per datagram (a decrease of more than 1000 is
//                taken as a restarted sender; others that are not increases are dropped)
//   frame        room   — position and angles in the room frame (core/geometry.hpp)
//                camera — in the person-facing camera's body frame (x along the optical axis,
//                         y left, z up), angles camera-relative (0 0 0 = facing the camera);
//                         converted with frames.camera and vision.camera.pitch_deg
//   visible      1, or 0 = the sender has lost the head (the other fields are then ignored but
//                must still be well-formed)
//   x_m y_m z_m  metres, |value| ≤ 100
//   yaw_deg      −180 … 180, positive toward the person's left; pitch_deg −90 … 90, positive up;
//   roll_deg     −180 … 180 (vision/types.hpp)
//   confidence   0 … 1
// Numbers: an optional '-', digits, an optional fraction, an optional exponent (no '+' sign in
// front, no inf/nan, no hex). Anything else is rejected with a reason; nothing is guessed.
// Example: "ECHEAD 1 42 room 1 1.2 0.05 1.15 175.5 -3.0 1.2 0.9\n"
// Stamps are the receiver's clock at arrival: senders' clocks are not trusted.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/observations.hpp"

namespace eyecontact::vision {

inline constexpr std::size_t kMaxHeadDatagram = 256;

enum class HeadFrameId : std::uint8_t { kRoom, kCamera };

struct HeadDatagram {
  std::uint32_t seq = 0;
  HeadFrameId frame = HeadFrameId::kRoom;
  bool visible = false;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
  double confidence = 0.0;
};

enum class DatagramError : std::uint8_t {
  kNone = 0,
  kEmpty,
  kTooLong,
  kNotText,      // a byte that is not printable ASCII (or a misplaced line end)
  kFieldCount,   // not exactly twelve single-space-separated fields
  kBadMagic,
  kBadVersion,
  kBadSeq,
  kBadFrame,
  kBadVisible,
  kBadNumber,
  kOutOfRange,
};
inline constexpr std::size_t kDatagramErrors = 12;
std::string_view to_string(DatagramError e);

// Parses one datagram. On error `out` is unspecified and `field` (if given) names the field.
DatagramError parse_head_datagram(std::span<const char> bytes, HeadDatagram& out,
                                  std::string_view* field = nullptr);
// The datagram's text (with the trailing '\n'); angles printed in degrees with 3 decimals.
std::string encode_head_datagram(const HeadDatagram& d);

// Accepts datagrams in order and converts them to room-frame observations. One thread.
class HeadDatagramReceiver {
 public:
  struct Stats {
    std::uint64_t received = 0, accepted = 0, malformed = 0, out_of_order = 0, restarts = 0;
    std::uint64_t by_error[kDatagramErrors] = {};
  };

  explicit HeadDatagramReceiver(const Pose3& camera_in_room) : camera_(camera_in_room) {}
  // True and `out` filled when the datagram is accepted; `received` stamps it.
  bool on_datagram(std::span<const char> bytes, Nanos received, HeadObservation& out);
  const Stats& stats() const { return stats_; }
  DatagramError last_error() const { return last_error_; }

 private:
  Pose3 camera_;
  Stats stats_;
  bool have_seq_ = false;
  std::uint32_t last_seq_ = 0;
  DatagramError last_error_ = DatagramError::kNone;
};

}  // namespace eyecontact::vision
