#pragma once
/// \file build_info.hpp
/// The source revision a binary was built from, fixed at build time (cmake/build_info.cmake runs at every
/// build), so a record names the code that produced it even when the checkout has moved on since. Link
/// graspbench_build_info to use it.

#include <string>

namespace graspbench {

/// The 40-hex-digit commit of the source tree at build time, or "unknown" when the sources were not a git
/// checkout (a tarball) or git was not found.
const char* buildGitCommit();

/// Whether tracked files differed from that commit at build time (false when the commit is unknown).
bool buildGitDirty();

/// buildGitCommit() with "-dirty" appended when buildGitDirty(): the form every record's git_commit takes.
inline std::string buildGitDescription() { return std::string(buildGitCommit()) + (buildGitDirty() ? "-dirty" : ""); }

}  // namespace graspbench
