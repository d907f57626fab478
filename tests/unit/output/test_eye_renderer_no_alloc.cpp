// EyeRenderer::render allocates nothing once the frame exists (it runs 30 times a second on the
// eye thread for a whole session). Its own binary: it replaces the global operator new.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "eyecontact/output/eye_renderer.hpp"
#include "test_support/counting_new.hpp"

namespace eyecontact::output {
namespace {

TEST(EyeRenderer, DeterministicAndAllocationFreeAfterTheFirstFrame) {
  using test_support::g_allocations;
  using test_support::t_counting;
  EyeRendererParams p;
  p.width_px = 1280;
  p.height_px = 720;
  const EyeRenderer r(p);
  cv::Mat img;
  r.render({0.1, 0.1, 0.0}, img);  // allocates the frame once
  const cv::Mat first = img.clone();
  const std::uint64_t before = g_allocations.load();
  t_counting = true;
  for (int k = 0; k < 20; ++k) r.render({0.02 * k, -0.01 * k, 0.05 * k}, img);
  r.render({0.1, 0.1, 0.0}, img);
  t_counting = false;
  EXPECT_EQ(g_allocations.load() - before, 0u);
  EXPECT_EQ(cv::norm(first, img, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace eyecontact::output
