#include "eyecontact/vision/face_analyzer.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::vision {

AnalyzerOptions AnalyzerOptions::head(const VisionConfig& v) {
  AnalyzerOptions o;
  o.detector = v.detector;
  o.landmarks = v.landmarks;
  o.profile_fallback = v.profile_fallback;
  o.far_face_search = v.far_face_search;
  o.mirror_average = v.mirror_landmarks;
  o.pose = v.pose;
  o.models = v.models;
  o.score_threshold = static_cast<float>(v.score_threshold);
  o.min_face_px = v.min_face_px;
  o.wide_yaw_rad = v.wide_yaw_rad;
  o.frontal_max_yaw_rad = v.fdm.max_yaw_rad;
  o.frontal_max_pitch_rad = v.fdm.max_pitch_rad;
  o.fine_tiles_per_frame = kVideoFineTilesPerFrame;
  return o;
}

AnalyzerOptions AnalyzerOptions::fdm(const VisionConfig& v) {
  AnalyzerOptions o = head(v);
  o.detector = v.fdm.detector;
  o.profile_fallback = false;  // a profile never looks at the robot
  return o;
}

namespace {

// dlib's 68-point model was trained on boxes of dlib's HOG detector; other detectors' boxes are
// mapped onto that convention by a scale about the centre and a shift in box units, fitted on
// the packaged portraits (docs/vision.md): {scale, dx, dy}.
struct BoxMap {
  float scale, dx, dy;
};
constexpr BoxMap kBlazeToDlib{0.97f, 0.0f, -0.02f};
constexpr BoxMap kHaarToDlib{0.89f, 0.0f, 0.08f};
constexpr BoxMap kLbpToDlib{1.32f, 0.0f, 0.01f};

// The face's counter-clockwise tilt in the image, from the eye keypoints (0 without them).
double image_roll(const FaceBox& f) {
  if (!f.has_keypoints) return 0.0;
  const cv::Point2f v = f.keypoints[static_cast<std::size_t>(BlazeKeypoint::kLeftEye)] -
                        f.keypoints[static_cast<std::size_t>(BlazeKeypoint::kRightEye)];
  return std::atan2(-v.y, v.x);
}

cv::Rect2f map_box(const cv::Rect2f& b, BoxMap m) {
  const float side = m.scale * 0.5f * (b.width + b.height);
  const float cx = b.x + 0.5f * b.width + m.dx * b.width;
  const float cy = b.y + 0.5f * b.height + m.dy * b.height;
  return {cx - 0.5f * side, cy - 0.5f * side, side, side};
}

// Where dlib's box sits around dlib's own fit of a face: the centroid of the inner points (brows,
// nose, eyes, mouth: 17–67) at (0.497, 0.517) of the box, and the box's side 1.19 × the distance
// from the brows' middle to the chin (yaw changes it little). Measured on frontal renders of the
// packaged portraits (docs/vision.md, "Rendered benchmark").
constexpr float kInnerCentroidX = 0.497f, kInnerCentroidY = 0.517f, kSidePerBrowChin = 1.19f;
constexpr float kRefitOffCentre = 0.08f;
constexpr float kFineTileScore = 0.8f;
constexpr float kConfirmScale = 3.5f;
// The far-face search (far_faces): the back model's threshold, the front model's second look.
constexpr float kFarScore = 0.5f;
constexpr float kFarConfirmScale = 5.0f;
constexpr float kFarConfirmScore = 0.7f;
// A face the front model cannot confirm (turned beyond ~50°, where it stops finding faces) stands
// when it is at least vision.min_face_px and the back model scores it this high.
constexpr float kFarAloneScore = 0.72f;

// The square `scale` × the box's larger side about its centre, clipped to the image.
cv::Rect square_about(const cv::Rect2f& box, float scale, const cv::Mat& image) {
  const float side = scale * std::max(box.width, box.height);
  return cv::Rect(cv::Rect2f(box.x + 0.5f * box.width - 0.5f * side,
                             box.y + 0.5f * box.height - 0.5f * side, side, side)) &
         cv::Rect(0, 0, image.cols, image.rows);
}

bool duplicate(const std::vector<FaceBox>& faces, const cv::Rect2f& box) {
  for (const FaceBox& f : faces)
    if (iou(f.box, box) > 0.3f) return true;
  return false;
}
// How much further round the keypoints must put a head than the 68-point fit (wide yaw).
const double kWideYawMargin = deg_to_rad(15.0);
// How far beyond the FDM's yaw limit the keypoints' pose may put a face the fit calls frontal.
const double kKeypointFrontalMargin = deg_to_rad(12.0);

cv::Point2f inner_centroid(const std::array<cv::Point2f, 68>& l) {
  cv::Point2f c(0, 0);
  for (int i = 17; i < 68; ++i) c += l[static_cast<std::size_t>(i)];
  return c * (1.0f / 51.0f);
}
// The box dlib's convention puts around this fit.
cv::Rect2f box_around(const std::array<cv::Point2f, 68>& l) {
  const cv::Point2f c = inner_centroid(l);
  const cv::Point2f brow = 0.5f * (l[19] + l[24]);
  const float side = kSidePerBrowChin * static_cast<float>(cv::norm(l[8] - brow));
  return {c.x - kInnerCentroidX * side, c.y - kInnerCentroidY * side, side, side};
}
// How far a fit sits from where its box expects it, in box sides.
float off_centre(const std::array<cv::Point2f, 68>& l, const cv::Rect2f& box) {
  const cv::Point2f c = inner_centroid(l);
  return std::max(std::abs((c.x - box.x) / box.width - kInnerCentroidX),
                  std::abs((c.y - box.y) / box.height - kInnerCentroidY));
}

// How much a PnP fit can be trusted from its reprojection error, relative to the face size.
double fit_quality(double reprojection_px, double face_px) {
  const double r = reprojection_px / std::max(1.0, 0.05 * face_px);
  return 1.0 / (1.0 + r * r);
}

void largest_first(std::vector<FaceResult>& faces) {
  std::stable_sort(faces.begin(), faces.end(), [](const FaceResult& a, const FaceResult& b) {
    return a.detection.box.area() > b.detection.box.area();
  });
}

}  // namespace

