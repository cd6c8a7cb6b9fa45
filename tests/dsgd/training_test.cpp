// About 50 optimisation steps on a tiny synthetic set lower every branch's loss.
#include <gtest/gtest.h>

#include "dsgd/test_util.hpp"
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
  for (auto [name, field] : std::initializer_list<std::pair<const char*, double DsgdLosses::*>>{
           {"ggpn", &DsgdLosses::ggpn}, {"gen", &DsgdLosses::gen}, {"srn", &DsgdLosses::srn},
           {"rgpn", &DsgdLosses::rgpn}, {"rgn", &DsgdLosses::rgn}, {"pgn", &DsgdLosses::pgn}}) {
    const double first = mean(0, field), last = mean(45, field);
    EXPECT_LT(last, 0.9 * first) << name << ": first " << first << ", last " << last;
    EXPECT_TRUE(std::isfinite(last)) << name;
  }
  EXPECT_NEAR(history.back().rgn, history.back().srn + history.back().rgpn, 1e-9);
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
