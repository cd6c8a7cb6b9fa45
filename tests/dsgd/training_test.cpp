// A tiny synthetic set: about 50 optimisation steps lower every branch's loss, and the PGN learns bar orientations.
#include <gtest/gtest.h>

#include <numbers>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
namespace {

TEST(DsgdTraining, FiftyStepsLowerEveryBranchLoss) {
  auto model = DsgdModel::create(testing_dsgd::tinyConfig(), 11);
  DsgdTrainer trainer(model, {.learning_rate = 0.003, .seed = 2});
  const auto data = testing_dsgd::blockScenes(4, 64, 64, 9);
  std::vector<DsgdLosses> history;
  for (int i = 0; i < 50; ++i) history.push_back(trainer.step(data));
  // Means over the first and last five steps (anchor and region sampling make single steps noisy).
  auto mean = [&](int from, double DsgdLosses::*field) {
    double s = 0;
    for (int i = from; i < from + 5; ++i) s += history[size_t(i)].*field;
    return s / 5;
  };
  for (auto [name, field] :
       std::initializer_list<std::pair<const char*, double DsgdLosses::*>>{{"ggpn", &DsgdLosses::ggpn},
                                                                           {"gen", &DsgdLosses::gen},
                                                                           {"srn", &DsgdLosses::srn},
                                                                           {"rgpn", &DsgdLosses::rgpn},
                                                                           {"rgn", &DsgdLosses::rgn},
                                                                           {"pgn", &DsgdLosses::pgn}}) {
    const double first = mean(0, field), last = mean(45, field);
    EXPECT_LT(last, 0.9 * first) << name << ": first " << first << ", last " << last;
    EXPECT_TRUE(std::isfinite(last)) << name;
  }
  EXPECT_NEAR(history.back().rgn, history.back().srn + history.back().rgpn, 1e-9);
}

class PgnOrientation : public ::testing::TestWithParam<const char*> {};

TEST_P(PgnOrientation, PixelNetworkLearnsTheOrientationOfBars) {
  // Three bars, at 0°, 45° and 90°, each grasped across its breadth: after training on them the PGN's most
  // confident pixel must close across each bar, i.e. M_θ carries the orientation (and is decoded at the peak).
  auto config = testing_dsgd::tinyConfig();
  config.pgn_orientation = GetParam();
  auto model = DsgdModel::create(config, 11);
  DsgdTrainer trainer(model, {.learning_rate = 0.01, .seed = 2});
  const std::vector<DsgdSample> data = {testing_dsgd::blockScene(64, 64, 32, 32, 40, 12, 0.0),
                                        testing_dsgd::blockScene(64, 64, 32, 32, 40, 12, std::numbers::pi / 4),
                                        testing_dsgd::blockScene(64, 64, 32, 32, 40, 12, std::numbers::pi / 2)};
  for (int i = 0; i < 300; ++i) trainer.step(data);
  for (const auto& s : data) {
    const DsgdResult r = model.inferRgd(makeRgdImage(s.image.rgb, s.image.depth), {.threads = 1});
    ASSERT_FALSE(r.pgn.empty());
    // Two 3.6° bins for the classes; 10° for the regressed vector (7.5° off on the 45° bar after 300 steps).
    const double tolerance = config.pgn_orientation == "bins" ? 2 * std::numbers::pi / 50 : 10 * std::numbers::pi / 180;
    EXPECT_LT(angleDifference(r.pgn.front().angle, s.grasps.front().angle), tolerance)
        << "bar grasped at " << s.grasps.front().angle * 180 / std::numbers::pi << " deg, PGN closes at "
        << r.pgn.front().angle * 180 / std::numbers::pi << " deg";
  }
}
INSTANTIATE_TEST_SUITE_P(BinsAndVector, PgnOrientation, ::testing::Values("bins", "vector"));

TEST(DsgdTraining, RejectsAnUnknownRgnConfidenceTarget) {
  auto model = DsgdModel::create(testing_dsgd::tinyConfig(), 1);
  try {
    DsgdTrainer trainer(model, {.rgn_confidence_target = "box"});
    FAIL() << "an unknown target was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rgn_confidence_target"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("box"), std::string::npos) << e.what();
  }
}

TEST(DsgdTraining, RejectsSamplesWithoutGraspsInView) {
  auto model = DsgdModel::create(testing_dsgd::tinyConfig(), 1);
  DsgdTrainer trainer(model);
  auto data = testing_dsgd::blockScenes(1, 64, 64, 1);
  data[0].grasps[0].x = 500;  // outside the image
  try {
    trainer.step(data);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 0: grasps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(trainer.step({}), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
