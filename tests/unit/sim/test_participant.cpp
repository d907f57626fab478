// VirtualParticipant: determinism, the scripted situations, and the response statistics the
// paper's tables give (docs/simulation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "eyecontact/behaviour/srm.hpp"
#include "eyecontact/sim/participant.hpp"
#include "eyecontact/sim/sensors.hpp"
#include "unit/sim/sim_support.hpp"

namespace eyecontact::sim {
namespace {

using test::kDt;
using test::kSituations;
using test::sim_config;

ParticipantParams params_for(const Config& c, Situation s, std::uint64_t seed) {
  ParticipantParams p = ParticipantParams::from_config(c);
  p.situation = s;
  p.seed = seed;
  return p;
}

// A scripted robot: HT at 3 s, HS at 8 s, RT at 13 s, BLINK at 14 s (1 s each), repeated.
ParticipantInput scripted_input(double t) {
  ParticipantInput in;
  const double phase = std::fmod(t, 20.0);
  in.set(Action::HT, phase >= 3.0 && phase < 4.0);
  in.set(Action::HS, phase >= 8.0 && phase < 9.0);
  in.set(Action::RT, phase >= 13.0 && phase < 14.0);
  in.set(Action::BLINK, phase >= 14.0 && phase < 17.0);
  return in;
}

std::vector<std::string> run_lines(std::uint64_t seed, Situation s, int steps) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  VirtualParticipant vp(room, params_for(c, s, seed));
  std::vector<std::string> lines;
  for (int i = 0; i < steps; ++i) {
    const ParticipantState& st = vp.step(scripted_input(i * kDt), kDt);
    Record r = make_truth_record(st.t_s, st);
    EXPECT_FALSE(r.overflowed());
    lines.emplace_back(r.line());
  }
  return lines;
}

TEST(VirtualParticipant, SameSeedGivesTheSameSession) {
  for (Situation s : kSituations) {
    const auto a = run_lines(7, s, 3600);  // two minutes at 30 Hz
    const auto b = run_lines(7, s, 3600);
    ASSERT_EQ(a, b) << to_string(s);
    const auto other = run_lines(8, s, 3600);
    EXPECT_NE(a, other) << to_string(s);
  }
}

TEST(VirtualParticipant, TruthRecordHasTheSpecFields) {
  const auto lines = run_lines(1, Situation::NPFOV, 1);
  const std::string& l = lines.front();
  for (const char* key : {"\"type\":\"truth\"", "\"head\":{", "\"yaw_deg\"", "\"body\":{",
                          "\"theta_deg\"", "\"target\":\"P", "\"looking_at_robot\":false",
                          "\"field_of_view\":\"NPFOV\""})
    EXPECT_NE(l.find(key), std::string::npos) << key << " in " << l;
}

// Each --situation keeps MR in the intended part of the visual field, and the SRM, fed by the
// simulated head tracker (3° noise) and the true body, recognises that situation.
TEST(VirtualParticipant, EachScriptedSituationHoldsMostOfTheTime) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  for (Situation s : kSituations) {
    VirtualParticipant vp(room, params_for(c, s, 3));
    HeadSensor sensor(room, HeadSensorParams::from_config(c));
    SrmParams sp;
    sp.robot_head = c.frames.robot_head;
    sp.robot_head_height_m = c.frames.robot_head_height_m;
    Srm srm(sp);
    int steps = 0, fov_ok = 0, rules_ok = 0, recognised_ok = 0, paintings = 0, last_painting = 0;
    for (int i = 0; i < 3600; ++i) {
      const ParticipantState& st = vp.step({}, kDt);
      const Nanos now = from_seconds(st.t_s);
      srm.on_head(sensor.observe(st, now, kDt));
      BodySet bodies;
      bodies.stamp = now;
      bodies.count = 1;
      bodies.bodies[0].pose = st.body;
      bodies.bodies[0].confidence = 1.0;
      srm.on_bodies(bodies);
      const SituationEstimate e = srm.estimate(now);
      ++steps;
      fov_ok += st.field_of_view == s;
      rules_ok += room.srm_situation(st.body, st.head_yaw_rad, st.head_pitch_rad) == s;
      recognised_ok += e.recognised == s;
      if (st.painting != last_painting) ++paintings;
      last_painting = st.painting;
      ASSERT_FALSE(st.looking_at_robot);  // no robot action, no gaze at the robot
    }
    const double fov = double(fov_ok) / steps, rules = double(rules_ok) / steps,
                 recognised = double(recognised_ok) / steps;
    std::printf("[ measure ] %-5s MR in that field %.3f, SRM rules on truth %.3f, SRM on the "
                "simulated tracker %.3f, painting changes %d in 120 s\n",
                std::string(to_string(s)).c_str(), fov, rules, recognised, paintings);
    EXPECT_GT(fov, 0.97) << to_string(s);
    EXPECT_GT(rules, 0.95) << to_string(s);
    EXPECT_GT(recognised, 0.80) << to_string(s);
    // Dwell times of seconds: 120 s / ~4 s ≈ 30 changes (one painting only in CFOV).
    if (room.painting_group(s).size() > 1) {
      EXPECT_GT(paintings, 15) << to_string(s);
      EXPECT_LT(paintings, 50) << to_string(s);
    }
  }
}

