#pragma once
// Test support for the BTM: scans of scripted people produced by the URG emulator itself — a
// scip::RoomScene (walls, ellipse bodies, the sensor's range noise and mm quantisation) behind a
// scip::UrgModel streaming MD blocks, parsed back by the driver's SCIP codec. What the tracker
// sees is byte for byte what it would see from the emulated device on a pseudo-terminal.

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "eyecontact/core/observations.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"
#include "eyecontact/devices/scip/request.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "test_support/scan_synth.hpp"

namespace eyecontact::test {

class UrgSceneScans {
 public:
  // The laser at the room origin looking along +x (the default laser pose of the tracker).
  // noise_scale: σ as a fraction of the datasheet accuracy (RoomSceneConfig::range_noise_scale).
  UrgSceneScans(std::uint64_t seed, double noise_scale = 0.5)
      : scene_(room(seed, noise_scale)), model_(model_config(seed), scene_) {
    scip::ScanParams p;
    p.start = static_cast<std::uint16_t>(scip::kUrg04lxFirstMeasuredStep);
    p.end = static_cast<std::uint16_t>(scip::kUrg04lxLastMeasuredStep);
    p.cluster = 1;
    const std::string request = scip::encode_request(scip::Request::md(p));
    model_.receive(std::string_view(request), Nanos{0});
    drain();
  }

  // The next scan (10 Hz) with the people at these poses; false if the codec rejected it.
  bool next(std::span<const SynthBody> bodies, LaserScan& out) {
    ellipses_.clear();
    for (const SynthBody& b : bodies) {
      // SceneEllipse's angle is that of the a (shoulder) axis; a body faces along b.
      ellipses_.push_back(scip::SceneEllipse{b.x_m, b.y_m, b.theta_rad + kPi / 2.0, b.a_m, b.b_m});
    }
    scene_.set_ellipses(ellipses_);
    ++k_;
    model_.advance(scip::kUrg04lxScanPeriod * k_);
    have_ = false;
    out_ = &out;
    drain();
    if (have_) out.stamp = scip::kUrg04lxScanPeriod * k_;
    return have_;
  }

 private:
  static scip::RoomSceneConfig room(std::uint64_t seed, double noise_scale) {
    scip::RoomSceneConfig c;
    c.width_m = 7.0;
    c.depth_m = 6.5;
    c.laser_to_back_wall_m = 0.5;
    c.range_noise_scale = noise_scale;
    c.noise_seed = seed;
    return c;
  }
  static scip::UrgModelConfig model_config(std::uint64_t seed) {
    scip::UrgModelConfig c;
    c.boot_in_scip2 = true;
    c.seed = seed;
    return c;
  }
  void drain() {
    const std::string bytes = model_.take_output();
    parser_.feed_all(std::span<const char>(bytes.data(), bytes.size()),
                     [&](const scip::Reply& reply) {
                       if (out_ == nullptr) return;
                       if (scip::decode_scan(reply, *out_) == scip::DecodeError::kNone)
                         have_ = true;
                     });
  }

  scip::RoomScene scene_;
  scip::UrgModel model_;
  scip::ReplyParser parser_;
  std::vector<scip::SceneEllipse> ellipses_;
  std::int64_t k_ = 0;
  LaserScan* out_ = nullptr;
  bool have_ = false;
};

}  // namespace eyecontact::test
