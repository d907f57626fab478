#include "eyecontact/output/speaker.hpp"

#include <alsa/asoundlib.h>
#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstdarg>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/output/wav.hpp"

namespace eyecontact::output {

// ---------------------------------------------------------------------------------------------
// espeak-ng: one engine per process, one caller at a time.

namespace {

std::mutex g_espeak_mutex;
std::once_flag g_espeak_once;
int g_espeak_rate_hz = -1;  // espeak's sample rate after initialisation, or −1 when it failed

// The utterance prepare_speech() synthesised ahead (g_espeak_mutex). espeak-ng's output depends
// on what it said before (its noise source runs on: the same text never gives the same samples
// twice), so this is exactly the synthesis the process would make next; the next
// synthesize_speech() takes it when it asks for the same text, voice and rate, and drops it
// otherwise. A study's forks each inherit it and so skip their one synthesis.
struct Prepared {
  bool valid = false;
  std::string text, voice;
  int rate_wpm = 0;
  std::vector<std::int16_t> samples;
};
Prepared g_prepared;
std::vector<std::string> g_voices_ok;  // voices espeak-ng has accepted in this process

// Synchronous mode: espeak_Synth() calls this on the caller's thread with each rendered chunk.
int collect_samples(short* wav, int count, espeak_EVENT* events) {
  if (wav && count > 0 && events && events->user_data) {
    auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
    out->insert(out->end(), wav, wav + count);
  }
  return 0;  // go on
}

// Initialises espeak-ng the first time; returns its sample rate or −1.
int espeak_rate_hz() {
  std::call_once(g_espeak_once, [] {
    // DONT_EXIT: a missing data file is an error value, not exit() of the whole daemon.
    g_espeak_rate_hz =
        espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 100, nullptr, espeakINITIALIZE_DONT_EXIT);
    if (g_espeak_rate_hz > 0) espeak_SetSynthCallback(collect_samples);
  });
  return g_espeak_rate_hz;
}

// Must hold g_espeak_mutex.
std::string select_voice(const std::string& voice, int rate_wpm) {
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
    return fmt::format("'{}' is not an espeak-ng voice (espeak-ng --voices lists them)", voice);
  espeak_SetParameter(espeakRATE, std::clamp(rate_wpm, espeakRATE_MINIMUM, espeakRATE_MAXIMUM),
                      0);
  if (std::find(g_voices_ok.begin(), g_voices_ok.end(), voice) == g_voices_ok.end())
    g_voices_ok.push_back(voice);
  return {};
}

// Must hold g_espeak_mutex. Whether `voice` exists: asked once per process (espeak-ng reads
// every voice file to answer).
std::string check_voice(const std::string& voice, int rate_wpm) {
  if (std::find(g_voices_ok.begin(), g_voices_ok.end(), voice) != g_voices_ok.end()) return {};
  return select_voice(voice, rate_wpm);
}

}  // namespace

std::string synthesize_speech(std::string_view text, const std::string& voice, int rate_wpm,
                              std::vector<std::int16_t>& samples, int& sample_rate_hz) {
  samples.clear();
  sample_rate_hz = espeak_rate_hz();
  if (sample_rate_hz <= 0) return "espeak-ng did not initialise (is espeak-ng-data installed?)";
  std::lock_guard lock(g_espeak_mutex);
  if (g_prepared.valid) {
    g_prepared.valid = false;
    if (g_prepared.text == text && g_prepared.voice == voice && g_prepared.rate_wpm == rate_wpm) {
      samples.assign(g_prepared.samples.begin(), g_prepared.samples.end());
      return {};
    }
  }
  const std::string copy(text);  // espeak wants a NUL-terminated string
  if (std::string why = select_voice(voice, rate_wpm); !why.empty()) return why;
  const espeak_ERROR err = espeak_Synth(copy.c_str(), copy.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8, nullptr, &samples);
  if (err != EE_OK) return fmt::format("espeak_Synth failed (error {})", static_cast<int>(err));
  if (samples.empty()) return "espeak-ng produced no audio";
  return {};
}

std::string prepare_speech(std::string_view text, const std::string& voice, int rate_wpm) {
  std::vector<std::int16_t> samples;
  int rate_hz = 0;
  std::string why = synthesize_speech(text, voice, rate_wpm, samples, rate_hz);
  if (!why.empty()) return why;
  std::lock_guard lock(g_espeak_mutex);
  g_prepared = Prepared{true, std::string(text), voice, rate_wpm, std::move(samples)};
  return {};
}

// ---------------------------------------------------------------------------------------------
// ALSA playback

namespace {

// ALSA prints its own complaints ("cannot find card '0'") to stderr; we report the error value
// through the speech logger instead.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

}  // namespace

std::string play_speech(const std::string& device, const std::vector<std::int16_t>& samples,
                        int rate_hz) {
  static std::once_flag once;
  std::call_once(once, [] { snd_lib_error_set_handler(quiet_alsa); });
  snd_pcm_t* pcm = nullptr;
  int err = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_PLAYBACK, 0);
  if (err < 0) return fmt::format("ALSA device '{}': {}", device, snd_strerror(err));
  err = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1,
                           static_cast<unsigned>(rate_hz), 1, 200000);
  if (err < 0) {
    snd_pcm_close(pcm);
    return fmt::format("ALSA device '{}': {}", device, snd_strerror(err));
  }
  std::size_t at = 0;
  std::string why;
  while (at < samples.size()) {
    snd_pcm_sframes_t n = snd_pcm_writei(pcm, samples.data() + at, samples.size() - at);
    if (n < 0) n = snd_pcm_recover(pcm, static_cast<int>(n), 1);
    if (n < 0) {
      why = fmt::format("ALSA device '{}': {}", device, snd_strerror(static_cast<int>(n)));
      break;
    }
    at += static_cast<std::size_t>(n);
  }
  if (why.empty()) snd_pcm_drain(pcm);
  snd_pcm_close(pcm);
  return why;
}

// ---------------------------------------------------------------------------------------------
// Speaker

Speaker::Speaker(SpeakerParams params, Clock& clock)
    : params_(std::move(params)),
      clock_(clock),
      requests_(params_.queue_capacity),
      results_(params_.queue_capacity) {}

Speaker::~Speaker() { stop(); }

void Speaker::start() {
  if (worker_.joinable()) return;
  const int rate = espeak_rate_hz();
  if (rate <= 0)
    throw std::runtime_error("espeak-ng did not initialise (is espeak-ng-data installed?)");
  {
    std::lock_guard lock(g_espeak_mutex);
    if (std::string why = check_voice(params_.voice, params_.rate_wpm); !why.empty())
      throw std::runtime_error("output.speech.voice: " + why);
  }
  sample_rate_hz_.store(rate, std::memory_order_relaxed);
  samples_.reserve(static_cast<std::size_t>(rate) * 4);
  stop_.store(false, std::memory_order_relaxed);
  worker_ = std::thread([this] { run(); });
  logging::get("speech")->info("speech: voice {}, {} wpm, {} Hz, WAV files in {}, playback {}",
                               params_.voice, params_.rate_wpm, rate, params_.wav_dir,
                               params_.playback ? params_.device : std::string("off"));
}

void Speaker::stop() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  doorbell_.ring();
  worker_.join();
}

bool Speaker::say(std::string_view text, std::uint32_t seq) {
  if (text.empty() || text.size() > kMaxTextBytes) {
    rejected_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  Request r;
  r.seq = seq;
  r.text.assign(text);
  if (!requests_.try_push(r)) {
    rejected_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  doorbell_.ring();
  return true;
}

bool Speaker::poll(UtteranceResult& out) { return results_.try_pop(out); }

SpeakerStats Speaker::stats() const {
  SpeakerStats s;
  s.requested = requests_.pushed();
  s.rejected = rejected_.load(std::memory_order_relaxed);
  s.spoken = spoken_.load(std::memory_order_relaxed);
  s.failed = failed_.load(std::memory_order_relaxed);
  s.played = played_.load(std::memory_order_relaxed);
  s.results_dropped = results_.dropped();
  return s;
}

void Speaker::run() {
  Request r;
  while (!stop_.load(std::memory_order_acquire)) {
    while (!stop_.load(std::memory_order_acquire) && requests_.try_pop(r)) speak(r);
    doorbell_.wait(std::chrono::milliseconds(200));
  }
}

std::string Speaker::next_wav_path() {
  // Numbered from 001 in the order spoken; a number already on disk is skipped, never replaced.
  std::string path;
  std::error_code ec;
  do {
    path = (std::filesystem::path(params_.wav_dir) / fmt::format("speech-{:03d}.wav", ++wav_counter_))
               .string();
  } while (std::filesystem::exists(path, ec));
  return path;
}

void Speaker::speak(const Request& r) {
  auto log = logging::get("speech");
  UtteranceResult res;
  res.seq = r.seq;
  res.text.assign(r.text.view());
  res.started = clock_.now();
  int rate = 0;
  std::string why = synthesize_speech(r.text.view(), params_.voice, params_.rate_wpm, samples_, rate);
  res.sample_rate_hz = rate;
  res.samples = static_cast<std::uint32_t>(samples_.size());
  res.duration_s = rate > 0 ? static_cast<double>(samples_.size()) / rate : 0.0;
  if (why.empty()) {
    const std::string path = next_wav_path();
    res.wav_path.assign(path);
    why = write_wav_mono16(path, samples_, rate);
  }
  if (!why.empty()) {
    failed_.fetch_add(1, std::memory_order_relaxed);
    res.error.assign(why);
    log->error("speech: \"{}\": {}", r.text.view(), why);
  } else {
    res.ok = true;
    spoken_.fetch_add(1, std::memory_order_relaxed);
    const bool sounds = params_.playback || params_.pace_without_playback;
    if (sounds && params_.heard != nullptr)
      params_.heard->publish(SpeechHeard{clock_.now(), true, r.seq});
    if (params_.playback) {
      const std::string play_why = play_speech(params_.device, samples_, rate);
      if (play_why.empty()) {
        res.played = true;
        played_.fetch_add(1, std::memory_order_relaxed);
      } else {
        res.error.assign(play_why);
        if (!warned_no_device_) {
          log->warn("speech: cannot play ({}); speaking to WAV files only", play_why);
          warned_no_device_ = true;
        } else {
          log->debug("speech: cannot play ({})", play_why);
        }
      }
    }
    if (!res.played && params_.pace_without_playback) {
      // The utterance lasts as long as its audio, heard or not. Short sleeps keep stop() prompt.
      const Nanos end = res.started + from_seconds(res.duration_s);
      while (!stop_.load(std::memory_order_acquire)) {
        const Nanos now = clock_.now();
        if (now >= end) break;
        clock_.sleep_until(std::min(end, now + std::chrono::milliseconds(20)));
      }
    }
    if (sounds && params_.heard != nullptr)
      params_.heard->publish(SpeechHeard{clock_.now(), false, r.seq});
    log->info("speech: \"{}\" → {} ({:.2f} s{})", r.text.view(), res.wav_path.view(),
              res.duration_s, res.played ? ", played" : "");
  }
  res.finished = clock_.now();
  results_.try_push(res);
}

}  // namespace eyecontact::output