std::vector<std::string> models_of(const AnalyzerOptions& o) {
  std::vector<std::string> keys;
  switch (o.detector) {
    case FaceDetectorKind::kBlazeFace:
      keys.emplace_back("blazeface");
      if (o.far_face_search) keys.emplace_back("blazeface_back");
      break;
    case FaceDetectorKind::kHaar: keys.emplace_back("haar"); break;
    case FaceDetectorKind::kLbp: keys.emplace_back("lbp"); break;
  }
  if (o.landmarks == LandmarkKind::kDlib68) keys.emplace_back("dlib68");
  if (o.profile_fallback) keys.emplace_back("profile");
  return keys;
}

FaceAnalyzer::FaceAnalyzer(const AnalyzerOptions& options) : options_(options) {
  // Relative model paths: the config file's folder first (resolve_model_path).
  const auto resolve = [&](const std::string& path, std::string_view key) {
    return resolve_model_path(path, key, options.models.config_dir);
  };
  switch (options.detector) {
    case FaceDetectorKind::kBlazeFace: {
      BlazeFaceOptions b;
      b.model_path = resolve(options.models.blazeface, "vision.models.blazeface");
      b.score_threshold = options.score_threshold;
      b.min_face_px = static_cast<float>(options.min_face_px) * 0.5f;
      detector_ = std::make_unique<BlazeFaceDetector>(b);
      models_.emplace_back("blazeface");
      if (options.far_face_search) {
        BlazeFaceOptions f = b;
        f.key = "vision.models.blazeface_back";
        f.model_path = resolve(options.models.blazeface_back, f.key);
        f.input_side = 256;
        f.score_threshold = kFarScore;
        far_ = std::make_unique<BlazeFaceDetector>(f);
        models_.emplace_back("blazeface_back");
      }
      break;
    }
    case FaceDetectorKind::kHaar:
    case FaceDetectorKind::kLbp: {
      CascadeOptions c;
      const bool haar = options.detector == FaceDetectorKind::kHaar;
      c.name = haar ? "haar" : "lbp";
      c.model_path = resolve(haar ? options.models.haar : options.models.lbp, "vision.models." + c.name);
      c.min_face_px = options.min_face_px;
      detector_ = std::make_unique<CascadeFaceDetector>(c);
      models_.push_back(c.name);
      break;
    }
  }
  if (options.landmarks == LandmarkKind::kDlib68) {
    landmarker_ = std::make_unique<Dlib68Landmarker>(
        resolve(options.models.dlib68, "vision.models.dlib68"), options.mirror_average);
    models_.emplace_back("dlib68");
  }
  if (options.pose == PoseSolverKind::kLearned && landmarker_) {
    if (options.pose_model.empty()) {
      regressor_ = &PoseRegressor::builtin();
    } else {
      try {
        own_regressor_ = PoseRegressor::load(options.pose_model);
      } catch (const std::runtime_error& e) {
        throw ModelError(e.what());
      }
      regressor_ = &*own_regressor_;
    }
  }
  if (options.profile_fallback) {
    CascadeOptions c;
    c.model_path = resolve(options.models.profile, "vision.models.profile");
    c.name = "profile";
    c.min_face_px = options.min_face_px;
    c.min_neighbors = 4;
    profile_ = std::make_unique<CascadeFaceDetector>(c);
    models_.emplace_back("profile");
  }
}

