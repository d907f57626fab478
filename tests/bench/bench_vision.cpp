// The head tracker's full per-frame cost (detection, landmarks, PnP, filter) on a 640×480 frame
// with one face (grace_hopper.jpg from python-matplotlib-data, scaled to a 110-px face, about a
// person at 1 m with a 60° lens), on one core (cv::setNumThreads(1)). Run from the source tree
// (the BlazeFace model path is relative): build/.../bench_vision
//   Tracking   — the steady state: BlazeFace on a region around the last face
//   TrackingOneFit — the same without mirror-averaged landmarks (vision.mirror_landmarks: false)
//   Searching  — the first frame / after a loss: the whole frame
//   SearchingEmpty — no face anywhere: the whole frame, then the far-face search (BlazeFace's back
//                    model on the whole frame; vision.far_face_search), then nothing more (the
//                    profile cascade only runs about a face that was tracked)
//   SearchingEmptyTiles — the same with far_face_search: false: the whole frame, the 6 coarse
//                    tiles and 6 of the 24 fine ones in turn
//   SearchingFar — the face scaled to 28 px (about a person at 3 m): the front model misses it in
//                    the whole frame, the far-face search finds it and the front model confirms
//                    it in two close views
//   LearnedPose — vision.pose: learned's own cost per face: the features and the network on the
//                    face and on its mirror image (PoseRegressor::predict), given the landmarks
//   FdmFace / FdmEmpty — the forehead camera's FDM (FrontalFaceDetector: no tracking, every frame
//                    is searched) on the same frame with and without the face
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/frontal_face.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "eyecontact/vision/landmarks.hpp"
#include "eyecontact/vision/pose_regressor.hpp"

namespace {

using namespace eyecontact;
using namespace eyecontact::vision;

// grace_hopper.jpg (512×600, a face about 200 px wide) scaled by `scale` onto a grey frame.
cv::Mat camera_frame(double scale = 0.5625) {
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
  const cv::Mat p = cv::imread("/usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg");
  if (p.empty()) return frame;
  cv::Mat small;
  cv::resize(p, small, cv::Size(), scale, scale, cv::INTER_AREA);
  small.copyTo(frame(cv::Rect(344 - small.cols / 2, 249 - small.rows / 2, small.cols, small.rows)));
  return frame;
}

HeadTracker& tracker() {
  static HeadTracker t([] {
    cv::setNumThreads(1);
    return HeadTrackerOptions{};
  }());
  return t;
}

const CameraIntrinsics kK = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));

void BM_HeadTracking(benchmark::State& state) {
  const cv::Mat frame = camera_frame();
  HeadTracker& t = tracker();
  t.reset();
  std::int64_t ns = 0;
  t.update(frame, Nanos{ns}, kK);
  for (auto _ : state) {
    HeadFrame f = t.update(frame, Nanos{ns += 33'333'333}, kK);
    benchmark::DoNotOptimize(f);
  }
  if (!t.tracking()) state.SkipWithError("no face tracked");
}
BENCHMARK(BM_HeadTracking)->Unit(benchmark::kMillisecond);

// The same with vision.mirror_landmarks: false (one dlib fit a frame instead of two).
void BM_HeadTrackingOneFit(benchmark::State& state) {
  static HeadTracker t([] {
    cv::setNumThreads(1);
    HeadTrackerOptions o;
    o.analyzer.mirror_average = false;
    return o;
  }());
  const cv::Mat frame = camera_frame();
  std::int64_t ns = 0;
  t.update(frame, Nanos{ns}, kK);
  for (auto _ : state) {
    HeadFrame f = t.update(frame, Nanos{ns += 33'333'333}, kK);
    benchmark::DoNotOptimize(f);
  }
  if (!t.tracking()) state.SkipWithError("no face tracked");
}
BENCHMARK(BM_HeadTrackingOneFit)->Unit(benchmark::kMillisecond);

// A search from scratch on every frame (the tracker reset first); `found`: whether the frame's
// face was seen every time (false when a frame without one is searched).
bool search_every_frame(benchmark::State& state, HeadTracker& t, const cv::Mat& frame) {
  std::int64_t ns = 0;
  bool found = true;
  for (auto _ : state) {
    t.reset();
    HeadFrame f = t.update(frame, Nanos{ns += 33'333'333}, kK);
    found = found && !f.faces.empty();
    benchmark::DoNotOptimize(f);
  }
  return found;
}

void BM_HeadSearching(benchmark::State& state) {
  search_every_frame(state, tracker(), camera_frame());
}
BENCHMARK(BM_HeadSearching)->Unit(benchmark::kMillisecond);

void BM_HeadSearchingEmpty(benchmark::State& state) {
  search_every_frame(state, tracker(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 60, 60)));
}
BENCHMARK(BM_HeadSearchingEmpty)->Unit(benchmark::kMillisecond);

void BM_HeadSearchingEmptyTiles(benchmark::State& state) {
  static HeadTracker t([] {
    cv::setNumThreads(1);
    HeadTrackerOptions o;
    o.analyzer.far_face_search = false;
    return o;
  }());
  search_every_frame(state, t, cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 60, 60)));
}
BENCHMARK(BM_HeadSearchingEmptyTiles)->Unit(benchmark::kMillisecond);

void BM_HeadSearchingFar(benchmark::State& state) {
  if (!search_every_frame(state, tracker(), camera_frame(0.14)))
    state.SkipWithError("the small face was not found");
}
BENCHMARK(BM_HeadSearchingFar)->Unit(benchmark::kMillisecond);

FrontalFaceDetector& fdm() {
  static FrontalFaceDetector f([] {
    cv::setNumThreads(1);
    return VisionConfig{};
  }());
  return f;
}

void BM_LearnedPose(benchmark::State& state) {
  const cv::Mat frame = camera_frame();
  cv::setNumThreads(1);
  FaceAnalyzer a(AnalyzerOptions{});
  const std::vector<FaceResult> faces = a.analyze(frame, kK);
  if (faces.empty() || !faces.front().has_landmarks) {
    state.SkipWithError("no face");
    return;
  }
  const FaceResult& f = faces.front();
  const PoseRegressor& model = PoseRegressor::builtin();
  for (auto _ : state) {
    const auto x = pose_features(f.detection, f.landmarks, f.fit_pose, f.keypoint_pose);
    SightAngles s = model.predict(*x);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_LearnedPose)->Unit(benchmark::kMicrosecond);

void BM_FdmFace(benchmark::State& state) {
  const cv::Mat frame = camera_frame();
  FrontalFaceDetector& f = fdm();
  std::int64_t ns = 0;
  bool frontal = false;
  for (auto _ : state) {
    const FdmObservation o = f.update(frame, Nanos{ns += 33'333'333}, kK);
    frontal = o.frontal_raw;
    benchmark::DoNotOptimize(o);
  }
  if (!frontal) state.SkipWithError("the face is not frontal");
}
BENCHMARK(BM_FdmFace)->Unit(benchmark::kMillisecond);

void BM_FdmEmpty(benchmark::State& state) {
  const cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
  FrontalFaceDetector& f = fdm();
  std::int64_t ns = 0;
  for (auto _ : state) {
    const FdmObservation o = f.update(frame, Nanos{ns += 33'333'333}, kK);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_FdmEmpty)->Unit(benchmark::kMillisecond);

}  // namespace
