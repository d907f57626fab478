#pragma once
// Speaker: the RT action (paper §4.3): speaks the reference term with
// espeak-ng, always writes it to a WAV file (speech-001.wav, speech-002.wav, … in wav_dir) and,
// when playback is on, also plays it to the sound device (ALSA).
//
// Threading contract: ONE producer thread calls say() (the 30 Hz loop), ONE consumer thread calls
// poll() (the same loop); the Speaker's own worker thread synthesises, writes and plays.
// say() and poll() never block and never allocate (fixed-size slots in SPSC queues); start() and
// stop() are for start-up and shutdown only.
//
// espeak-ng is initialised once per process (re-initialising espeak-ng 1.51 crashes it) in
// synchronous mode: it renders into our buffer, we write the WAV ourselves and play the buffer
// through ALSA; a study's forks inherit it started, its voice checked and their utterance
// synthesised (prepare_speech). No sound device is normal weather on a development machine: one
// warning, then WAV files only; nothing crashes. Every utterance reports an UtteranceResult,
// which the daemon turns into its `action` end record (text, audio = wav_path, duration_s).

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/doorbell.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/core/spsc_queue.hpp"

namespace eyecontact::output {

// A string in a fixed buffer (truncated to N−1 bytes): what crosses threads without allocating.
template <std::size_t N>
struct FixedText {
  std::array<char, N> buf{};
  std::uint32_t size = 0;
  void assign(std::string_view s) {
    size = static_cast<std::uint32_t>(s.size() < N ? s.size() : N - 1);
    for (std::uint32_t i = 0; i < size; ++i) buf[i] = s[i];
    buf[size] = '\0';
  }
  std::string_view view() const { return {buf.data(), size}; }
};

struct SpeakerParams {
  std::string wav_dir = ".";         // must exist; speech-NNN.wav are written here
  std::string voice = "en-us";       // config output.speech.voice
  int rate_wpm = 150;                // config output.speech.rate_wpm (espeak-ng: 80 … 450)
  bool playback = true;              // config output.speech.playback
  std::string device = "default";    // config output.speech.device (ALSA PCM)
  std::size_t queue_capacity = 8;    // utterances waiting (say) and results waiting (poll)
  // Without playback, report the end of an utterance when its audio would have ended (started +
  // duration), so that the wait for a response starts at the same moment with or without a
  // speaker. Sleeps on the Clock: leave it off with a VirtualClock that someone else advances.
  bool pace_without_playback = true;
  // Where the speaker says when its audio starts and stops sounding (played or paced; not when
  // neither: then whoever synthesises in lockstep reports it). Null: nobody listens.
  LatestBox<SpeechHeard>* heard = nullptr;
};

struct UtteranceResult {
  std::uint32_t seq = 0;          // the seq given to say() (the FSM's command seq)
  bool ok = false;                // synthesised and the WAV written
  bool played = false;            // also played on the sound device
  std::uint32_t samples = 0;      // mono samples in the WAV
  int sample_rate_hz = 0;
  double duration_s = 0.0;        // samples / sample_rate_hz
  Nanos started{};                // Clock time when the worker began the utterance
  Nanos finished{};               // … when playback ended (or the paced end, or the WAV written)
  FixedText<512> wav_path;
  FixedText<256> text;
  FixedText<256> error;           // why ok or played is false; empty otherwise
};

struct SpeakerStats {
  std::uint64_t requested = 0;   // say() accepted
  std::uint64_t rejected = 0;    // say() refused: queue full or text too long
  std::uint64_t spoken = 0;      // utterances with a WAV written
  std::uint64_t failed = 0;      // synthesis or WAV failures
  std::uint64_t played = 0;      // utterances played on the device
  std::uint64_t results_dropped = 0;  // results lost because nobody polled
};

// Synthesises text into mono 16-bit samples with espeak-ng (initialised once per process; calls
// from several threads are serialised). Returns an empty string, or why it failed.
std::string synthesize_speech(std::string_view text, const std::string& voice, int rate_wpm,
                              std::vector<std::int16_t>& samples, int& sample_rate_hz);

// For a process that forks many sessions (`eyecontact study`), before the fork: initialises
// espeak-ng, checks the voice and synthesises `text` ahead, so that every child finds all three
// done (espeak-ng's start-up reads its data files and every voice file and tries a sound server;
// "excuse me" takes ≈ 15 ms). The next synthesize_speech() of this process or a fork, if it asks
// for the same text, voice and rate, returns these samples: the very ones espeak-ng would render
// next (its output depends on what it said before, so a later utterance is never replaced by an
// earlier one's samples). Returns an empty string, or why not (the sessions then fail as they
// would have).
std::string prepare_speech(std::string_view text, const std::string& voice, int rate_wpm);

// Plays mono 16-bit samples on an ALSA PCM ("default", "hw:0", …) and waits until they are
// heard. Returns an empty string, or why not (no device is a value, never a crash).
std::string play_speech(const std::string& device, const std::vector<std::int16_t>& samples,
                        int sample_rate_hz);

class Speaker {
 public:
  static constexpr std::size_t kMaxTextBytes = 255;

  Speaker(SpeakerParams params, Clock& clock);
  ~Speaker();  // stop()
  Speaker(const Speaker&) = delete;
  Speaker& operator=(const Speaker&) = delete;

  // Initialises espeak-ng, checks the voice and starts the worker. Throws std::runtime_error
  // when espeak-ng cannot start or the voice does not exist (refuse to start: a config error).
  void start();
  // Finishes the utterance in progress (playback included), drops the queued ones, joins.
  void stop();

  // Producer side: queues text for the worker. Never blocks, never allocates. False (counted in
  // stats().rejected) when the queue is full or the text is empty or longer than kMaxTextBytes.
  bool say(std::string_view text, std::uint32_t seq = 0);
  // Consumer side: the next finished utterance; false when none.
  bool poll(UtteranceResult& out);

  SpeakerStats stats() const;
  int sample_rate_hz() const { return sample_rate_hz_.load(std::memory_order_relaxed); }

 private:
  struct Request {
    std::uint32_t seq = 0;
    FixedText<kMaxTextBytes + 1> text;
  };
  void run();
  void speak(const Request& r);
  std::string next_wav_path();

  SpeakerParams params_;
  Clock& clock_;
  SpscQueue<Request> requests_;
  SpscQueue<UtteranceResult> results_;
  Doorbell doorbell_;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::atomic<int> sample_rate_hz_{0};
  int wav_counter_ = 0;                 // worker only
  bool warned_no_device_ = false;       // worker only
  std::vector<std::int16_t> samples_;   // worker only; reused between utterances
  std::atomic<std::uint64_t> rejected_{0}, spoken_{0}, failed_{0}, played_{0};
};

}  // namespace eyecontact::output
