// The DSGD model file's container, read without libtorch: header round trip, and each problem named.
#include "graspbench/detector/dsgd_model_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/test_scratch.hpp"

using namespace graspbench;

namespace {

void writeModelFile(const std::filesystem::path& file, const std::string& header, const std::string& weights) {
  std::ofstream(file, std::ios::binary) << kDsgdModelMagic << '\n' << header << '\n' << weights;
}

std::string errorOf(const std::filesystem::path& file) {
  try {
    readDsgdModelFile(file.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DsgdModelFileContainer, HeaderAndWeightsRoundTrip) {
  graspbench_test::ScratchDir dir;
  const DsgdConfig config = DsgdConfig::named("cpu-small");
  const std::vector<char> weights = {'\x80', '\x02', '}', '.'};
  writeModelFile(dir / "m.dsgd", dsgdModelFileHeader(config, weights), std::string(weights.begin(), weights.end()));
  const DsgdModelFile file = readDsgdModelFile((dir / "m.dsgd").string());
  EXPECT_EQ(file.config.name, config.name);
  EXPECT_EQ(file.config.toJson(), config.toJson());
  EXPECT_EQ(file.weights, weights);
}

TEST(DsgdModelFileContainer, EachProblemIsNamed) {
  graspbench_test::ScratchDir dir;
  const DsgdConfig config = DsgdConfig::named("cpu-small");
  const std::vector<char> weights = {'a', 'b', 'c'};
  const std::string header = dsgdModelFileHeader(config, weights);
  const auto file = dir / "m.dsgd";

  writeModelFile(file, header, "ab");
  EXPECT_NE(errorOf(file).find("truncated: expected 3 weight bytes, found 2"), std::string::npos) << errorOf(file);
  writeModelFile(file, header, "abd");
  EXPECT_NE(errorOf(file).find("checksum mismatch"), std::string::npos) << errorOf(file);
  writeModelFile(file, header, "abcd");
  EXPECT_NE(errorOf(file).find("1 unexpected bytes after the weights"), std::string::npos) << errorOf(file);
  writeModelFile(file, "{\"format_version\": 2}", "");
  EXPECT_NE(errorOf(file).find("header: config: missing"), std::string::npos) << errorOf(file);
  writeModelFile(file, "[1]", "");
  EXPECT_NE(errorOf(file).find("header: expected a JSON object"), std::string::npos) << errorOf(file);
  std::ofstream(file, std::ios::binary) << "PNG\n";
  EXPECT_NE(errorOf(file).find("not a DSGD model file"), std::string::npos) << errorOf(file);
  EXPECT_EQ(errorOf(file).rfind(file.string(), 0), 0u) << errorOf(file);
}
