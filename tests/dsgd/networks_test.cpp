// Output shapes of every branch for every configuration, configuration JSON and validation.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
namespace {
using Shape = std::vector<std::int64_t>;

void expectShapes(DsgdModel& model, int batch, int s) {
  const auto& c = model.config();
  const auto shapes = model.outputShapes(batch, s);
  const int64_t b = batch, bins = c.angle_bins, cells = (s / 16) * (s / 16);
  const int64_t anchors = int64_t(c.anchor_scales.size() * c.anchor_ratios.size());
  EXPECT_EQ(shapes.at("ggpn.box"), (Shape{b, 4}));
  EXPECT_EQ(shapes.at("ggpn.theta"), (Shape{b, bins}));
  EXPECT_EQ(shapes.at("gen.rho"), (Shape{b, 2}));
  EXPECT_EQ(shapes.at("pgn.xy"), (Shape{b, 1, s, s}));
  EXPECT_EQ(shapes.at("pgn.w"), (Shape{b, 1, s, s}));
  EXPECT_EQ(shapes.at("pgn.h"), (Shape{b, 1, s, s}));
  if (c.pgn_orientation == "bins") {
    EXPECT_EQ(shapes.at("pgn.theta"), (Shape{b, bins, s, s}));
    EXPECT_EQ(shapes.count("pgn.theta_vector"), 0u);
  } else {
    EXPECT_EQ(shapes.at("pgn.theta_vector"), (Shape{b, 2, s, s}));
    EXPECT_EQ(shapes.count("pgn.theta"), 0u);
  }
  EXPECT_EQ(shapes.at("srn.scores"), (Shape{b, cells * anchors, 2}));
  EXPECT_EQ(shapes.at("srn.deltas"), (Shape{b, cells * anchors, 4}));
  const int64_t k = shapes.at("rgpn.rho")[0];
  EXPECT_GE(k, b);                       // at least one region per image
  EXPECT_LE(k, b * int64_t(c.regions));  // at most k per image
  EXPECT_EQ(shapes.at("rgpn.box"), (Shape{k, 2, 4}));
  EXPECT_EQ(shapes.at("rgpn.theta"), (Shape{k, 2, bins}));
  EXPECT_EQ(shapes.at("rgpn.rho"), (Shape{k, 2}));
  EXPECT_EQ(shapes.at("rgpn.seg"), (Shape{k, 2, 2 * c.roi_size, 2 * c.roi_size}));
}

TEST(DsgdNetworks, EveryConfigurationHasTheExpectedOutputShapes) {
  for (const auto& name : DsgdConfig::names()) {
    SCOPED_TRACE(name);
    // k (regions kept at inference) is not part of the architecture; 8 instead of 128 keeps the big
    // configurations' dense block 4 cheap here, as does the small input.
    auto config = DsgdConfig::named(name);
    config.regions = 8;
    auto model = DsgdModel::create(config, 1);
    expectShapes(model, 1, 64);
    EXPECT_GT(model.parameterCount(), 0);
    EXPECT_EQ(model.parameterCount(), model.parameterCount("ggpn") + model.parameterCount("gen") +
                                          model.parameterCount("pgn") + model.parameterCount("rgn"));
  }
}

TEST(DsgdNetworks, BatchedShapesAtConfiguredSize) {
  for (const char* orientation : {"bins", "vector"}) {
    SCOPED_TRACE(orientation);
    auto config = testing_dsgd::tinyConfig();
    config.pgn_orientation = orientation;
    auto model = DsgdModel::create(config, 2);
    expectShapes(model, 2, 64);
    expectShapes(model, 1, 96);
  }
}

TEST(DsgdNetworks, TableIIIGrowthAndBlocks) {
  const auto lite = DsgdConfig::named("dsgd-lite");
  EXPECT_EQ(lite.ggn, (DenseNetSpec{32, {6, 12, 24}, 16}));
  EXPECT_EQ(lite.rgn, lite.pgn);
  const auto a = DsgdConfig::named("dsgd-a"), b = DsgdConfig::named("dsgd-b"), c = DsgdConfig::named("dsgd-c");
  EXPECT_EQ(a.pgn, (DenseNetSpec{32, {6, 12, 32}, 32}));
  EXPECT_EQ(b.ggn, (DenseNetSpec{32, {6, 12, 48}, 32}));
  EXPECT_EQ(c.ggn, (DenseNetSpec{48, {6, 12, 36}, 24}));
  EXPECT_EQ(c.rgn, lite.rgn);
  EXPECT_EQ(lite.angle_bins, 50);
  EXPECT_EQ(lite.regions, 128);
  EXPECT_EQ(lite.roi_size, 7);
  EXPECT_THROW(DsgdConfig::named("dsgd-z"), std::invalid_argument);
}

TEST(DsgdNetworks, BaseMacsMatchDenseNetArithmetic) {
  // Growth 4, one layer per block, bottleneck 4, input 64: count by hand.
  auto c = testing_dsgd::tinyConfig();
  auto model = DsgdModel::create(c, 0);
  // stem: 32²·8·3·49; block1 (16², in 8): 16²·(8·16 + 16·4·9); trans1: 16²·12·6;
  // block2 (8², in 6): 8²·(6·16 + 576); trans2: 8²·10·5; block3 (4², in 5): 4²·(5·16 + 576).
  const double one =
      32.0 * 32 * 8 * 3 * 49 + 256.0 * (128 + 576) + 256.0 * 72 + 64.0 * (96 + 576) + 64.0 * 50 + 16.0 * (80 + 576);
  EXPECT_DOUBLE_EQ(model.baseNetworkMacs(), 4 * one);  // four base networks
}

TEST(DsgdConfig, JsonRoundTripAndErrors) {
  const auto c = DsgdConfig::named("dsgd-c");
  EXPECT_EQ(DsgdConfig::fromJson(c.toJson()), c);
  auto j = nlohmann::json::parse(c.toJson());
  j["input_size"] = 100;
  try {
    DsgdConfig::fromJson(j.dump(), "m.dsgd: config");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("m.dsgd: config: input_size"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();
  }
  j = nlohmann::json::parse(c.toJson());
  j["ggn"]["growth"] = -3;
  EXPECT_THROW(DsgdConfig::fromJson(j.dump()), std::invalid_argument);
  j = nlohmann::json::parse(c.toJson());
  j["colour"] = 1;
  EXPECT_THROW(DsgdConfig::fromJson(j.dump()), std::invalid_argument);
  EXPECT_THROW(DsgdConfig::fromJson("{"), std::invalid_argument);
}

}  // namespace
}  // namespace graspbench