FaceAnalyzer::~FaceAnalyzer() = default;

cv::Rect2f FaceAnalyzer::landmark_box(const FaceBox& face) const {
  if (face.has_keypoints) return map_box(face.box, kBlazeToDlib);
  return map_box(face.box, options_.detector == FaceDetectorKind::kLbp ? kLbpToDlib : kHaarToDlib);
}

bool FaceAnalyzer::is_frontal(const HeadPose& pose) const {
  // Any pose counts (the keypoint-only path is coarse); a profile's ±70° never passes.
  return pose.quality != PoseQuality::kNone &&
         std::abs(pose.sight_yaw_rad) <= options_.frontal_max_yaw_rad &&
         std::abs(pose.sight_pitch_rad) <= options_.frontal_max_pitch_rad;
}

FaceResult FaceAnalyzer::analyze_face(const cv::Mat& gray, const FaceBox& face,
                                      const CameraIntrinsics& k) {
  FaceResult r;
  r.detection = face;
  const double face_px = 0.5 * (face.box.width + face.box.height);
  if (landmarker_) {
    cv::Rect2f box = landmark_box(face);
    r.landmarks = landmarker_->fit(gray, box, image_roll(face));
    // A detector box off the features (a turned head: the box takes in the side of the head)
    // leaves the fit between the two; fit again in the box the fit itself implies, up to twice.
    for (int pass = 0; pass < 2 && off_centre(r.landmarks, box) > kRefitOffCentre; ++pass) {
      box = box_around(r.landmarks);
      r.landmarks = landmarker_->fit(gray, box, image_roll(face));
    }
    r.has_landmarks = true;
    r.fit_pose = solve_pose_68(r.landmarks, k);
    r.pose = r.fit_pose;
  }
  if (face.has_keypoints) r.keypoint_pose = solve_pose_keypoints(face.keypoints, k);
  const HeadPose& kp = r.keypoint_pose;
  double q = r.pose.quality == PoseQuality::kFine ? fit_quality(r.pose.reprojection_px, face_px)
                                                  : 0.0;
  // A bad 68-point fit (occlusion, wide yaw, a poor box) or no landmarker: fall back to the
  // detector's keypoints, a coarse pose.
  if (q < 0.2 && kp.quality != PoseQuality::kNone) {
    r.pose = kp;
    q = 0.4;
  }
  // The learned pose (pose_regressor.hpp), with the landmarks and the keypoints: the angles from
  // the network, which sees both, the position from the fit (the keypoints' when it failed).
  std::optional<PoseFeatures> features;
  if (regressor_ && r.has_landmarks && face.has_keypoints)
    features = pose_features(face, r.landmarks, r.fit_pose, kp);
  if (features) {
    const HeadPose& at = r.fit_pose.quality != PoseQuality::kNone ? r.fit_pose : kp;
    if (at.quality != PoseQuality::kNone) {
      r.pose = pose_from_sight_angles(at.position_m, regressor_->predict(*features),
                                      PoseQuality::kFine);
      r.pose.reprojection_px = at.reprojection_px;
      q = std::max(q, 0.4);
    }
  } else if (r.pose.quality == PoseQuality::kFine) {
    // PnP alone, wide yaw: beyond ~45° the 68-point model, trained on faces within about that
    // range, pulls its fit back toward frontal (on rendered heads at 80° its yaw reads 30–40°),
    // while the detector's six keypoints (eyes, nose, mouth, ears) keep their geometry. When they
    // put the head beyond the wide-yaw limit and further round than the fit, theirs is better.
    if (kp.quality != PoseQuality::kNone && std::abs(kp.yaw_rad) > options_.wide_yaw_rad &&
        std::abs(kp.yaw_rad) > std::abs(r.pose.yaw_rad) + kWideYawMargin) {
      r.pose = kp;
      q = 0.4;
    }
  }
  if (r.pose.quality == PoseQuality::kFine && std::abs(r.pose.yaw_rad) > options_.wide_yaw_rad) {
    r.pose.quality = PoseQuality::kCoarse;  // the 68-point fit degrades beyond ~45° (docs/vision.md)
    q *= 0.5;
  }
  if (r.pose.quality == PoseQuality::kNone) q = 0.0;
  r.confidence = std::clamp(static_cast<double>(face.score) * (r.pose.quality == PoseQuality::kNone
                                                                   ? 0.5
                                                                   : q),
                            0.0, 1.0);
  // Without a pose (a cascade and no landmarker) the FDM trusts the frontal cascade alone, as the
  // paper did. With one, the keypoints' pose must not contradict it: the 68-point fit reads a
  // head turned 40–70° from the camera as turned ≈ 15° (it pulls toward frontal), the keypoints
  // as turned 30° or more (docs/vision.md, "Rendered benchmark"), so a head they put more than
  // kKeypointFrontalMargin beyond the frontal limit is not frontal.
  const bool keypoints_agree =
      kp.quality == PoseQuality::kNone ||
      std::abs(kp.sight_yaw_rad) <= options_.frontal_max_yaw_rad + kKeypointFrontalMargin;
  r.frontal = r.pose.quality == PoseQuality::kNone ? !face.has_keypoints && !face.profile
                                                   : is_frontal(r.pose) && keypoints_agree;
  return r;
}

