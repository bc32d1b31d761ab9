#include "atomic_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace mpos::cli {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& step, int err) {
  throw std::runtime_error("cannot write " + path.string() + ": " + step + ": " +
                           std::strerror(err));
}

// fsync of a file or directory by path.
int sync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) {
    return errno;
  }
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

}  // namespace

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  const std::filesystem::path dir =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::string stem(1, '.');  // (not "." + string: GCC 12 warns falsely, -Wrestrict)
  stem += target_.filename().string();
  stem += ".tmp-" + std::to_string(::getpid());
  // O_EXCL: never take over a file that exists; try a few names.
  for (int attempt = 0;; ++attempt) {
    temp_ = dir / (stem + "-" + std::to_string(attempt));
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      break;
    }
    if (errno != EEXIST || attempt >= 100) {
      fail(target_, "creating " + temp_.string(), errno);
    }
  }
  out_.open(temp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    const int err = errno;
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    fail(target_, "opening " + temp_.string(), err);
  }
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicOutput::commit() {
  out_.flush();
  if (!out_) {
    fail(target_, "writing", errno != 0 ? errno : EIO);
  }
  out_.close();
  if (out_.fail()) {
    fail(target_, "closing", errno != 0 ? errno : EIO);
  }
  if (const int err = sync_path(temp_, O_RDONLY); err != 0) {
    fail(target_, "fsync", err);
  }
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    fail(target_, "renaming " + temp_.string(), errno);
  }
  committed_ = true;
  const std::filesystem::path dir =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  sync_path(dir, O_RDONLY | O_DIRECTORY);  // best effort: the rename is durable once this ran
}

}  // namespace mpos::cli
