// EBM: one EyeRenderer::render of both eyes at the default 640×360 and at 1920×1080 (a
// projector). The eye thread renders at 30 Hz: budget 33 ms per frame, on its own thread.
#include <benchmark/benchmark.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "eyecontact/output/eye_renderer.hpp"

namespace {

using eyecontact::output::EyePose;
using eyecontact::output::EyeRenderer;
using eyecontact::output::EyeRendererParams;

void BM_EyeRender(benchmark::State& state) {
  EyeRendererParams p;
  p.width_px = static_cast<int>(state.range(0));
  p.height_px = static_cast<int>(state.range(1));
  const EyeRenderer renderer(p);
  cv::Mat frame;
  renderer.render({}, frame);
  int k = 0;
  for (auto _ : state) {
    // A moving gaze and a half-closed lid every 4th frame: the costly paths all run.
    const EyePose pose{0.5 * std::sin(0.05 * k), 0.2 * std::cos(0.05 * k), k % 4 == 0 ? 0.5 : 0.0};
    renderer.render(pose, frame);
    benchmark::DoNotOptimize(frame.data);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EyeRender)
    ->ArgNames({"w", "h"})
    ->Args({640, 360})
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond);

}  // namespace
