// The model file: save -> load reproduces outputs; damaged or mismatched files give clear errors.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/dsgd_test_util.hpp"
#include "graspbench/detector/dsgd.hpp"

namespace graspbench {
namespace {
using testing_dsgd::tempPath;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeFile(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), std::streamsize(data.size()));
}

/// Expects load(path) to throw a runtime_error whose message contains the path and `needle`.
void expectLoadError(const std::string& path, const std::string& needle) {
  try {
    DsgdModel::load(path);
    FAIL() << "loading " << path << " should fail with '" << needle << "'";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

cv::Mat testRgd(int s) {
  auto scene = testing_dsgd::blockScene(s, s, s * 0.45, s * 0.55, s * 0.4, s * 0.15, 0.4);
  return makeRgdImage(scene.image.rgb, scene.image.depth);
}

void expectSameGrasps(const std::vector<GraspRect>& a, const std::vector<GraspRect>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].width, b[i].width);
    EXPECT_EQ(a[i].height, b[i].height);
    EXPECT_EQ(a[i].angle, b[i].angle);
    EXPECT_EQ(a[i].confidence, b[i].confidence);
  }
}

/// A model of `config` after a few training steps, which move batch-norm statistics and weights away from
/// their initial values.
DsgdModel slightlyTrained(const DsgdConfig& config) {
  auto model = DsgdModel::create(config, 7);
  DsgdTrainer trainer(model, {.learning_rate = 0.01, .seed = 3});
  auto data = testing_dsgd::blockScenes(2, 64, 64, 5);
  for (int i = 0; i < 3; ++i) trainer.step(data);
  return model;
}

class DsgdModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // One file per test: ctest runs the fixture's tests as parallel processes.
    path_ =
        tempPath(std::string("model_io_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".dsgd");
    auto model = slightlyTrained(testing_dsgd::tinyConfig());
    expected_ = model.inferRgd(testRgd(64), {.pgn_candidates = 5, .rgn_candidates = 5});
    model.save(path_);
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
  DsgdResult expected_;
};

TEST_F(DsgdModelFile, SaveThenLoadGivesIdenticalOutputs) {
  auto loaded = DsgdModel::load(path_);
  EXPECT_EQ(loaded.config(), testing_dsgd::tinyConfig());
  const auto got = loaded.inferRgd(testRgd(64), {.pgn_candidates = 5, .rgn_candidates = 5});
  expectSameGrasps(got.ggn, expected_.ggn);
  expectSameGrasps(got.pgn, expected_.pgn);
  expectSameGrasps(got.rgn, expected_.rgn);
  EXPECT_EQ(got.selected_branch, expected_.selected_branch);
  EXPECT_FALSE(expected_.pgn.empty());
  EXPECT_FALSE(expected_.rgn.empty());
}

TEST(DsgdModelFileVector, TheVectorOrientationRoundTripsToo) {
  auto config = testing_dsgd::tinyConfig();
  config.pgn_orientation = "vector";
  auto model = slightlyTrained(config);
  const std::string path = tempPath("model_io_vector.dsgd");
  model.save(path);
  auto loaded = DsgdModel::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.config(), config);
  const DsgdOptions o{.pgn_candidates = 5, .rgn_candidates = 5};
  const auto expected = model.inferRgd(testRgd(64), o);
  ASSERT_FALSE(expected.pgn.empty());
  expectSameGrasps(loaded.inferRgd(testRgd(64), o).pgn, expected.pgn);
}

TEST_F(DsgdModelFile, TruncatedFileIsRejected) {
  const std::string data = readFile(path_);
  writeFile(path_, data.substr(0, data.size() - 100));
  expectLoadError(path_, "truncated");
  writeFile(path_, data.substr(0, 10));
  expectLoadError(path_, "not a DSGD model file");
}

TEST_F(DsgdModelFile, CorruptWeightsAreRejected) {
  std::string data = readFile(path_);
  data[data.size() - 200] ^= 0x5a;
  writeFile(path_, data);
  expectLoadError(path_, "checksum mismatch");
}

TEST_F(DsgdModelFile, CorruptHeaderIsRejected) {
  std::string data = readFile(path_);
  const size_t brace = data.find('{');
  data[brace + 1] = '#';
  writeFile(path_, data);
  expectLoadError(path_, "header: invalid JSON");
}

