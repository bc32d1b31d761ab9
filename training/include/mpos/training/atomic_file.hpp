#pragma once
// Writing a file so that readers see either the old content or the whole new one, never a part:
// the content goes to a temporary file in the same directory, is flushed to disk, and is then
// renamed over the target (rename is atomic within one file system). Traces and models are
// written so.
//
// The temporary file is `.<name>.tmp.<pid>.<n>` (the target's name, the writer's pid, a count).
// A writer killed before its rename leaves one behind; each write first removes those of its
// target whose pid is no longer running (never those of a live process: a write may be under
// way there).

#include <filesystem>
#include <string_view>

namespace mpos {

// Throws std::runtime_error naming the path and the failing step; the target is untouched then.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

}  // namespace mpos
