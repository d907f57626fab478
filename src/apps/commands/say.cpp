// `eyecontact say TEXT [--wav FILE] [--play]`: the reference term (RT) through the same espeak-ng
// path as the daemon — check the voice and the loudspeaker in the lab, or make a WAV. Voice and
// rate from the config's output.speech unless given. Prints the duration and the sample count.
// Exit 0 ok, 1 synthesis, WAV or playback failed, 2 bad flags, 78 config error.

#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/output/speaker.hpp"
#include "eyecontact/output/wav.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

struct SayOptions {
  std::string text;
  std::string config;
  std::string wav;
  std::string voice;
  int rate_wpm = 0;
  bool play = false;
  std::string device;
};

int run_say(const SayOptions& o) {
  using namespace eyecontact;
  const std::optional<Config> loaded = apps::load_tool_config(o.config);
  if (!loaded) return eyecontact::kExitConfig;
  const Config& config = *loaded;
  const SpeechConfig& s = config.output.speech;
  const std::string text = o.text.empty() ? s.text : o.text;
  const std::string voice = o.voice.empty() ? s.voice : o.voice;
  const int rate_wpm = o.rate_wpm > 0 ? o.rate_wpm : s.rate_wpm;
  std::vector<std::int16_t> samples;
  int rate_hz = 0;
  SteadyClock clock;
  const Nanos t0 = clock.now();
  if (std::string why = output::synthesize_speech(text, voice, rate_wpm, samples, rate_hz);
      !why.empty()) {
    std::cerr << "eyecontact say: " << why << "\n";
    return eyecontact::kExitFailure;
  }
  const double synth_ms = to_seconds(clock.now() - t0) * 1e3;
  std::cout << fmt::format("\"{}\": {:.3f} s, {} samples at {} Hz ({}, {} wpm), synthesised in "
                           "{:.0f} ms\n",
                           text, static_cast<double>(samples.size()) / rate_hz, samples.size(),
                           rate_hz, voice, rate_wpm, synth_ms);
  int rc = 0;
  if (!o.wav.empty()) {
    if (std::string why = output::write_wav_mono16(o.wav, samples, rate_hz); !why.empty()) {
      std::cerr << "eyecontact say: " << why << "\n";
      rc = 1;
    }
  }
  if (o.play) {
    const std::string device = o.device.empty() ? s.device : o.device;
    if (std::string why = output::play_speech(device, samples, rate_hz); !why.empty()) {
      std::cerr << "eyecontact say: cannot play: " << why << "\n";
      rc = 1;
    }
  }
  return rc;
}

}  // namespace

EYECONTACT_COMMAND(add_say) {
  static SayOptions o;
  auto* cmd = root.add_subcommand("say", "speak a text with espeak-ng like the RT action does");
  cmd->add_option("TEXT", o.text, "what to say (default: output.speech.text, \"excuse me\")");
  cmd->add_option("--wav", o.wav, "write 16-bit mono PCM WAV here");
  cmd->add_flag("--play", o.play, "play it on the sound device (output.speech.device)");
  cmd->add_option("--device", o.device, "ALSA PCM for --play (default: output.speech.device)");
  cmd->add_option("--voice", o.voice, "espeak-ng voice (default: output.speech.voice)");
  cmd->add_option("--rate-wpm", o.rate_wpm, "words per minute, 80 … 450 (default: config)")
      ->check(CLI::Range(80, 450));
  cmd->add_option("--config", o.config, "YAML config; default: the embedded robot config");
  cmd->footer("\nExit codes: 0 ok; 1 synthesis, WAV or playback failed; 2 bad command line; 78 "
              "config error.");
  cmd->callback([&ctx] { ctx.exit_code = run_say(o); });
}
