// Speaker (RT) with real espeak-ng audio: the WAV file is a valid RIFF/PCM file of plausible
// length and not silent, texts and rates change the duration, say() never blocks, and a missing
// sound device is a reported value, not a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/output/speaker.hpp"
#include "eyecontact/output/wav.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::output {
namespace {

using test_support::TempDir;

double rms(const std::vector<std::int16_t>& s) {
  double sum = 0;
  for (std::int16_t v : s) sum += static_cast<double>(v) * v;
  return s.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(s.size()));
}

std::uint32_t u32(const std::vector<char>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}
std::uint16_t u16(const std::vector<char>& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) |
                                    (static_cast<unsigned char>(b[at + 1]) << 8));
}

struct Wav {
  int rate_hz = 0;
  std::vector<std::int16_t> samples;
};

// Parses a canonical 44-byte-header WAV written by write_wav_mono16, checking every field.
Wav read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Wav w;
  EXPECT_GE(b.size(), 44u);
  if (b.size() < 44) return w;
  EXPECT_EQ(std::string(b.data(), 4), "RIFF");
  EXPECT_EQ(u32(b, 4), b.size() - 8);
  EXPECT_EQ(std::string(b.data() + 8, 8), "WAVEfmt ");
  EXPECT_EQ(u32(b, 16), 16u);
  EXPECT_EQ(u16(b, 20), 1u);   // PCM
  EXPECT_EQ(u16(b, 22), 1u);   // mono
  w.rate_hz = static_cast<int>(u32(b, 24));
  EXPECT_EQ(u32(b, 28), u32(b, 24) * 2);  // bytes per second
  EXPECT_EQ(u16(b, 32), 2u);   // block align
  EXPECT_EQ(u16(b, 34), 16u);  // bits
  EXPECT_EQ(std::string(b.data() + 36, 4), "data");
  EXPECT_EQ(u32(b, 40), b.size() - 44);
  w.samples.resize((b.size() - 44) / 2);
  std::memcpy(w.samples.data(), b.data() + 44, w.samples.size() * 2);
  return w;
}

double synth_seconds(const std::string& text, int rate_wpm = 150) {
  std::vector<std::int16_t> s;
  int rate = 0;
  const std::string why = synthesize_speech(text, "en-us", rate_wpm, s, rate);
  EXPECT_EQ(why, "");
  return rate > 0 ? static_cast<double>(s.size()) / rate : 0.0;
}

TEST(Speech, ExcuseMeIsPlausibleAndNotSilent) {
  std::vector<std::int16_t> s;
  int rate = 0;
  ASSERT_EQ(synthesize_speech("excuse me", "en-us", 150, s, rate), "");
  EXPECT_EQ(rate, 22050);
  const double seconds = static_cast<double>(s.size()) / rate;
  EXPECT_GT(seconds, 0.4);
  EXPECT_LT(seconds, 2.0);
  EXPECT_GT(rms(s), 500.0);  // of 32767: speech, not silence
}

TEST(Speech, TextAndRateChangeTheDuration) {
  const double short_s = synth_seconds("excuse me");
  const double long_s = synth_seconds("excuse me, could you please look at me for a moment");
  EXPECT_GT(long_s, short_s + 1.0);
  EXPECT_LT(synth_seconds("excuse me", 300), 0.8 * short_s);
}

// Synthesises `texts` in turn in a forked child (what this process has synthesised is inherited,
// so use texts it has not) and returns the samples of the last one.
std::vector<std::int16_t> synthesised_in_a_child(const std::vector<std::string>& texts,
                                                 const std::string& file) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<std::int16_t> s;
    int rate = 0;
    for (const std::string& t : texts)
      if (!synthesize_speech(t, "en-us", 150, s, rate).empty()) ::_exit(1);
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(s.data()),
              static_cast<std::streamsize>(s.size() * sizeof(std::int16_t)));
    ::_exit(out ? 0 : 1);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0)
    return {};
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::vector<std::int16_t> s(bytes.size() / sizeof(std::int16_t));
  std::memcpy(s.data(), bytes.data(), s.size() * sizeof(std::int16_t));
  return s;
}