TEST_F(DsgdModelFile, WeightsOfAnotherConfigurationAreRejected) {
  // The other model's weights with this model's configuration in the header (checksum kept valid).
  auto other_config = testing_dsgd::tinyConfig();
  other_config.rgn.growth = 6;
  const std::string other_path = tempPath("model_io_other.dsgd");
  DsgdModel::create(other_config, 1).save(other_path);
  const std::string mine = readFile(path_), other = readFile(other_path);
  std::filesystem::remove(other_path);
  const size_t mine_eol = mine.find('\n', mine.find('\n') + 1), other_eol = other.find('\n', other.find('\n') + 1);
  auto mine_header = nlohmann::json::parse(mine.substr(mine.find('\n') + 1, mine_eol - mine.find('\n') - 1));
  auto header = nlohmann::json::parse(other.substr(other.find('\n') + 1, other_eol - other.find('\n') - 1));
  header["config"] = mine_header["config"];
  writeFile(path_, "GRASPBENCH-DSGD\n" + header.dump() + "\n" + other.substr(other_eol + 1));
  expectLoadError(path_, "expected shape");
}

TEST_F(DsgdModelFile, UnsupportedVersionAndBadConfigAreRejected) {
  const std::string data = readFile(path_);
  const size_t eol = data.find('\n', data.find('\n') + 1);
  auto header = nlohmann::json::parse(data.substr(data.find('\n') + 1, eol - data.find('\n') - 1));
  auto bumped = header;
  bumped["format_version"] = 99;
  writeFile(path_, "GRASPBENCH-DSGD\n" + bumped.dump() + "\n" + data.substr(eol + 1));
  expectLoadError(path_, "format_version");
  auto bad = header;
  bad["config"]["angle_bins"] = 0;
  writeFile(path_, "GRASPBENCH-DSGD\n" + bad.dump() + "\n" + data.substr(eol + 1));
  expectLoadError(path_, "angle_bins");
}

TEST(DsgdModelFileMissing, NamesThePath) { expectLoadError(tempPath("does_not_exist.dsgd"), "cannot open"); }

}  // namespace
}  // namespace graspbench

TEST(DsgdConfigPgnOrientation, StoredInTheConfigurationAndBinsInOlderFiles) {
  graspbench::DsgdConfig c = graspbench::DsgdConfig::named("cpu-small");
  EXPECT_EQ(c.pgn_orientation, "bins");  // the paper's M_θ
  c.pgn_orientation = "vector";
  EXPECT_EQ(graspbench::DsgdConfig::fromJson(c.toJson()), c);
  auto j = nlohmann::json::parse(c.toJson());
  j.erase("pgn_orientation");
  EXPECT_EQ(graspbench::DsgdConfig::fromJson(j.dump()).pgn_orientation, "bins");
  j["pgn_orientation"] = "degrees";
  try {
    graspbench::DsgdConfig::fromJson(j.dump(), "m.dsgd");
    FAIL() << "pgn_orientation 'degrees' accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m.dsgd"), std::string::npos) << what;
    EXPECT_NE(what.find("pgn_orientation"), std::string::npos) << what;
    EXPECT_NE(what.find("degrees"), std::string::npos) << what;
  }
}

TEST(DsgdConfigCrop, StoredInTheConfigurationAndOptionalInOlderFiles) {
  graspbench::DsgdConfig c = graspbench::DsgdConfig::named("cpu-small");
  c.crop_fraction = 2.0 / 3.0;
  EXPECT_EQ(graspbench::DsgdConfig::fromJson(c.toJson()), c);
  // A 640×480 image: two thirds of the shorter side is a 320 px square.
  EXPECT_EQ(graspbench::dsgdCropSide(c, 640, 480), 320);
  // Files written before the key existed crop the largest square.
  auto j = nlohmann::json::parse(c.toJson());
  j.erase("crop_fraction");
  const graspbench::DsgdConfig old = graspbench::DsgdConfig::fromJson(j.dump());
  EXPECT_DOUBLE_EQ(old.crop_fraction, 1.0);
  EXPECT_EQ(graspbench::dsgdCropSide(old, 640, 480), 480);
  j["crop_fraction"] = 0.0;
  try {
    graspbench::DsgdConfig::fromJson(j.dump(), "m.dsgd");
    FAIL() << "crop_fraction 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crop_fraction"), std::string::npos) << e.what();
  }
}
