// The order in which an attempt tries a detector's candidates (trials/trial.hpp: candidateOrder).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "graspbench/trials/trial.hpp"

using namespace graspbench;
using namespace graspbench::trials;

namespace {

/// Five candidates by descending confidence; 1 and 3 got tight poses, 4 none at all.
void fiveCandidates(std::vector<GraspRect>& rects, std::vector<RectPose>& poses) {
  rects.assign(5, GraspRect{});
  poses.assign(5, RectPose{});
  for (int i = 0; i < 5; ++i) {
    rects[size_t(i)].confidence = 0.99 - 0.01 * i;
    if (i != 4) poses[size_t(i)].pose = sim::GraspPose{};
  }
  poses[1].tight = poses[3].tight = true;
  poses[4].rejection = PoseRejection::PadsBlocked;
}

}  // namespace

TEST(CandidateOrder, MostConfidentTriesTightGraspsAfterTheOthersInTheDetectorsOrder) {
  std::vector<GraspRect> rects;
  std::vector<RectPose> poses;
  fiveCandidates(rects, poses);
  std::mt19937_64 rng(1);
  const std::vector<int> order = candidateOrder(rects, poses, SelectionPolicy{}, rng);
  // The rejected candidate keeps its place (the attempt skips it, naming why); the tight ones come last.
  EXPECT_EQ(order, (std::vector<int>{0, 2, 4, 1, 3}));
  for (auto& p : poses) p.tight = false;
  EXPECT_EQ(candidateOrder(rects, poses, SelectionPolicy{}, rng), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(CandidateOrder, RandomAboveDrawsTheSameShuffleAndStillPutsTightGraspsLast) {
  std::vector<GraspRect> rects;
  std::vector<RectPose> poses;
  fiveCandidates(rects, poses);
  const SelectionPolicy policy = SelectionPolicy::parse("random-above:0.965");  // candidates 0..2 qualify
  std::mt19937_64 a(7), b(7);
  const std::vector<int> order = candidateOrder(rects, poses, policy, a);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order.back(), 1) << "the one tight candidate above the threshold comes last";
  EXPECT_EQ(std::count(order.begin(), order.end(), 4), 0) << "candidate 4 has no pose";
  // The tight flag changes the order, not the draws: the generators stay in step.
  for (auto& p : poses) p.tight = false;
  const std::vector<int> plain = candidateOrder(rects, poses, policy, b);
  EXPECT_EQ(a(), b());
  std::vector<int> sorted_order = order, sorted_plain = plain;
  std::sort(sorted_order.begin(), sorted_order.end());
  std::sort(sorted_plain.begin(), sorted_plain.end());
  EXPECT_EQ(sorted_order, sorted_plain);
}