// One trial: the participant views paintings for a while, then the robot starts `action`
// (flag on for 1 s) and blinks `blink_after_s` after the gaze starts (negative: never).
struct Trial {
  Situation fov_at_onset = Situation::UNKNOWN;
  bool responded = false;      // looked at MR within 4 s of the onset
  double latency_s = -1.0;     // onset → the turn toward MR begins
  double crossing_s = -1.0;    // onset → looking at MR
  double gaze_s = -1.0;        // gaze start → looking away
};

Trial run_trial(const SimRoom& room, const ParticipantParams& p, Action action,
                double blink_after_s) {
  VirtualParticipant vp(room, p);
  Trial t;
  const int pre = 3 + static_cast<int>(p.seed % 30);  // onsets at different moments of a dwell
  for (int i = 0; i < pre; ++i) vp.step({}, kDt);
  const double onset = vp.state().t_s + kDt;  // the participant time of the onset step
  t.fov_at_onset = vp.state().field_of_view;
  double gaze_start = -1.0;
  for (int i = 0; i < 30 * 12; ++i) {
    ParticipantInput in;
    const double now = vp.state().t_s;
    in.set(action, now + kDt - onset < 1.0);
    if (gaze_start >= 0.0 && blink_after_s >= 0.0 && now - gaze_start >= blink_after_s)
      in.set(Action::BLINK, now - gaze_start < blink_after_s + 3.0);
    const ParticipantState& st = vp.step(in, kDt);
    if (st.turn_start_s >= onset && t.latency_s < 0.0) t.latency_s = st.turn_start_s - onset;
    if (st.looking_at_robot && gaze_start < 0.0) {
      gaze_start = st.t_s;
      t.crossing_s = st.t_s - onset;
      t.responded = t.crossing_s <= 4.0;
    }
    if (gaze_start >= 0.0 && !st.looking_at_robot) {
      t.gaze_s = st.t_s - gaze_start;
      break;
    }
    if (gaze_start < 0.0 && st.t_s - onset > 4.5) break;  // no response
  }
  return t;
}

TEST(VirtualParticipant, ResponseProbabilitiesReproduceTheTable) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  constexpr int kTrials = 2000;
  const Action actions[] = {Action::HT, Action::HS, Action::RT, Action::BLINK};
  std::uint64_t seed = 1000;
  for (Action a : actions) {
    for (Situation s : kSituations) {
      const ParticipantParams base = params_for(c, s, 0);
      const double p = base.probability(a, s);
      int responded = 0;
      for (int k = 0; k < kTrials; ++k) {
        ParticipantParams pp = base;
        pp.seed = seed++;
        const Trial t = run_trial(room, pp, a, -1.0);
        ASSERT_EQ(t.fov_at_onset, s);
        responded += t.responded;
        // Every response comes within the robot's 4 s wait (§4.3).
        if (t.crossing_s >= 0.0) {
          ASSERT_LE(t.crossing_s, 4.0);
        }
      }
      const double measured = double(responded) / kTrials;
      const double se = std::sqrt(p * (1.0 - p) / kTrials);
      std::printf("[ measure ] p(%s | %s): configured %.2f, measured %.4f (±%.4f)\n",
                  std::string(to_string(a)).c_str(), std::string(to_string(s)).c_str(), p,
                  measured, se);
      EXPECT_NEAR(measured, p, 4.0 * se + 1e-9) << to_string(a) << " " << to_string(s);
    }
  }
}

// E[clamp(N(μ, σ), lo, hi)].
double clipped_normal_mean(double mu, double sd, double lo, double hi) {
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi); };
  const double a = (lo - mu) / sd, b = (hi - mu) / sd;
  return lo * Phi(a) + hi * (1.0 - Phi(b)) + mu * (Phi(b) - Phi(a)) + sd * (phi(a) - phi(b));
}

