#pragma once
// WAV files of the speech output: 16-bit PCM, mono, little-endian, the canonical 44-byte RIFF
// header (RIFF/WAVE, "fmt " chunk of 16 bytes, "data" chunk).

#include <cstdint>
#include <span>
#include <string>

namespace eyecontact::output {

// Writes samples to path (replacing it). Returns an empty string, or why it failed (with the
// path and the errno text) — a value, never an exception: a full disk must not stop the robot.
std::string write_wav_mono16(const std::string& path, std::span<const std::int16_t> samples,
                             int sample_rate_hz);

}  // namespace eyecontact::output
