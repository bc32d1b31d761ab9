#include "mpos/training/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace mpos {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* step, int err) {
  throw std::runtime_error("cannot write " + path.string() + ": " + step + ": " +
                           std::strerror(err));
}

// Temporary files are `.<name>.tmp.<pid>.<n>` beside the target: hidden, named after the
// target and the writer's process, n counting this process's writes (so that two threads may
// write one target).
std::string temp_prefix(const std::filesystem::path& target) {
  std::string prefix(1, '.');  // (not "." + string: GCC 12 warns falsely, -Wrestrict)
  prefix += target.filename().string();
  prefix += ".tmp.";
  return prefix;
}

// The pid in a temporary file name of `prefix`: `<prefix><pid>` or `<prefix><pid>.<n>`.
std::optional<pid_t> temp_owner(std::string_view name, std::string_view prefix) {
  if (!name.starts_with(prefix)) {
    return std::nullopt;
  }
  name.remove_prefix(prefix.size());
  pid_t pid = 0;
  const char* const end = name.data() + name.size();
  const auto [ptr, ec] = std::from_chars(name.data(), end, pid);
  if (ec != std::errc() || ptr == name.data() || pid <= 0) {
    return std::nullopt;
  }
  if (ptr != end) {
    if (*ptr != '.') {
      return std::nullopt;
    }
    std::size_t n = 0;
    const auto [n_end, n_ec] = std::from_chars(ptr + 1, end, n);
    if (n_ec != std::errc() || n_end == ptr + 1 || n_end != end) {
      return std::nullopt;
    }
  }
  return pid;
}

// Removes the target's temporary files whose writer is no longer running: left by a write that
// was killed (or lost power) between creating the file and renaming it. Those of this process
// and of any live one are kept (a write may be under way). Best effort: errors are ignored.
void remove_stale_temps(const std::filesystem::path& dir, const std::filesystem::path& target) {
  const std::string prefix = temp_prefix(target);
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  for (; !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto pid = temp_owner(name, prefix);
    std::error_code type_ec;
    if (!pid || *pid == ::getpid() || !it->is_regular_file(type_ec) || type_ec) {
      continue;
    }
    if (::kill(*pid, 0) != 0 && errno == ESRCH) {
      ::unlink(it->path().c_str());
    }
  }
}

// Creates the temporary file (O_EXCL: never one that exists) and returns its descriptor and
// path; -1, errno and an empty path when it cannot.
int create_temp(const std::filesystem::path& dir, const std::filesystem::path& target,
                std::string& path) {
  static std::atomic<unsigned> writes{0};
  const std::string stem = temp_prefix(target) + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < 100; ++attempt) {
    path = (dir / (stem + std::to_string(writes.fetch_add(1)))).string();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd >= 0) {
      return fd;
    }
    if (errno != EEXIST) {
      break;
    }
  }
  path.clear();
  return -1;
}

// Closes the descriptor and removes the temporary file unless the write went through.
class TempFile {
 public:
  TempFile(const std::filesystem::path& dir, const std::filesystem::path& target)
      : fd_(create_temp(dir, target, path_)) {}  // (path_ is declared, so made, first)
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    if (!committed_ && !path_.empty()) {
      ::unlink(path_.c_str());
    }
  }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void commit() { committed_ = true; }

 private:
  std::string path_;
  int fd_;
  bool committed_ = false;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& target, std::string_view content) {
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  remove_stale_temps(dir, target);
  TempFile tmp(dir, target);
  if (tmp.fd() < 0) {
    fail(target, "creating a temporary file beside it", errno);
  }
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(tmp.fd(), content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      fail(target, "writing", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fchmod(tmp.fd(), 0644) != 0) {
    fail(target, "setting permissions", errno);
  }
  if (::fsync(tmp.fd()) != 0) {
    fail(target, "flushing to disk", errno);
  }
  if (tmp.close() != 0) {
    fail(target, "closing", errno);
  }
  if (::rename(tmp.path().c_str(), target.c_str()) != 0) {
    fail(target, "renaming the temporary file over it", errno);
  }
  tmp.commit();
  // Make the rename itself durable; a failure here leaves a complete file, so it is not fatal.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace mpos