TEST(Speech, APreparedUtteranceIsTheSynthesisTheForkWouldHaveMade) {
  // espeak-ng's output depends on what it said before (the same text twice: other samples), so
  // a study's parent that synthesises ahead must hand each fork exactly the synthesis the fork
  // would make first, and nothing later.
  TempDir dir;
  const auto fresh = synthesised_in_a_child({"pardon me, over here"}, dir.path() + "/a");
  ASSERT_FALSE(fresh.empty());
  ASSERT_EQ(prepare_speech("pardon me, over here", "en-us", 150), "");
  EXPECT_EQ(synthesised_in_a_child({"pardon me, over here"}, dir.path() + "/b"), fresh)
      << "the fork's utterance is not the one it would have synthesised";
  EXPECT_FALSE(synthesised_in_a_child({"something else", "pardon me, over here"},
                                      dir.path() + "/c").empty());
  std::vector<std::int16_t> s;
  int rate = 0;
  ASSERT_EQ(synthesize_speech("pardon me, over here", "en-us", 150, s, rate), "");
  EXPECT_EQ(s, fresh);  // the prepared one, once
  ASSERT_EQ(synthesize_speech("pardon me, over here", "en-us", 150, s, rate), "");
  EXPECT_NE(s, fresh) << "a second utterance must be synthesised anew, as espeak-ng would";
  EXPECT_NE(prepare_speech("hello", "no-such-voice", 150).find("no-such-voice"),
            std::string::npos);
}

TEST(Speech, UnknownVoiceIsAnError) {
  std::vector<std::int16_t> s;
  int rate = 0;
  const std::string why = synthesize_speech("hello", "no-such-voice", 150, s, rate);
  EXPECT_NE(why.find("no-such-voice"), std::string::npos) << why;
  SpeakerParams p;
  p.voice = "no-such-voice";
  SteadyClock clock;
  Speaker sp(p, clock);
  EXPECT_THROW(sp.start(), std::runtime_error);
}

TEST(Wav, WritesAValidFileAndReportsErrors) {
  TempDir dir;
  const std::vector<std::int16_t> s{0, 1000, -1000, 32767, -32768};
  ASSERT_EQ(write_wav_mono16(dir.path() + "/a.wav", s, 16000), "");
  const Wav w = read_wav(dir.path() + "/a.wav");
  EXPECT_EQ(w.rate_hz, 16000);
  EXPECT_EQ(w.samples, s);
  const std::string why = write_wav_mono16(dir.path() + "/no/such/dir/a.wav", s, 16000);
  EXPECT_NE(why.find("no/such/dir/a.wav"), std::string::npos) << why;
}

// Polls until a result arrives (the loop's side of the Speaker).
bool wait_result(Speaker& sp, UtteranceResult& out, double timeout_s = 20.0) {
  SteadyClock clock;
  const Nanos end = clock.now() + from_seconds(timeout_s);
  while (clock.now() < end) {
    if (sp.poll(out)) return true;
    clock.sleep_until(clock.now() + std::chrono::milliseconds(5));
  }
  return false;
}

