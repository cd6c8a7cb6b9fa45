// Replacing a file atomically: the target holds the old or the new contents, never a temporary left behind.
#include "graspbench/common/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "support/test_scratch.hpp"

namespace graspbench {
namespace {
namespace fs = std::filesystem;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesAndReplaces) {
  graspbench_test::ScratchDir dir;
  writeFileAtomically(dir / "a.txt", "first");
  writeFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(readAll(dir / "a.txt"), "second");
  EXPECT_EQ(entries(dir.path()), 1u);  // no temporary left
}

TEST(AtomicFile, AFailedWriteLeavesTheTargetAndNoTemporary) {
  graspbench_test::ScratchDir dir;
  writeFileAtomically(dir / "a.txt", "old");
  EXPECT_THROW(replaceFileAtomically(dir / "a.txt",
                                     [](const fs::path& tmp) {
                                       std::ofstream(tmp) << "half";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(readAll(dir / "a.txt"), "old");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, ErrorsNameTheFile) {
  graspbench_test::ScratchDir dir;
  try {
    writeFileAtomically(dir / "no_such_folder" / "a.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_folder"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, TemporaryNamesAreUniqueAndBesideTheTarget) {
  const fs::path a = temporaryPathBeside("/x/y/model.dsgd"), b = temporaryPathBeside("/x/y/model.dsgd");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.parent_path(), fs::path("/x/y"));
}

TEST(AtomicFile, ParallelWritersOfOneTargetLeaveOneWholeFile) {
  graspbench_test::ScratchDir dir;
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t)
    writers.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) writeFileAtomically(dir / "shared.txt", std::string(1000, char('a' + t)));
    });
  for (auto& w : writers) w.join();
  const std::string text = readAll(dir / "shared.txt");
  ASSERT_EQ(text.size(), 1000u);
  EXPECT_EQ(text, std::string(1000, text[0]));
  EXPECT_EQ(entries(dir.path()), 1u);
}

}  // namespace
}  // namespace graspbench
