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
  std::string pose;                     // learned | pnp; empty: the config's vision.pose
  std::string pose_model;               // a model file instead of the built-in one
};

int run_head_benchmark(const HeadBenchmarkOptions& o);

// `eyecontact head --train-pose OUT`: renders training heads (sim/pose_training.hpp), trains the
// learned pose and writes the model file.
struct PoseTrainCommandOptions {
  std::string out;
  std::string config;
  int frames = 28000;                   // the defaults are the built-in model's
  int epochs = 150;
  std::vector<int> hidden{64, 64};
  bool all_features = false;            // the landmarks and the box too, not only the PnP poses
  std::uint64_t seed = 11;
  int jobs = 0;
  std::string samples;  // a file of rendered samples: read if it exists, else written
};
int run_pose_training(const PoseTrainCommandOptions& o);

}  // namespace eyecontact::apps
