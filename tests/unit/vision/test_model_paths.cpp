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
