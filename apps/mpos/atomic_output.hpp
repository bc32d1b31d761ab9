#pragma once
// An output file written as a stream and published whole: the data goes to a temporary file
// next to the target, and commit() flushes it to disk and renames it over the target (atomic
// within one file system), so a reader sees the old file or the complete new one. Without a
// commit (an error, an exception) the temporary file is removed and the target is untouched.

#include <filesystem>
#include <fstream>
#include <string>

namespace mpos::cli {

class AtomicOutput {
 public:
  // Creates the temporary file (mode 0666 less the umask). Throws std::runtime_error naming the
  // path when it cannot.
  explicit AtomicOutput(std::filesystem::path target);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  std::ostream& stream() { return out_; }
  // False once a write failed (e.g. the disk is full).
  bool good() const { return !out_.fail(); }
  const std::filesystem::path& target() const { return target_; }

  // Flushes, syncs and renames. Throws std::runtime_error naming the failing step.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace mpos::cli
