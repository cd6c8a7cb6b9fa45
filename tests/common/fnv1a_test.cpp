// FNV-1a 64: the published test vectors, incremental feeding, and file hashing.
#include "graspbench/common/fnv1a.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/test_scratch.hpp"

namespace graspbench {
namespace {

TEST(Fnv1a64, PublishedTestVectorsWithThePublishedBasis) {
  const auto published = [](std::string_view s) { return Fnv1a64(Fnv1a64::kPublishedOffsetBasis).add(s).value(); };
  EXPECT_EQ(published(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(published("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(published("foobar"), 0x85944171f73967e8ULL);
}

TEST(Fnv1a64, GraspbenchBasisValuesAreFixed) {
  // Model files, cache keys and trial seeds depend on these; they must never change.
  static_assert(fnv1a64("") == 1469598103934665603ULL);  // usable at compile time (seeds of purposes)
  EXPECT_EQ(hex64(fnv1a64("foobar")), "88fad7c0a8ff07f2");
  EXPECT_EQ(hex64(fnv1a64("placement")), "88ddf750c4ea88aa");
}

TEST(Fnv1a64, PiecesHashLikeTheWhole) {
  Fnv1a64 h;
  h.add("foo").add(std::string_view("ba")).add("r", 1);
  EXPECT_EQ(h.value(), fnv1a64("foobar"));
  EXPECT_EQ(h.hex(), hex64(fnv1a64("foobar")));
  EXPECT_EQ(hex64(0x1), "0000000000000001");
}

TEST(Fnv1a64, FileHashIsTheHashOfItsBytes) {
  graspbench_test::ScratchDir dir;
  std::string bytes(200000, '\0');  // longer than one read buffer, with NULs
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7);
  std::ofstream(dir / "f.bin", std::ios::binary) << bytes;
  EXPECT_EQ(fileFnv1a64(dir / "f.bin"), hex64(fnv1a64(bytes)));
  try {
    fileFnv1a64(dir / "missing.bin");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspbench
