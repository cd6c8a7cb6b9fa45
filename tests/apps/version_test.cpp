// `graspbench --version` names the commit the program was built from (fixed at build time), or "unknown".
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <string>

#include "graspbench/common/build_info.hpp"

namespace {

std::string versionOutput() {
  std::string out;
  FILE* pipe = popen((std::string(GRASPBENCH_BINARY_DIR) + "/graspbench --version 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 512> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  EXPECT_EQ(pclose(pipe), 0);
  return out;
}

TEST(CliVersion, PrintsTheBuildCommit) {
  const std::string out = versionOutput();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(^graspbench \S+ commit ([0-9a-f]{40}|unknown)(-dirty)?\n$)")))
      << out;
  EXPECT_EQ(m[1].str(), graspbench::buildGitCommit());
  EXPECT_EQ(m[2].matched, graspbench::buildGitDirty());
  if (m[1].str() == "unknown") EXPECT_FALSE(m[2].matched);
}

}  // namespace
