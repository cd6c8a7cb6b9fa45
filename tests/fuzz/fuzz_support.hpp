#pragma once
// Shared by the libFuzzer programs in tests/fuzz (docs/hardening.md). The parsers under test read files, so each
// input is written to a file in a scratch folder first; the folder can hold links to the project's asset folders
// so that relative references in an input (meshes, URDFs, object files) resolve as they do in the source tree.
//
// A parser may reject an input only with the exception its header documents (the CLI turns those into exit 2
// with a message). Anything else escaping it is a finding: rejectsOnlyWith() aborts, and libFuzzer saves the
// input as a crash.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>

#include <cxxabi.h>

namespace graspbench_fuzz {

/// The project's source folder, for links to its assets (set by CMake).
inline std::filesystem::path sourceDir() { return GRASPBENCH_SOURCE_DIR; }

/// One scratch folder per process, removed at exit; libFuzzer's -fork/-jobs workers each get their own.
/// The path is never destroyed: the exit handler is registered while it is being built, so it runs after a
/// static's destructor would have (exit handlers run in reverse order) and would read a freed string.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path& dir = *new std::filesystem::path([] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d =
        std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("graspbench-fuzz-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratchDir(), ignored);
    });
    return d;
  }());
  return dir;
}

/// Makes `scratchDir()/link` point at `target` (once per process).
inline void linkInScratch(const std::filesystem::path& link, const std::filesystem::path& target) {
  const auto at = scratchDir() / link;
  std::filesystem::create_directories(at.parent_path());
  std::error_code ec;
  if (!std::filesystem::is_symlink(at, ec)) std::filesystem::create_symlink(target, at);
}

/// Links every regular file of `folder` into `scratchDir()/link_dir`, for inputs that name siblings (an object
/// YAML's mesh, a URDF's meshes).
inline void linkFilesInScratch(const std::filesystem::path& link_dir, const std::filesystem::path& folder) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder))
    if (e.is_regular_file()) linkInScratch(link_dir / e.path().filename(), e.path());
}

/// Writes the fuzz input to `scratchDir()/name` and returns its path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto path = scratchDir() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

[[noreturn]] inline void undocumentedException(const char* what, const char* type) {
  std::fprintf(stderr, "fuzz: undocumented exception escaped the parser: %s: %s\n", type, what);
  std::abort();
}

/// Runs `parse`; returns normally when it succeeds or throws one of `Allowed...`, aborts on any other
/// exception (naming its type and message).
template <typename... Allowed, typename F>
void rejectsOnlyWith(F&& parse) {
  try {
    parse();
  } catch (const std::exception& e) {
    if ((... || (dynamic_cast<const Allowed*>(&e) != nullptr))) return;
    int status = 0;
    char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
    undocumentedException(e.what(), status == 0 ? name : typeid(e).name());
  } catch (...) {
    undocumentedException("(not a std::exception)", "unknown");
  }
}

}  // namespace graspbench_fuzz
