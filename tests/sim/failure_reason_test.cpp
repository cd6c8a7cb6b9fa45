// Reason codes: each FailureReason has one code, and parsing a code gives the reason back (trial records are
// written with codes and read back as the enum).
#include "graspbench/sim/failure_reason.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace graspbench::sim;

TEST(FailureReason, EveryCodeIsUniqueAndParsesBack) {
  std::set<std::string> codes;
  for (FailureReason r : allFailureReasons()) {
    const std::string code = toString(r);
    EXPECT_TRUE(codes.insert(code).second) << code;
    ASSERT_TRUE(parseFailureReason(code).has_value()) << code;
    EXPECT_EQ(*parseFailureReason(code), r) << code;
  }
  EXPECT_EQ(toString(FailureReason::None), "none");
  EXPECT_EQ(toString(FailureReason::Error), "error");
  EXPECT_EQ(toString(FailureReason::DetectorError), "detector_error");
  EXPECT_EQ(toString(FailureReason::DroppedDuringShake), "dropped_during_shake");
}

// Records of earlier runs hold the enum's order nowhere, but reports list reasons in declaration order and
// the shake's reason was appended: every reason before it keeps its place.
TEST(FailureReason, TheShakeReasonComesLastAndTheOthersKeepTheirPlaces) {
  const auto& all = allFailureReasons();
  EXPECT_EQ(all.back(), FailureReason::DroppedDuringShake);
  EXPECT_EQ(all[all.size() - 2], FailureReason::DetectorError);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(static_cast<std::size_t>(all[i]), i) << toString(all[i]);
}

TEST(FailureReason, OtherTextIsNoReason) {
  for (const char* text : {"", "unknown", "Error", "no grasp", "timeout "})
    EXPECT_FALSE(parseFailureReason(text).has_value()) << text;
}
