#pragma once
// `eyecontact head --benchmark rendered`: options and entry point (head_benchmark.cpp).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace eyecontact::apps {

struct HeadBenchmarkOptions {
  std::string kind;                     // "rendered"
  std::string config;
  bool json = false;
  std::string detector;                 // empty: the config's vision.detector
  bool quick = false;                   // 15° yaw steps, pitch {−15, 0, 15}, roll 0, 1 and 2 m
  int textures = 3;
  std::vector<std::string> portraits;   // instead of the packaged ones
  int jobs = 0;                         // 0: one per core
  std::uint64_t seed = 1;
  std::string save_frames;              // folder for some of the rendered frames (PNG)
  int save_every = 97;
  std::vector<double> distances_m;      // instead of the grid's (or --quick's) distances
};

int run_head_benchmark(const HeadBenchmarkOptions& o);

}  // namespace eyecontact::apps
