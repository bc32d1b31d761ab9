#pragma once
// Whether an output path names the file a command reads: writing there (atomically, by rename)
// would replace the input with the output.

#include <filesystem>

namespace mpos::cli {

// True when `a` and `b` are the same file: the same device and inode when both exist (so also
// through a hard link or a symlink), or the same path once both are absolute and normalized
// (symlinks resolved as far as the path exists).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace mpos::cli
