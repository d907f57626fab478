// The BTM's accuracy table (docs/tracking.md, "Accuracy"): every scenario of
// test_support/btm_scenarios.hpp × particle count → θ RMS, position RMS, their maxima, identity
// switches, particles in use and the time of one tracker update, over seeds 1..N.
//
//   btm_accuracy [--seeds N] [--particles LIST] [--scenario TEXT] [--set NAME=VALUE]...
//     --particles  comma-separated: a number fixes the count (min_particles = particles = N),
//                  `adaptive` is the default configuration (KLD-sampling between min_particles
//                  and body.particles); default "250,1000,adaptive"
//     --scenario   only scenarios whose name contains TEXT
//     --set        a tracker parameter for a sweep: beam_sigma_m, beam_independent_rays,
//                  beam_clip_m, beam_window_margin_m, beam_max_rays, heading_sigma_deg, heading_speed_m_s,
//                  kld_epsilon, kld_bin_m, kld_bin_deg, min_particles, particles,
//                  angular_accel_noise_deg_s2, accel_noise_m_s2
// Prints a Markdown table; exit 2 on a bad argument.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "test_support/btm_scenarios.hpp"

namespace {

using eyecontact::BodyTrackerParams;
using eyecontact::deg_to_rad;
using eyecontact::rad_to_deg;

int usage(const char* why) {
  std::fprintf(stderr,
               "btm_accuracy: %s\nusage: btm_accuracy [--seeds N] [--particles LIST] "
               "[--scenario TEXT] [--set NAME=VALUE]...\n",
               why);
  return 2;
}

bool set_param(BodyTrackerParams& p, const std::string& name, double v) {
  const std::map<std::string, double*> direct{
      {"beam_sigma_m", &p.beam_sigma_m},
      {"beam_independent_rays", &p.beam_independent_rays},
      {"beam_clip_m", &p.beam_clip_m},
      {"beam_window_margin_m", &p.beam_window_margin_m},
      {"heading_speed_m_s", &p.heading_speed_m_s},
      {"kld_epsilon", &p.kld_epsilon},
      {"kld_bin_m", &p.kld_bin_m},
      {"kld_z", &p.kld_z},
      {"accel_noise_m_s2", &p.accel_noise_m_s2}};
  if (auto it = direct.find(name); it != direct.end()) {
    *it->second = v;
    return true;
  }
  if (name == "heading_sigma_deg") p.heading_sigma_rad = deg_to_rad(v);
  else if (name == "kld_bin_deg") p.kld_bin_rad = deg_to_rad(v);
  else if (name == "angular_accel_noise_deg_s2") p.angular_accel_noise_rad_s2 = deg_to_rad(v);
  else if (name == "min_particles") p.min_particles = static_cast<int>(v);
  else if (name == "beam_max_rays") p.beam_max_rays = static_cast<int>(v);
  else if (name == "particles") p.particles = static_cast<int>(v);
  else return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  std::string particles = "250,1000,adaptive";
  std::string only;
  BodyTrackerParams base;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage(("missing a value after " + a).c_str());
    const std::string v = argv[++i];
    if (a == "--seeds") {
      seeds = std::atoi(v.c_str());
      if (seeds < 1) return usage("--seeds: a number ≥ 1");
    } else if (a == "--particles") {
      particles = v;
    } else if (a == "--scenario") {
      only = v;
    } else if (a == "--set") {
      const auto eq = v.find('=');
      char* end = nullptr;
      const double value = eq == std::string::npos ? 0.0 : std::strtod(v.c_str() + eq + 1, &end);
      if (eq == std::string::npos || end == v.c_str() + eq + 1 ||
          !set_param(base, v.substr(0, eq), value)) {
        return usage(("--set: unknown parameter or value in " + v).c_str());
      }
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  std::vector<std::string> counts;
  for (std::size_t b = 0; b <= particles.size();) {
    const std::size_t e = std::min(particles.find(',', b), particles.size());
    counts.push_back(particles.substr(b, e - b));
    b = e + 1;
  }
  std::printf("| scenario | particles | θ RMS (max) | θ bias | position RMS (max) | id switches | "
              "missed | particles in use | update |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const eyecontact::test::BtmScenario& sc : eyecontact::test::btm_scenarios()) {
    if (!only.empty() && sc.name.find(only) == std::string::npos) continue;
    for (const std::string& c : counts) {
      BodyTrackerParams p = base;
      if (c != "adaptive") {
        const int n = std::atoi(c.c_str());
        if (n < 1) return usage(("--particles: a count or `adaptive`, not " + c).c_str());
        p.particles = n;
        p.min_particles = n;
      }
      const eyecontact::test::BtmErrors e = eyecontact::test::run_btm(sc, p, seeds);
      std::printf("| %s | %s | %.1f° (%.1f°) | %+.1f° | %.1f mm (%.1f mm) | %d | %d | %.0f | "
                  "%.0f µs |\n",
                  sc.name.c_str(),
                  c == "adaptive"
                      ? ("adaptive " + std::to_string(p.min_particles) + "–" +
                         std::to_string(p.particles)).c_str()
                      : c.c_str(),
                  rad_to_deg(e.rms_theta_rad), rad_to_deg(e.max_theta_rad),
                  rad_to_deg(e.mean_theta_rad), e.rms_pos_m * 1e3,
                  e.max_pos_m * 1e3, e.id_switches, e.missing, e.mean_particles,
                  e.update_s * 1e6);
      std::fflush(stdout);
    }
  }
  std::printf("\nseeds 1–%d (tracker seed s, emulator noise seed s + 500); errors after the first "
              "second, while the person is in full view\n",
              seeds);
  return 0;
}
