// The one JSON form of a grasp rectangle: written by every file graspbench makes, read back exactly.
#include "graspbench/detector/grasp_rect_json.hpp"

#include <gtest/gtest.h>

namespace graspbench {
namespace {

TEST(GraspRectJson, RoundTripsExactly) {
  GraspRect r;
  r.x = 312.5, r.y = 240.25, r.width = 38.1, r.height = 15.2, r.angle = -0.52, r.confidence = 0.93, r.branch = "pgn";
  const nlohmann::json j = graspRectToJson(r);
  EXPECT_EQ(j.size(), 7u);
  const GraspRect back = graspRectFromJson(nlohmann::json::parse(j.dump()), "g");
  EXPECT_EQ(back.x, r.x);
  EXPECT_EQ(back.y, r.y);
  EXPECT_EQ(back.width, r.width);
  EXPECT_EQ(back.height, r.height);
  EXPECT_EQ(back.angle, r.angle);
  EXPECT_EQ(back.confidence, r.confidence);
  EXPECT_EQ(back.branch, "pgn");
}

TEST(GraspRectJson, BranchOnlyWhenSetAndConfidenceOptional) {
  GraspRect r;
  r.width = 10;
  EXPECT_FALSE(graspRectToJson(r).contains("branch"));
  const GraspRect read = graspRectFromJson({{"x", 1}, {"y", 2}, {"width", 3}, {"height", 4}, {"angle", 0.5}}, "g");
  EXPECT_EQ(read.confidence, 0.0);
  EXPECT_EQ(read.branch, "");
  EXPECT_EQ(read.height, 4.0);
}

TEST(GraspRectJson, ErrorsNameTheKeyAndValue) {
  const auto errorOf = [](const nlohmann::json& j) -> std::string {
    try {
      graspRectFromJson(j, "preds.jsonl:3: grasps[1]");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  nlohmann::json j = graspRectToJson(GraspRect{});
  j.erase("width");
  EXPECT_EQ(errorOf(j), "preds.jsonl:3: grasps[1].width: missing");
  j = graspRectToJson(GraspRect{});
  j["angle"] = "wide";
  EXPECT_EQ(errorOf(j), "preds.jsonl:3: grasps[1].angle: expected a number, got \"wide\"");
  j = graspRectToJson(GraspRect{});
  j["branch"] = 3;
  EXPECT_EQ(errorOf(j), "preds.jsonl:3: grasps[1].branch: expected a string, got 3");
  EXPECT_EQ(errorOf(nlohmann::json::array()), "preds.jsonl:3: grasps[1]: expected an object, got []");
}

}  // namespace
}  // namespace graspbench
