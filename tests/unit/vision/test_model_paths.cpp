// Where relative model paths are found (issue 5): next to the config file that names them, from
// any working directory; in the installed data folder (<prefix>/share/eyecontact) seen from the
// running executable; the search order; one load of dlib's model shared by every landmarker.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "eyecontact/core/config.hpp"
#include "eyecontact/vision/camera_sources.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/face_detector.hpp"
#include "eyecontact/vision/landmarks.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::vision {
namespace {

namespace fs = std::filesystem;

// Changes the working directory for one test.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const fs::path& p) : old_(fs::current_path()) { fs::current_path(p); }
  ~WorkingDirectory() {
    std::error_code ec;
    fs::current_path(old_, ec);
  }
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;

 private:
  fs::path old_;
};

TEST(ModelPaths, AConfigFileFindsTheModelsBesideItFromAnyWorkingDirectory) {
  test_support::TempDir config_dir, elsewhere;
  // The real BlazeFace model under a name that exists nowhere else (not in the source tree).
  const std::string model = resolve_model_path(VisionModelsConfig{}.blazeface, "test");
  const fs::path dir(config_dir.path());
  fs::create_directories(dir / "nets");
  fs::copy_file(model, dir / "nets" / "front.onnx");
  {
    std::ofstream yaml(dir / "eyecontact.yaml");
    yaml << "vision:\n  models:\n    blazeface: nets/front.onnx\n";
  }
  const WorkingDirectory cwd(elsewhere.path());
  const Config c = load_config_file((dir / "eyecontact.yaml").string());
  EXPECT_EQ(c.vision.models.config_dir, dir.string());
  EXPECT_EQ(resolve_model_path(c.vision.models.blazeface, "vision.models.blazeface",
                               c.vision.models.config_dir),
            (dir / "nets" / "front.onnx").string());
  EXPECT_NO_THROW(FaceAnalyzer(AnalyzerOptions::head(c.vision)));
  // Without the config's folder the relative path means nothing here.
  EXPECT_THROW(resolve_model_path(c.vision.models.blazeface, "vision.models.blazeface"),
               ModelError);
  // The key is not part of the effective config (it is where the file was, not a setting).
  EXPECT_EQ(emit_config(c).find(dir.string()), std::string::npos);
}

TEST(ModelPaths, TheSearchOrder) {
  const std::vector<std::string> p = model_search_paths("models/x/m.onnx", "/etc/eyecontact");
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p[0], "/etc/eyecontact/models/x/m.onnx");            // the config file's folder
  EXPECT_EQ(p[1], (fs::current_path() / "models/x/m.onnx").string());  // the working directory
  // The installed data folder as seen from this executable: <bindir>/../share/eyecontact.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const std::string installed =
      (exe.parent_path() / ".." / "share" / "eyecontact" / "models/x/m.onnx").lexically_normal().string();
  EXPECT_NE(std::find(p.begin(), p.end(), installed), p.end()) << installed;
  // Absolute paths are taken as given.
  EXPECT_EQ(model_search_paths("/usr/share/dlib/m.dat", "/etc/eyecontact"),
            std::vector<std::string>{"/usr/share/dlib/m.dat"});
  // A missing model's message lists them all.
  try {
    resolve_model_path("models/x/m.onnx", "vision.models.blazeface", "/etc/eyecontact");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(installed), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/etc/eyecontact/models/x/m.onnx"), std::string::npos);
  }
}

// The two BlazeFace models share their outputs' layout but not their input side; each is
// checked against the side it is declared with, and a mix-up is a model error naming the key.
TEST(ModelPaths, EachBlazeFaceModelRunsOnlyOnItsOwnInputSide) {
  const VisionModelsConfig m;
  BlazeFaceOptions front;
  front.model_path = m.blazeface;
  EXPECT_NO_THROW(BlazeFaceDetector{front});
  BlazeFaceOptions back;
  back.model_path = m.blazeface_back;
  back.key = "vision.models.blazeface_back";
  back.input_side = 256;
  EXPECT_NO_THROW(BlazeFaceDetector{back});
  for (BlazeFaceOptions wrong : {front, back}) {
    wrong.input_side = wrong.input_side == 128 ? 256 : 128;
    try {
      BlazeFaceDetector d(wrong);
      ADD_FAILURE() << wrong.model_path << " ran at " << wrong.input_side;
    } catch (const ModelError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(wrong.key + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(std::to_string(wrong.input_side) + "×"), std::string::npos) << what;
    }
  }
  // An ONNX file that is no BlazeFace model at all.
  test_support::TempDir dir;
  const fs::path junk = fs::path(dir.path()) / "junk.onnx";
  std::ofstream(junk) << "not a network";
  front.model_path = junk.string();
  EXPECT_THROW(BlazeFaceDetector{front}, ModelError);
}

// The far-face search loads the back model, and only with BlazeFace.
TEST(ModelPaths, TheBackModelIsLoadedForTheFarFaceSearchOnly) {
  AnalyzerOptions o;
  EXPECT_EQ(models_of(o), (std::vector<std::string>{"blazeface", "blazeface_back", "dlib68",
                                                    "profile"}));
  EXPECT_EQ(FaceAnalyzer(o).models(), models_of(o));
  o.far_face_search = false;
  EXPECT_EQ(models_of(o), (std::vector<std::string>{"blazeface", "dlib68", "profile"}));
  EXPECT_EQ(FaceAnalyzer(o).models(), models_of(o));
  o.far_face_search = true;
  o.detector = FaceDetectorKind::kHaar;
  EXPECT_EQ(models_of(o), (std::vector<std::string>{"haar", "dlib68", "profile"}));
  // A missing back model is an error at start-up, named by its key.
  o.detector = FaceDetectorKind::kBlazeFace;
  o.models.blazeface_back = "models/blazeface/no-such-model.onnx";
  try {
    FaceAnalyzer a(o);
    ADD_FAILURE() << "loaded without its back model";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("vision.models.blazeface_back: ", 0), 0u) << e.what();
  }
}

TEST(ModelPaths, TheLandmarkModelIsLoadedOncePerProcess) {
  const std::string path = VisionModelsConfig{}.dlib68;
  const std::shared_ptr<const void> held = preload_dlib68(path);
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(preload_dlib68(path), held);  // the same model, not a second 100 MB copy
  Config c;
  c.vision.source = HeadInput::kCamera;
  EXPECT_EQ(preload_models(c), held);
  c.vision.source = HeadInput::kNone;
  EXPECT_EQ(preload_models(c), nullptr);  // no camera pipeline: nothing to load
  c.vision.fdm.device = "/dev/video1";
  EXPECT_EQ(preload_models(c), held);
}

}  // namespace
}  // namespace eyecontact::vision
