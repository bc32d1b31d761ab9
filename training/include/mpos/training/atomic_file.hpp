#pragma once
// Writing a file so that readers see either the old content or the whole new one, never a part.
// Every file mpos writes goes this way: traces and models, `mpos record`'s CSV files, `mpos
// plot`'s PNG and its --meta JSON, the simulators' CSV logs.
//
// - The content goes to a temporary file in the target's directory (so the rename stays on one
//   file system), `.<name>.tmp.<pid>.<n>`: hidden, named after the target, the writer's pid and a
//   count of this process's writes. It is created with O_EXCL, so it never takes over a file
//   that exists.
// - commit() flushes it to disk (fsync), renames it over the target (atomic), then syncs the
//   directory so that the rename survives a power loss.
// - On every failure, and when the AtomicFile is destroyed without a commit (an error, an
//   exception), the temporary file is removed and the target is untouched.
// - A writer that is killed (or loses power) leaves its temporary file behind. Each AtomicFile
//   first removes those of its target whose pid no longer runs (never those of a live process:
//   a write may be under way there).
// - Permissions: one policy for all, 0644 (rw-r--r--) less the process's umask, as for any file
//   a program creates with open(2). A replaced target gets these too, not its old mode.
//
// The content is written with write() / stream() or, for a program that writes a file by name
// itself (the plot script), to temp_path(): the file exists, open it for writing (truncating is
// fine) and keep its inode.

#include <filesystem>
#include <memory>
#include <ostream>
#include <string_view>

namespace mpos {

inline constexpr unsigned kFileMode = 0644;

class AtomicFile {
 public:
  // Removes the target's stale temporary files, then creates one. Throws std::runtime_error
  // naming the target and the failing step.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // without commit(): removes the temporary file

  // Appends. Throws std::runtime_error on a write error (e.g. the disk is full).
  void write(std::string_view data);
  // The same file as a buffered std::ostream (for writers that take one); a write error sets
  // its badbit, and commit() throws naming it.
  std::ostream& stream();
  // False once a write failed.
  bool good() const;

  // Flushes, fsyncs, renames over the target and syncs the directory. Throws
  // std::runtime_error naming the failing step; the temporary file is removed then.
  void commit();

  const std::filesystem::path& target() const;
  const std::filesystem::path& temp_path() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// One AtomicFile with `content`. Throws std::runtime_error naming the path and the failing
// step; the target is untouched then.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

}  // namespace mpos
