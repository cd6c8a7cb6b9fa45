// The `torchscript` detector on a TorchScript model built here whose maps are known in closed form.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd.hpp"
#include "graspbench/detector/torch_detectors.hpp"

namespace graspbench {
namespace {

// Two Gaussian quality peaks on the 64×64 map: (col 40, row 25) height 1, (12, 50) height 0.6;
// cos 2θ = cos 1, sin 2θ = sin 1 everywhere (θ = 0.5 rad); width map 0.2. The input only sets the
// output's dtype and device, so the maps are exact.
constexpr const char* kMapsModel = R"(
def forward(self, x):
    s = x.size(2)
    ys = torch.arange(s).float().view(s, 1).expand(s, s)
    xs = torch.arange(s).float().view(1, s).expand(s, s)
    q = torch.exp(-((xs - 40.0) ** 2 + (ys - 25.0) ** 2) / 18.0) + 0.6 * torch.exp(-((xs - 12.0) ** 2 + (ys - 50.0) ** 2) / 18.0)
    q = q + 0.0 * x[0, 0]
    c = torch.full([s, s], 0.5403023058681398)
    n = torch.full([s, s], 0.8414709848078965)
    w = torch.full([s, s], 0.2)
    return (q.view(1, 1, s, s), c.view(1, 1, s, s), n.view(1, 1, s, s), w.view(1, 1, s, s))
)";

TEST(TorchScriptDetector, PeaksBecomeRankedRectanglesInCameraPixels) {
  const std::string path = testing_dsgd::tempPath("maps.pt");
  saveTorchScriptModule(path, kMapsModel);
  TorchScriptOptions o;
  o.input = "depth";
  o.input_size = 64;
  o.width_scale = 100.0;
  o.peak_radius = 5;
  o.threads = 1;
  TorchScriptDetector det(path, o);
  auto scene = testing_dsgd::blockScene(640, 480, 320, 240, 200, 60, 0.0);
  const auto grasps = det.detect(scene.image);
  std::filesystem::remove(path);
  ASSERT_EQ(grasps.size(), 2u);  // only two maxima above min_quality
  const double scale = 480.0 / 64.0;
  // Network pixel (40, 25) -> camera (80 + 40.5·7.5 − 0.5, 25.5·7.5 − 0.5).
  EXPECT_NEAR(grasps[0].x, 80 + 40.5 * scale - 0.5, 1e-9);
  EXPECT_NEAR(grasps[0].y, 25.5 * scale - 0.5, 1e-9);
  EXPECT_NEAR(grasps[0].angle, 0.5, 1e-6);
  EXPECT_NEAR(grasps[0].width, 0.2 * 100.0 * scale, 1e-4);
  EXPECT_NEAR(grasps[0].height, 0.5 * grasps[0].width, 1e-9);
  EXPECT_NEAR(grasps[1].x, 80 + 12.5 * scale - 0.5, 1e-9);
  EXPECT_NEAR(grasps[1].y, 50.5 * scale - 0.5, 1e-9);
  // Blurring (σ = 2) lowers both peaks by the same factor: their ratio stays 0.6.
  EXPECT_GT(grasps[0].confidence, grasps[1].confidence);
  EXPECT_NEAR(grasps[1].confidence / grasps[0].confidence, 0.6, 0.01);
  EXPECT_EQ(grasps[0].branch, "torchscript");
}

TEST(TorchScriptDetector, SingleTensorOutputAndAngleSign) {
  const std::string path = testing_dsgd::tempPath("maps4.pt");
  saveTorchScriptModule(path, R"(
def forward(self, x):
    s = x.size(2)
    ys = torch.arange(s).float().view(s, 1).expand(s, s)
    xs = torch.arange(s).float().view(1, s).expand(s, s)
    q = torch.exp(-((xs - 10.0) ** 2 + (ys - 20.0) ** 2) / 8.0)
    c = torch.zeros([s, s])
    n = torch.ones([s, s])
    w = torch.full([s, s], 0.1)
    return torch.stack([q, c, n, w]).view(1, 4, s, s) + 0.0 * x.mean()
)");
  TorchScriptOptions o;
  o.input = "rgbd";
  o.input_size = 32;
  o.angle_sign = -1.0;
  o.blur_sigma = 0.0;
  o.threads = 1;
  TorchScriptDetector det(path, o);
  auto scene = testing_dsgd::blockScene(32, 32, 16, 16, 12, 5, 0.0);
  const auto grasps = det.detect(scene.image);
  std::filesystem::remove(path);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_NEAR(grasps[0].x, 10.0, 1e-9);
  EXPECT_NEAR(grasps[0].y, 20.0, 1e-9);
  EXPECT_NEAR(grasps[0].angle, -std::acos(-1.0) / 4, 1e-6);  // 2θ = π/2, sign flipped
  EXPECT_NEAR(grasps[0].width, 15.0, 1e-4);
  EXPECT_NEAR(grasps[0].confidence, 1.0, 1e-6);
}

TEST(TorchScriptDetector, BadFilesAndOutputsAreReported) {
  const std::string missing = testing_dsgd::tempPath("missing.pt");
  try {
    TorchScriptDetector det(missing);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string path = testing_dsgd::tempPath("bad_output.pt");
  saveTorchScriptModule(path, "def forward(self, x):\n    return (x, x)\n");
  TorchScriptOptions o;
  o.input_size = 32;
  TorchScriptDetector det(path, o);
  auto scene = testing_dsgd::blockScene(32, 32, 16, 16, 12, 5, 0.0);
  try {
    det.detect(scene.image);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("output"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(saveTorchScriptModule(path, "def forward(self, x):\n    return undefined_name\n"),
               std::invalid_argument);
  DetectorConfig bad;
  bad.params["input"] = "thermal";
  EXPECT_THROW(TorchScriptDetector(path, torchScriptOptionsFromParams(bad)), std::invalid_argument);
  bad.params.clear();
  bad.params["input_size"] = "big";
  EXPECT_THROW(torchScriptOptionsFromParams(bad), std::invalid_argument);
  bad.params["input_size"] = "4";  // below the 8 pixels the detector accepts: caught when reading params
  EXPECT_THROW(torchScriptOptionsFromParams(bad), std::invalid_argument);
  bad.params = {{"angle_sign", "0.5"}};
  EXPECT_THROW(torchScriptOptionsFromParams(bad), std::invalid_argument);
  bad.params = {{"min_quality", "2"}};
  EXPECT_THROW(torchScriptOptionsFromParams(bad), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
