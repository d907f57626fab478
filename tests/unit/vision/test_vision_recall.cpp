// Detection recall and false positives of the HDTM/FDM pipeline (FaceAnalyzer::analyze, BlazeFace
// → dlib 68 → PnP, as the daemon runs it) on every photo of a face that Debian ships, and on face-free photos and video frames. No LFW download exists in Debian; its closest
// packaged relative is scikit-image's lfw_subset.npy (100 LFW faces and 100 non-face patches,
// 25×25). Each set prints its numbers (docs/vision.md quotes them); the bounds sit just below
// what was measured, so a regression fails and noise does not.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/frontal_face.hpp"
#include "photos.hpp"

namespace eyecontact::vision {
namespace {

using namespace photos;

const std::string kDlibFaces = "/usr/share/doc/libdlib19.1/examples/faces/";  // libdlib19.1
const std::string kDlibVideo = "/usr/share/doc/libdlib19.1/examples/video_frames/";

class Recall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { analyzer_ = std::make_unique<FaceAnalyzer>(AnalyzerOptions{}); }
  static void TearDownTestSuite() { analyzer_.reset(); }
  static std::vector<FaceResult> faces(const cv::Mat& m) {
    if (m.empty()) return {};
    return analyzer_->analyze(m, CameraIntrinsics::from_hfov(m.cols, m.rows, deg_to_rad(60.0)));
  }
  static std::unique_ptr<FaceAnalyzer> analyzer_;
};
std::unique_ptr<FaceAnalyzer> Recall::analyzer_;

// lfw_subset.npy: a NumPy v1.0 file, little-endian float64 in [0, 1], shape (200, 25, 25),
// C order: 100 faces, then 100 non-faces.
std::vector<cv::Mat> load_lfw_subset() {
  std::ifstream in(kSkimage + "lfw_subset.npy", std::ios::binary);
  const std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<cv::Mat> out;
  if (b.size() < 10 || std::memcmp(b.data(), "\x93NUMPY", 6) != 0) return out;
  const std::size_t header =
      10 + static_cast<std::size_t>(static_cast<unsigned char>(b[8])) +
      256 * static_cast<std::size_t>(static_cast<unsigned char>(b[9]));
  const std::string dict(b.data() + 10, header - 10);
  if (dict.find("'<f8'") == std::string::npos || dict.find("(200, 25, 25)") == std::string::npos ||
      b.size() < header + 200 * 625 * 8)
    return out;
  for (int i = 0; i < 200; ++i) {
    cv::Mat m(25, 25, CV_8U);
    for (int p = 0; p < 625; ++p) {
      double v;
      std::memcpy(&v, b.data() + header + (static_cast<std::size_t>(i) * 625 + p) * 8, 8);
      m.at<std::uint8_t>(p / 25, p % 25) = cv::saturate_cast<std::uint8_t>(v * 255.0);
    }
    out.push_back(m);
  }
  return out;
}

// A 25-px LFW crop as a camera would show it: upscaled to 96 px (a person at ≈1.3 m) on a grey
// background with half a face of margin (the crops end at the brows and the chin).
cv::Mat lfw_as_photo(const cv::Mat& crop) {
  cv::Mat big, framed;
  cv::resize(crop, big, cv::Size(96, 96), 0, 0, cv::INTER_CUBIC);
  cv::copyMakeBorder(big, framed, 48, 48, 48, 48, cv::BORDER_CONSTANT, cv::Scalar(128));
  return framed;
}

TEST_F(Recall, OnLfwSubset) {
  const std::vector<cv::Mat> lfw = load_lfw_subset();
  ASSERT_EQ(lfw.size(), 200u) << "python3-skimage's lfw_subset.npy is missing or changed";
  int found = 0, false_hits = 0;
  for (int i = 0; i < 200; ++i) {
    const bool hit = !faces(lfw_as_photo(lfw[static_cast<std::size_t>(i)])).empty();
    (i < 100 ? found : false_hits) += hit ? 1 : 0;
  }
  std::cout << fmt::format("recall lfw_subset: {}/100 faces found, {}/100 non-face patches "
                           "called a face\n", found, false_hits);
  EXPECT_GE(found, 93);      // measured 96
  EXPECT_LE(false_hits, 2);  // measured 0 (some patches show part of a face)
}

TEST_F(Recall, OnPortraits) {
  // One face each. faceDetection.png, ab*.jpg, facereg.jpg and the two Cascade_Classifier
  // screenshots carry drawn overlays (a box, landmark dots, circles).
  const std::string portraits[] = {
      kAstronaut, kCamera, kGraceHopper, kHelen1, kHelen2,
      kDlibFaces + "Tom_Cruise_avp_2014_4.jpg",
      kOpencvHtml + "face_swapped.jpg",
      kOpencvHtml + "faceDetection.png",
      kOpencvHtml + "ab.jpg",
      kOpencvHtml + "ab-1.jpg",
      kOpencvHtml + "Cascade_Classifier_Tutorial_Result_Haar.jpg",
      kOpencvHtml + "Cascade_Classifier_Tutorial_Result_LBP.jpg",
      kOpencvHtml + "messi_face.jpg",  // 40×52 crop of messi5.jpg
      kOpencvData + "messi5.jpg",       // a 33-px face in 548×342
  };
  int found = 0, extra = 0, n = 0;
  std::string missed;
  for (const std::string& p : portraits) {
    ++n;
    const std::size_t k = faces(load(p)).size();
    found += k > 0 ? 1 : 0;
    extra += k > 1 ? static_cast<int>(k) - 1 : 0;
    if (k == 0) missed += " " + p.substr(p.rfind('/') + 1);
  }
  // Several faces each (counted by eye): facereg.jpg 4 (landmark overlays), example.jpg 3,
  // lbp_yale.jpg 4 (the top row; the row below is their LBP images, not counted either way).
  const struct {
    std::string path;
    int faces;
  } groups[] = {{kOpencvHtml + "facereg.jpg", 4},
                {kOpencvHtml + "example.jpg", 3},
                {kOpencvHtml + "lbp_yale.jpg", 4}};
  int group_faces = 0, group_found = 0;
  for (const auto& g : groups) {
    const int k = static_cast<int>(faces(load(g.path)).size());
    group_faces += g.faces;
    group_found += std::min(k, g.faces);
    if (g.path.find("lbp_yale") == std::string::npos) extra += std::max(0, k - g.faces);
  }
  std::cout << fmt::format("recall portraits: {}/{} found (missed:{}), {} extra detections; "
                           "multi-face photos {}/{}\n",
                           found, n, missed.empty() ? " none" : missed, extra, group_found,
                           group_faces);
  EXPECT_GE(found, n - 1);         // measured 13/14 (ab.jpg, dots all over the face)
  EXPECT_EQ(extra, 0);
  EXPECT_GE(group_found, 8);       // measured 9/11 (lbp_yale: two of four, cut at the top)
}

TEST_F(Recall, OnGroupPhotosWithAnnotatedFaces) {
  // dlib's examples/faces: 9 PASCAL VOC group photos with 43 hand-labelled face boxes
  // (training.xml, testing.xml), faces of 37–109 px. A detection counts when its centre lies in
  // a labelled box and its size is within 0.5–2.5× of it.
  int labelled = 0, found = 0, unmatched = 0;
  for (const char* xml : {"training.xml", "testing.xml"}) {
    std::ifstream in(kDlibFaces + xml);
    ASSERT_TRUE(in) << kDlibFaces << xml << " is missing (Debian package libdlib19.1)";
    std::string line, file;
    std::vector<cv::Rect> boxes;
    const auto score = [&] {
      if (file.empty()) return;
      std::vector<FaceResult> f = faces(load(kDlibFaces + file));
      std::vector<bool> used(f.size(), false);
      for (const cv::Rect& b : boxes)
        for (std::size_t i = 0; i < f.size(); ++i) {
          const cv::Rect2f& d = f[i].detection.box;
          const cv::Point2f c(d.x + 0.5f * d.width, d.y + 0.5f * d.height);
          const float r = d.width / static_cast<float>(b.width);
          if (!used[i] && cv::Rect2f(b).contains(c) && r > 0.5f && r < 2.5f) {
            used[i] = true;
            ++found;
            break;
          }
        }
      labelled += static_cast<int>(boxes.size());
      unmatched += static_cast<int>(std::count(used.begin(), used.end(), false));
      boxes.clear();
    };
    const std::regex image("<image file='([^']+)'");
    const std::regex box("top='(\\d+)' left='(\\d+)' width='(\\d+)' height='(\\d+)'");
    std::smatch m;
    while (std::getline(in, line)) {
      if (std::regex_search(line, m, image)) {
        score();
        file = m[1];
      } else if (std::regex_search(line, m, box)) {
        boxes.emplace_back(std::stoi(m[2]), std::stoi(m[1]), std::stoi(m[3]), std::stoi(m[4]));
      }
    }
    score();
  }
  std::cout << fmt::format("recall VOC group photos: {}/{} labelled faces found, {} detections "
                           "match no label\n", found, labelled, unmatched);
  EXPECT_EQ(labelled, 43);
  EXPECT_GE(found, 39);      // measured 41
  EXPECT_LE(unmatched, 1);   // measured 0
}

TEST_F(Recall, NoFaceOnFaceFreeImages) {
  std::vector<std::string> photos = {
      // python3-skimage
      kSkimage + "coffee.png", kSkimage + "chelsea.png", kSkimage + "rocket.jpg",
      kSkimage + "coins.png", kSkimage + "brick.png", kSkimage + "horse.png",
      kSkimage + "hubble_deep_field.jpg", kSkimage + "moon.png", kSkimage + "motorcycle_left.png",
      kSkimage + "retina.jpg", kSkimage + "grass.png", kSkimage + "gravel.png",
      kSkimage + "page.png", kSkimage + "text.png", kSkimage + "cell.png", kSkimage + "ihc.png",
      kSkimage + "microaneurysms.png", kSkimage + "color.png", kSkimage + "logo.png",
      kSkimage + "clock_motion.png",
      // opencv-doc (chicky_512 and dogs.jpg: dogs' faces)
      kOpencvData + "fruits.jpg", kOpencvData + "building.jpg", kOpencvData + "baboon.jpg",
      kOpencvData + "home.jpg", kOpencvData + "board.jpg", kOpencvData + "apple.jpg",
      kOpencvData + "orange.jpg", kOpencvData + "butterfly.jpg", kOpencvData + "starry_night.jpg",
      kOpencvData + "sudoku.png", kOpencvData + "aero1.jpg", kOpencvData + "leuvenA.jpg",
      kOpencvData + "pic3.png", kOpencvData + "smarties.png", kOpencvData + "squirrel_cls.jpg",
      kOpencvData + "stuff.jpg", kOpencvData + "box_in_scene.png",
      kOpencvData + "rubberwhale1.png", kOpencvData + "blox.jpg", kOpencvData + "chicky_512.png",
      kOpencvData + "ela_original.jpg", kOpencvData + "licenseplate_motion.jpg",
      // libdlib19.1
      kDlibFaces + "dogs.jpg"};
  const std::size_t n_photos = photos.size();
  // …and all 151 frames of dlib's example video (objects on a table, 320×240).
  for (int i = 100; i <= 250; ++i) photos.push_back(fmt::format("{}frame_{:06d}.jpg", kDlibVideo, i));
  int hits = 0, frontal = 0, in_photos = 0;
  std::string which;
  for (std::size_t i = 0; i < photos.size(); ++i) {
    const std::vector<FaceResult> f = faces(load(photos[i]));
    for (const FaceResult& r : f) {
      ++hits;
      frontal += r.frontal ? 1 : 0;
      in_photos += i < n_photos ? 1 : 0;
      which += fmt::format(" {} ({:.0f} px, score {:.2f}, {})",
                           photos[i].substr(photos[i].rfind('/') + 1), r.detection.box.width,
                           r.detection.score, r.frontal ? "frontal" : "not frontal");
    }
  }
  std::cout << fmt::format("false positives: {} on {} face-free photos, {} on {} video frames, "
                           "{} of them frontal (what the FDM would count){}\n",
                           in_photos, n_photos, hits - in_photos, photos.size() - n_photos,
                           frontal, which.empty() ? "" : ":" + which);
  EXPECT_EQ(in_photos, 0) << which;
  // Measured: one 23-px box on a bottle neck in frame_000233 (BlazeFace's tiles go down to
  // 20-px faces, for messi5's 33-px one), "frontal" by its pose. The FDM's debouncing
  // (vision.fdm.on_frames: 3) keeps one such frame from becoming a gaze crossing: below.
  EXPECT_LE(hits, 1) << which;
}

TEST(RecallFdm, TheFaceFreeVideoNeverLooksAtTheRobot) {
  // The FDM as the forehead camera runs it, on dlib's 151-frame video without a face.
  VisionConfig v;
  FrontalFaceDetector fdm(v);
  int frontal_frames = 0, looking_frames = 0;
  for (int i = 100; i <= 250; ++i) {
    const cv::Mat f = load(fmt::format("{}frame_{:06d}.jpg", kDlibVideo, i));
    if (f.empty()) continue;
    const FdmObservation o = fdm.update(f, Nanos{i * 33'333'333LL},
                                        CameraIntrinsics::from_hfov(f.cols, f.rows, v.fdm.hfov_rad));
    frontal_frames += o.frontal_raw ? 1 : 0;
    looking_frames += o.looking ? 1 : 0;
  }
  std::cout << fmt::format("FDM on the face-free video: {} raw frontal frames, {} debounced\n",
                           frontal_frames, looking_frames);
  EXPECT_LE(frontal_frames, 1);
  EXPECT_EQ(looking_frames, 0);
}

}  // namespace
}  // namespace eyecontact::vision
