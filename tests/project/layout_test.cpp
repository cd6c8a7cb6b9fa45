// The house's walls, checked over the source tree (docs/architecture.md): which folder may include which, where
// libtorch and Bullet may appear, and that the README's layout table names the folders that exist.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kSource = GRASPBENCH_SOURCE_DIR;

std::string fileText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The C++ files under `folder` (relative to the source tree), as paths relative to it.
std::vector<fs::path> cppFiles(const std::string& folder) {
  std::vector<fs::path> out;
  if (!fs::exists(kSource / folder)) return out;
  for (const auto& e : fs::recursive_directory_iterator(kSource / folder)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".h"))
      out.push_back(fs::relative(e.path(), kSource));
  }
  return out;
}

/// Every file of `folders` whose text matches `pattern`, one "file: matched text" per hit.
std::vector<std::string> filesMatching(const std::vector<std::string>& folders, const std::regex& pattern) {
  std::vector<std::string> hits;
  for (const std::string& folder : folders)
    for (const fs::path& f : cppFiles(folder)) {
      const std::string text = fileText(kSource / f);
      std::smatch m;
      if (std::regex_search(text, m, pattern)) hits.push_back(f.string() + ": " + m.str());
    }
  return hits;
}

const std::vector<std::string> kLibraries = {"common", "sim", "detector", "trials"};

TEST(Layout, NoLibraryIncludesAHeaderOfTheProgram) {
  std::set<std::string> program_headers;
  for (const fs::path& f : cppFiles("apps"))
    if (f.extension() == ".hpp") program_headers.insert(f.filename().string());
  ASSERT_FALSE(program_headers.empty()) << "apps/ holds no headers: has the program moved?";
  std::string alternatives;
  for (const std::string& h : program_headers) alternatives += (alternatives.empty() ? "" : "|") + h;
  const std::regex include("#include\\s*[\"<]([^\">]*/)?(" +
                           std::regex_replace(alternatives, std::regex("\\."), "\\.") + "|apps/[^\">]*)[\">]");
  EXPECT_EQ(filesMatching(kLibraries, include), std::vector<std::string>{});
}

TEST(Layout, DetectorNeverSeesTheSimulator) {
  const std::regex sim_include("#include\\s*[\"<](graspbench/(sim|render|trials)/|Bullet|LinearMath|btBullet)");
  EXPECT_EQ(filesMatching({"detector"}, sim_include), std::vector<std::string>{});
}

TEST(Layout, NoPublicHeaderNamesABulletType) {
  // Bullet stays behind sim's wall: its types (btRigidBody, btMultiBody, ...) only in sim/src. Comment lines may
  // name them; a declaration, member or signature may not, nor a void* standing for one.
  const std::regex bullet_type("(^|\\n)[^/\\n]*\\bbt[A-Z][A-Za-z]+\\b");
  const std::regex bullet_include("#include\\s*[\"<](btBullet|BulletDynamics|BulletCollision|LinearMath)");
  for (const std::string& folder : {"common/include", "sim/include", "detector/include", "trials/include"}) {
    EXPECT_EQ(filesMatching({folder}, bullet_type), std::vector<std::string>{});
    EXPECT_EQ(filesMatching({folder}, bullet_include), std::vector<std::string>{});
  }
  EXPECT_EQ(filesMatching({"sim/include"}, std::regex("void\\s*\\*")), std::vector<std::string>{});
}

TEST(Layout, LibtorchStaysInsideTheDetectorSources) {
  const std::regex torch_include("#include\\s*[\"<](torch|ATen|c10)/");
  EXPECT_EQ(filesMatching({"common", "sim", "trials", "apps", "bench", "tools", "detector/include"}, torch_include),
            std::vector<std::string>{});
}

TEST(Layout, ShufflesComeOnlyFromCommonRandom) {
  // std::shuffle's draws are the standard library's own; common/random.hpp's shuffle is the same on every platform.
  std::vector<std::string> hits =
      filesMatching({"common", "sim", "detector", "trials", "apps", "tools", "bench"}, std::regex("std::shuffle"));
  std::erase_if(hits,
                [](const std::string& h) { return h.starts_with("common/include/graspbench/common/random.hpp"); });
  EXPECT_EQ(hits, std::vector<std::string>{});
}

TEST(Layout, TheReadmeLayoutTableNamesEveryCodeFolder) {
  const std::string readme = fileText(kSource / "README.md");
  const size_t start = readme.find("## Layout");
  ASSERT_NE(start, std::string::npos) << "README.md has no Layout section";
  const std::string table = readme.substr(start, readme.find("\n## ", start + 1) - start);
  // Folders the table names (first column, in backticks) must exist.
  const std::regex row("\\n\\| `([^`|]+)/`");
  std::set<std::string> named;
  for (std::sregex_iterator it(table.begin(), table.end(), row), end; it != end; ++it) {
    named.insert((*it)[1].str());
    EXPECT_TRUE(fs::is_directory(kSource / (*it)[1].str())) << "README.md's layout names " << (*it)[1] << "/";
  }
  // And every room of the libraries and the program is in it.
  std::vector<std::string> rooms = {"apps/graspbench", "common", "detector", "trials"};
  for (const auto& e : fs::directory_iterator(kSource / "sim/src"))
    if (e.is_directory()) rooms.push_back("sim/src/" + e.path().filename().string());
  for (const std::string& r : rooms) EXPECT_TRUE(named.count(r)) << "README.md's layout table lacks `" << r << "/`";
}

}  // namespace