std::vector<FaceBox> FaceAnalyzer::far_faces(const cv::Mat& image) {
  // The back model on the whole frame finds faces down to ~15 px (a head 3.5 m from the lab
  // camera), with a score of 0.5-0.9; the same scores come on small non-faces (the face-free
  // images: up to 0.86 on 20-25 px boxes). Each is looked at again by the front model in a
  // square kFarConfirmScale × its size about it, where a 15-40 px face fills a fifth to a third
  // of the model's input, and in the mirror image of that square: a face is a face both ways,
  // while what only looks like one seldom is (on the face-free images one view alone let two
  // 21-23 px boxes through at 0.79; both views: none above 0.65). The front model's face in the
  // square (kFarConfirmScore in both views, overlapping) stands in its place, so that boxes and
  // keypoints keep the front model's convention. One the front model does not find there (a head
  // turned beyond its range) stands alone when it is large and scored high (kFarAloneScore).
  const cv::Rect whole(0, 0, image.cols, image.rows);
  std::vector<FaceBox> out;
  for (const FaceBox& f : far_->detect(image, whole)) {
    const cv::Rect around = square_about(f.box, kFarConfirmScale, image);
    if (around.width < 8 || around.height < 8) continue;
    const FaceBox* best = nullptr;
    const std::vector<FaceBox> again = detector_->detect(image, around);
    for (const FaceBox& g : again)
      if (g.score >= kFarConfirmScore && iou(g.box, f.box) > 0.3f &&
          (best == nullptr || g.score > best->score))
        best = &g;
    if (best == nullptr) {
      if (f.score >= kFarAloneScore &&
          std::min(f.box.width, f.box.height) >= static_cast<float>(options_.min_face_px) &&
          !duplicate(out, f.box))
        out.push_back(f);
      continue;
    }
    cv::flip(image(around), mirrored_, 1);
    const float left = f.box.x - static_cast<float>(around.x);
    const cv::Rect2f mirrored_box(static_cast<float>(around.width) - left - f.box.width,
                                  f.box.y - static_cast<float>(around.y), f.box.width,
                                  f.box.height);
    bool both = false;
    for (const FaceBox& g :
         detector_->detect(mirrored_, cv::Rect(0, 0, mirrored_.cols, mirrored_.rows)))
      both = both || (g.score >= kFarConfirmScore && iou(g.box, mirrored_box) > 0.3f);
    if (both && !duplicate(out, best->box)) out.push_back(*best);
  }
  return out;
}