TEST(Speaker, SayReturnsAtOnceAndTheWavArrivesWithItsReport) {
  TempDir dir;
  SpeakerParams p;
  p.wav_dir = dir.path();
  p.playback = false;
  SteadyClock clock;
  Speaker sp(p, clock);
  sp.start();
  EXPECT_EQ(sp.sample_rate_hz(), 22050);

  const Nanos t0 = clock.now();
  ASSERT_TRUE(sp.say("excuse me", 41));
  const Nanos returned = clock.now();
  UtteranceResult early;
  EXPECT_FALSE(sp.poll(early)) << "a result before the utterance could have been spoken";

  UtteranceResult r;
  ASSERT_TRUE(wait_result(sp, r));
  // say() hands the utterance over: synthesis and the paced 0.9 s happen on the worker, so the
  // call returns in a small part of the time the worker takes (a queue push: microseconds, in
  // release and under the sanitizers alike; a call that waited for the worker would take all of
  // it). Relative to the worker's own time, so a loaded machine does not make it fail.
  EXPECT_LT(returned, r.finished);
  EXPECT_LT(to_seconds(returned - t0), 0.1 * to_seconds(r.finished - r.started))
      << "say() took " << to_seconds(returned - t0) * 1e3 << " ms";
  EXPECT_TRUE(r.ok) << r.error.view();
  EXPECT_FALSE(r.played);
  EXPECT_EQ(r.seq, 41u);
  EXPECT_EQ(r.text.view(), "excuse me");
  EXPECT_EQ(std::filesystem::path(std::string(r.wav_path.view())).filename(), "speech-001.wav");
  EXPECT_GT(r.duration_s, 0.4);
  EXPECT_LT(r.duration_s, 2.0);
  EXPECT_NEAR(r.duration_s, static_cast<double>(r.samples) / r.sample_rate_hz, 1e-12);
  // Paced: the report comes when the audio would have ended.
  EXPECT_GE(to_seconds(r.finished - r.started), r.duration_s - 0.005);
  EXPECT_GE(r.started, t0);

  const Wav w = read_wav(std::string(r.wav_path.view()));
  EXPECT_EQ(w.rate_hz, 22050);
  EXPECT_EQ(w.samples.size(), r.samples);
  EXPECT_GT(rms(w.samples), 500.0);

  ASSERT_TRUE(sp.say("look at me please", 42));
  ASSERT_TRUE(wait_result(sp, r));
  EXPECT_EQ(r.seq, 42u);
  EXPECT_EQ(std::filesystem::path(std::string(r.wav_path.view())).filename(), "speech-002.wav");
  sp.stop();
  const SpeakerStats st = sp.stats();
  EXPECT_EQ(st.requested, 2u);
  EXPECT_EQ(st.spoken, 2u);
  EXPECT_EQ(st.failed, 0u);
}

TEST(Speaker, MissingSoundDeviceIsReportedNotFatal) {
  TempDir dir;
  SpeakerParams p;
  p.wav_dir = dir.path();
  p.playback = true;
  p.device = "eyecontact_no_such_pcm";  // never exists: ALSA refuses to open it
  SteadyClock clock;
  Speaker sp(p, clock);
  sp.start();
  for (std::uint32_t seq = 1; seq <= 2; ++seq) {
    ASSERT_TRUE(sp.say("excuse me", seq));
    UtteranceResult r;
    ASSERT_TRUE(wait_result(sp, r));
    EXPECT_TRUE(r.ok);
    EXPECT_FALSE(r.played);
    EXPECT_NE(r.error.view().find("eyecontact_no_such_pcm"), std::string::npos) << r.error.view();
    EXPECT_TRUE(std::filesystem::exists(std::string(r.wav_path.view())));
    EXPECT_GE(to_seconds(r.finished - r.started), r.duration_s - 0.005);  // paced all the same
  }
  EXPECT_EQ(sp.stats().played, 0u);
}

TEST(Speaker, RejectsWhatDoesNotFitAndStopsPromptly) {
  TempDir dir;
  SpeakerParams p;
  p.wav_dir = dir.path();
  p.playback = false;
  p.queue_capacity = 2;
  SteadyClock clock;
  Speaker sp(p, clock);
  EXPECT_FALSE(sp.say(""));
  EXPECT_FALSE(sp.say(std::string(Speaker::kMaxTextBytes + 1, 'a')));
  sp.start();
  int accepted = 0;
  for (int k = 0; k < 10; ++k) accepted += sp.say("excuse me", static_cast<std::uint32_t>(k));
  EXPECT_LE(accepted, 4);
  EXPECT_GE(sp.stats().rejected, 2u + 6u);
  // Mid-utterance: the first one is synthesised and written, the worker is in its paced wait
  // (as long as the audio, ≈ 0.6 s).
  const Nanos give_up = clock.now() + std::chrono::seconds(20);
  while (sp.stats().spoken == 0 && clock.now() < give_up)
    clock.sleep_until(clock.now() + std::chrono::milliseconds(1));
  ASSERT_GE(sp.stats().spoken, 1u) << "nothing spoken within 20 s";
  const Nanos t0 = clock.now();
  sp.stop();  // the paced wait ends at once; queued ones are dropped
  EXPECT_LT(to_seconds(clock.now() - t0), 1.0);
  UtteranceResult r;
  int results = 0;
  while (sp.poll(r)) ++results;
  EXPECT_GE(results, 1);  // the one in progress finished and reported
  EXPECT_LE(results, accepted);
}

}  // namespace
}  // namespace eyecontact::output
