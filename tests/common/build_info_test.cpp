// cmake/build_info.cmake, which writes the commit and dirty flag into the build: "unknown" outside a git
// checkout (a tarball, even one unpacked inside another checkout), the commit and dirty flag inside one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/test_scratch.hpp"

namespace {
namespace fs = std::filesystem;

int sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

/// Runs the script for `source` and returns the generated text.
std::string generate(const fs::path& source, const fs::path& out) {
  const std::string cmd = std::string("'") + GRASPBENCH_CMAKE_COMMAND + "' -DSOURCE_DIR='" + source.string() +
                          "' -DOUTPUT='" + out.string() + "' -DGIT_EXECUTABLE=git -P '" + GRASPBENCH_SOURCE_DIR +
                          "/cmake/build_info.cmake'";
  EXPECT_EQ(sh(cmd), 0) << cmd;
  std::ifstream in(out);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BuildInfo, OutsideGitTheCommitIsUnknown) {
  graspbench_test::ScratchDir dir;
  fs::create_directories(dir / "src");
  const std::string text = generate(dir / "src", dir / "build_info.cpp");
  EXPECT_NE(text.find("return \"unknown\";"), std::string::npos) << text;
  EXPECT_NE(text.find("return false;"), std::string::npos) << text;
}

TEST(BuildInfo, InsideGitTheCommitAndDirtyFlagAreRecorded) {
  if (sh("git --version") != 0) GTEST_SKIP() << "git not installed";
  graspbench_test::ScratchDir dir;
  const fs::path repo = dir / "repo";
  fs::create_directories(repo / "tarball");
  std::ofstream(repo / "a.txt") << "one\n";
  const std::string git = "git -C '" + repo.string() + "' -c user.name=t -c user.email=t@t ";
  ASSERT_EQ(sh(git + "init -q && " + git + "add a.txt && " + git + "commit -q -m one"), 0);
  std::string text = generate(repo, dir / "build_info.cpp");
  EXPECT_TRUE(std::regex_search(text, std::regex("return \"[0-9a-f]{40}\";"))) << text;
  EXPECT_NE(text.find("return false;"), std::string::npos) << text;

  std::ofstream(repo / "untracked.txt") << "not part of the build\n";
  EXPECT_NE(generate(repo, dir / "build_info.cpp").find("return false;"), std::string::npos);
  std::ofstream(repo / "a.txt") << "two\n";
  EXPECT_NE(generate(repo, dir / "build_info.cpp").find("return true;"), std::string::npos);

  // A folder inside the checkout is not the checkout: an unpacked tarball there must not borrow its commit.
  EXPECT_NE(generate(repo / "tarball", dir / "tarball_info.cpp").find("return \"unknown\";"), std::string::npos);
}

}  // namespace