bool FaceAnalyzer::confirmed_small(const cv::Mat& image, const FaceBox& face) {
  // A face below vision.min_face_px in a fine tile (a person 2.5–3.5 m from the lab camera: 25–40
  // px) is looked at again in a square of kConfirmScale × its size about it, where it fills about
  // a third of the detector's input; only a face found there again (overlapping it) stands; the
  // tile's detection is kept. Small non-faces that score in one tile seldom score in the other
  // view (on the face-free images: a 38-px box on a motorcycle at 0.82).
  const cv::Rect around = square_about(face.box, kConfirmScale, image);
  for (const FaceBox& again : detector_->detect(image, around))
    if (iou(again.box, face.box) > 0.3f) return true;
  return false;
}

std::vector<FaceBox> FaceAnalyzer::search(const cv::Mat& image, bool every_fine_tile) {
  const cv::Rect whole(0, 0, image.cols, image.rows);
  std::vector<FaceBox> boxes = detector_->detect(image, whole);
  if (!boxes.empty() || !detector_->wants_tiles()) return boxes;
  // Then the back model (far_faces): on a video frame that is the search (a frame without a face
  // costs ≈16 ms instead of the tiles' ≈34); a still image also gets the tiles below, which find
  // a few more of the smallest faces (docs/vision.md, "The far-face search").
  if (far_) {
    boxes = far_faces(image);
    if (!boxes.empty() || !every_fine_tile) return boxes;
  }
  // Small faces vanish in a 128×128 letterbox of the whole frame: overlapping square tiles of
  // 60% of the short side (3×2 on 640×480), at least a quarter overlap; still nothing, tiles of
  // 30% (144 px on 640×480: 6×4), where a face of 35–50 px (2–3 m from the lab camera) fills
  // the quarter of the tile BlazeFace's short-range model needs. The fine tiles see more of what
  // only looks like a face (on the face-free images a score of 0.78–0.82 at 23–38 px), so there
  // a face must score at least kFineTileScore, and one narrower than vision.min_face_px must be
  // found again in a closer view (confirmed_small).
  for (const double share : {0.6, 0.3}) {
    const bool fine = share < 0.5;
    const int side = std::max(64, static_cast<int>(share * std::min(image.cols, image.rows)));
    const auto starts = [side](int extent) {
      std::vector<int> s;
      if (extent <= side) return std::vector<int>{0};
      const int n =
          static_cast<int>(std::ceil(static_cast<double>(extent - side) / (0.75 * side))) + 1;
      for (int i = 0; i < n; ++i) s.push_back((extent - side) * i / (n - 1));
      return s;
    };
    std::vector<cv::Rect> tiles;
    for (int y : starts(image.rows))
      for (int x : starts(image.cols)) tiles.emplace_back(cv::Rect(x, y, side, side) & whole);
    // Video: the fine tiles in turn, fine_tiles_per_frame a frame.
    std::size_t first = 0, count = tiles.size();
    if (fine && !every_fine_tile && options_.fine_tiles_per_frame > 0 &&
        static_cast<std::size_t>(options_.fine_tiles_per_frame) < tiles.size()) {
      first = fine_cursor_ % tiles.size();
      count = static_cast<std::size_t>(options_.fine_tiles_per_frame);
      fine_cursor_ = first + count;
    }
    for (std::size_t t = 0; t < count; ++t)
      for (const FaceBox& f : detector_->detect(image, tiles[(first + t) % tiles.size()])) {
        if (fine && f.score < kFineTileScore) continue;
        if (fine &&
            std::min(f.box.width, f.box.height) < static_cast<float>(options_.min_face_px) &&
            !confirmed_small(image, f))
          continue;
        bool dup = false;
        for (FaceBox& g : boxes)
          if (iou(f.box, g.box) > 0.3f) {
            dup = true;
            if (f.score > g.score) g = f;
          }
        if (!dup) boxes.push_back(f);
      }
    if (!boxes.empty()) break;
  }
  return boxes;
}

