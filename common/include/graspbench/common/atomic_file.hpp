#pragma once
/// \file atomic_file.hpp
/// Replacing a file through a temporary beside it and a rename, so that a reader (or a parallel writer, or a
/// run killed half-way) never sees half a file: the target holds either its old contents or the new ones.

#include <filesystem>
#include <functional>
#include <string_view>

namespace graspbench {

/// A fresh temporary name beside `target` ("<target>.tmp-<pid>-<n>"): unique per process and call, so parallel
/// writers of the same target never share a temporary.
std::filesystem::path temporaryPathBeside(const std::filesystem::path& target);

/// Calls `write(temporary)` to produce the new contents, then renames the temporary over `target`. If `write`
/// throws, or the rename fails, the temporary is removed and `target` is left as it was; rename failures throw
/// std::runtime_error naming both paths.
void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temporary)>& write);

/// replaceFileAtomically() with `contents` as the new bytes; throws std::runtime_error naming the file when it
/// cannot be written.
void writeFileAtomically(const std::filesystem::path& target, std::string_view contents);

}  // namespace graspbench