struct Stats {
  double mean = 0.0, sd = 0.0, min = 1e9, max = -1e9;
  int n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  for (double x : v) {
    s.mean += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean /= s.n;
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (s.n - 1));
  return s;
}

TEST(VirtualParticipant, LatenciesAndGazeTimesHaveTheConfiguredDistributions) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  const SimParticipantConfig& b = c.sim.participant;
  std::vector<double> latency, gaze_m3, gaze_m4;
  std::uint64_t seed = 50000;
  for (int k = 0; k < 2000; ++k) {
    // HS in CFOV always gets a response (p = 1): every trial measures a latency and a gaze.
    ParticipantParams p = params_for(c, Situation::CFOV, seed++);
    const Trial m3 = run_trial(room, p, Action::HS, -1.0);  // M3: no blink after the crossing
    ASSERT_TRUE(m3.responded);
    latency.push_back(m3.latency_s);
    gaze_m3.push_back(m3.gaze_s);
    p.seed = seed++;
    const Trial m4 = run_trial(room, p, Action::HS, 0.15);  // M4: the FSM blinks ~0.15 s later
    ASSERT_TRUE(m4.responded);
    gaze_m4.push_back(m4.gaze_s);
  }
  const Stats l = stats(latency), g3 = stats(gaze_m3), g4 = stats(gaze_m4);
  const double l_expected =
      clipped_normal_mean(b.latency_mean_s, b.latency_sd_s, b.latency_min_s, b.latency_max_s);
  std::printf("[ measure ] latency mean %.3f s (expected %.3f), sd %.3f, range %.2f–%.2f s\n",
              l.mean, l_expected, l.sd, l.min, l.max);
  std::printf("[ measure ] gaze without blink %.3f s (sd %.3f); after a blink %.3f s (sd %.3f)\n",
              g3.mean, g3.sd, g4.mean, g4.sd);
  // Step quantisation: events land on 1/30 s ticks (up to one tick late, ~half on average).
  EXPECT_NEAR(l.mean, l_expected + kDt / 2, 4.0 * l.sd / std::sqrt(l.n) + kDt / 2);
  EXPECT_GE(l.min, b.latency_min_s - 1e-9);
  EXPECT_LE(l.max, b.latency_max_s + kDt + 1e-9);
  EXPECT_NEAR(g3.mean, b.gaze_mean_s, 4.0 * b.gaze_sd_s / std::sqrt(g3.n) + kDt);
  EXPECT_NEAR(g3.sd, b.gaze_sd_s, 0.02);
  EXPECT_NEAR(g4.mean, b.gaze_blink_mean_s, 4.0 * b.gaze_blink_sd_s / std::sqrt(g4.n) + kDt);
  EXPECT_NEAR(g4.sd, b.gaze_blink_sd_s, 0.04);
}

TEST(VirtualParticipant, ReturnsToThePaintingsAfterTheGaze) {
  const Config c = sim_config();
  const SimRoom room(SimRoomParams::from_config(c));
  VirtualParticipant vp(room, params_for(c, Situation::OFOV, 11));
  bool gazed = false;
  ParticipantInput in;
  in.set(Action::RT, true);  // p(RT | OFOV) = 0.9; seed 11 answers it
  for (int i = 0; i < 30 * 10; ++i) {
    const ParticipantState& st = vp.step(in, kDt);
    gazed |= st.looking_at_robot;
    if (st.looking_at_robot) {
      // Looking at MR: head straight at it, and the robot in CFOV of the participant.
      EXPECT_NEAR(st.alpha_rad, 0.0, 1e-9);
      EXPECT_EQ(st.field_of_view, Situation::CFOV);
    }
  }
  ASSERT_TRUE(gazed);
  const ParticipantState& st = vp.state();
  EXPECT_EQ(st.target, GazeTarget::kPainting);
  EXPECT_TRUE(st.on_target);
  EXPECT_EQ(st.field_of_view, Situation::OFOV);
  EXPECT_TRUE(st.painting == 6 || st.painting == 7);
}

TEST(VirtualParticipant, RefusesALayoutWithoutThePaintingGroup) {
  Config c = sim_config();
  for (double& b : c.sim.paintings.bearing_rad) b = deg_to_rad(10.0);  // all in FPFOV
  const SimRoom room(SimRoomParams::from_config(c));
  EXPECT_THROW(VirtualParticipant(room, params_for(c, Situation::CFOV, 1)), std::invalid_argument);
  EXPECT_NO_THROW(VirtualParticipant(room, params_for(c, Situation::FPFOV, 1)));
}

}  // namespace
}  // namespace eyecontact::sim