std::vector<FaceResult> FaceAnalyzer::analyze(const cv::Mat& image, const CameraIntrinsics& k,
                                              std::optional<cv::Rect> region) {
  if (image.empty()) return {};
  return analyze_boxes(image, k, region ? detector_->detect(image, *region)
                              : search(image, options_.fine_tiles_per_frame == 0));
}

std::vector<FaceResult> FaceAnalyzer::analyze_still(const cv::Mat& image,
                                                    const CameraIntrinsics& k) {
  if (image.empty()) return {};
  std::vector<FaceResult> faces = analyze_boxes(image, k, search(image, true));
  if (faces.empty()) faces = find_profiles(image, k, cv::Rect(0, 0, image.cols, image.rows));
  return faces;
}

std::vector<FaceResult> FaceAnalyzer::analyze_boxes(const cv::Mat& image,
                                                    const CameraIntrinsics& k,
                                                    const std::vector<FaceBox>& boxes) {
  if (image.channels() == 1) {
    gray_ = image;
  } else {
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
  }
  std::vector<FaceResult> faces;
  faces.reserve(boxes.size());
  for (const FaceBox& b : boxes) faces.push_back(analyze_face(gray_, b, k));
  largest_first(faces);
  return faces;
}

std::vector<FaceResult> FaceAnalyzer::find_profiles(const cv::Mat& image,
                                                    const CameraIntrinsics& k,
                                                    const cv::Rect& region) {
  if (!profile_ || image.empty()) return {};
  std::vector<FaceResult> faces;
  for (const FaceBox& b : profile_->detect_both_sides(image, region)) {
    FaceResult r;
    r.detection = b;
    r.pose = profile_pose(b, k, options_.profile_yaw_rad);
    r.confidence = 0.25;  // a yaw bin, not a measurement
    faces.push_back(r);
  }
  largest_first(faces);
  return faces;
}

}  // namespace eyecontact::vision
