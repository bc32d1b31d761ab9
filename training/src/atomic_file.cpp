#include "mpos/training/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "mpos/text/number_text.hpp"

namespace mpos {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& target, const std::string& step, int err) {
  throw std::runtime_error("cannot write " + target.string() + ": " + step + ": " +
                           std::strerror(err != 0 ? err : EIO));
}

fs::path directory_of(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

// Temporary files are `.<name>.tmp.<pid>.<n>` beside the target.
std::string temp_prefix(const fs::path& target) {
  std::string prefix(1, '.');  // (not "." + string: GCC 12 warns falsely, -Wrestrict)
  prefix += target.filename().string();
  prefix += ".tmp.";
  return prefix;
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The pid in a temporary file name of `prefix`: `<prefix><pid>` or `<prefix><pid>.<n>`.
std::optional<pid_t> temp_owner(std::string_view name, std::string_view prefix) {
  if (!name.starts_with(prefix)) {
    return std::nullopt;
  }
  name.remove_prefix(prefix.size());
  const std::size_t dot = name.find('.');
  const std::string_view pid_text = name.substr(0, dot);
  if (!all_digits(pid_text) ||
      (dot != std::string_view::npos && !all_digits(name.substr(dot + 1)))) {
    return std::nullopt;
  }
  std::uint64_t pid = 0;
  if (text::parse_integer(pid_text, pid) != text::NumberStatus::ok || pid == 0 ||
      pid > static_cast<std::uint64_t>(INT32_MAX)) {
    return std::nullopt;
  }
  return static_cast<pid_t>(pid);
}

// Removes the target's temporary files whose writer is no longer running: left by a write that
// was killed (or lost power) between creating the file and renaming it. Those of this process
// and of any live one are kept (a write may be under way). Best effort: errors are ignored.
void remove_stale_temps(const fs::path& dir, const fs::path& target) {
  const std::string prefix = temp_prefix(target);
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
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

// Creates the temporary file (O_EXCL: never one that exists); returns its descriptor and sets
// `path`, or throws.
int create_temp(const fs::path& dir, const fs::path& target, fs::path& path) {
  static std::atomic<unsigned> writes{0};
  const std::string stem = temp_prefix(target) + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < 100; ++attempt) {
    path = dir / (stem + std::to_string(writes.fetch_add(1)));
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, kFileMode);
    if (fd >= 0) {
      return fd;
    }
    if (errno != EEXIST) {
      break;
    }
  }
  fail(target, "creating a temporary file beside it", errno);
}

// A buffered stream over the descriptor; remembers the first write error.
class FdBuf final : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buffer_(kBufferBytes) { reset(); }

  int error() const { return error_; }
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    const bool ok = n == 0 || write_all(pbase(), n);
    reset();
    return ok && error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) {
      return traits_type::eof();
    }
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }

  std::streamsize xsputn(const char* s, std::streamsize count) override {
    const auto n = static_cast<std::size_t>(count);
    if (error_ != 0) {
      return 0;
    }
    if (n > static_cast<std::size_t>(epptr() - pptr())) {
      if (!drain()) {
        return 0;
      }
      if (n >= buffer_.size()) {
        return write_all(s, n) ? count : 0;
      }
    }
    std::memcpy(pptr(), s, n);
    pbump(static_cast<int>(n));
    return count;
  }

  int sync() override { return drain() ? 0 : -1; }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{64} * 1024;

  void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

  bool write_all(const char* data, std::size_t n) {
    while (n > 0 && error_ == 0) {
      const ssize_t w = ::write(fd_, data, n);
      if (w < 0) {
        if (errno != EINTR) {
          error_ = errno;
        }
        continue;
      }
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    return error_ == 0;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

}  // namespace

struct AtomicFile::State {
  State(fs::path t, fs::path d) : target(std::move(t)), dir(std::move(d)) {}

  // Closes and removes the temporary file (a failed or abandoned write).
  void discard() {
    if (fd >= 0) {
      ::close(fd);
      fd = -1;
    }
    if (!temp.empty()) {
      ::unlink(temp.c_str());
      temp_removed = true;
    }
  }

  [[noreturn]] void fail_and_discard(const std::string& step, int err) {
    discard();
    fail(target, step, err);
  }

  fs::path target;
  fs::path dir;
  fs::path temp;
  int fd = -1;
  std::optional<FdBuf> buf;
  std::optional<std::ostream> out;
  bool committed = false;
  bool temp_removed = false;
};

AtomicFile::AtomicFile(fs::path target) {
  fs::path dir = directory_of(target);
  state_ = std::make_unique<State>(std::move(target), std::move(dir));
  remove_stale_temps(state_->dir, state_->target);
  state_->fd = create_temp(state_->dir, state_->target, state_->temp);
  state_->buf.emplace(state_->fd);
  state_->out.emplace(&*state_->buf);
}

AtomicFile::~AtomicFile() {
  if (!state_->committed && !state_->temp_removed) {
    state_->discard();
  }
}

void AtomicFile::write(std::string_view data) {
  State& s = *state_;
  if (s.committed || s.temp_removed) {
    fail(s.target, "writing", EBADF);
  }
  s.out->write(data.data(), static_cast<std::streamsize>(data.size()));
  if (s.buf->error() != 0 || !*s.out) {
    s.fail_and_discard("writing", s.buf->error());
  }
}

std::ostream& AtomicFile::stream() { return *state_->out; }

bool AtomicFile::good() const {
  return !state_->temp_removed && state_->buf->error() == 0 && !state_->out->fail();
}

void AtomicFile::commit() {
  State& s = *state_;
  if (s.committed || s.temp_removed) {
    fail(s.target, "committing", EBADF);
  }
  s.out->flush();
  if (s.buf->error() != 0 || !*s.out) {
    s.fail_and_discard("writing", s.buf->error());
  }
  if (::fsync(s.fd) != 0) {
    s.fail_and_discard("flushing to disk", errno);
  }
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) {
    s.fail_and_discard("closing", errno);
  }
  if (::rename(s.temp.c_str(), s.target.c_str()) != 0) {
    s.fail_and_discard("renaming " + s.temp.filename().string() + " over it", errno);
  }
  s.committed = true;
  // Makes the rename itself durable; a failure here leaves a complete file, so it is not fatal.
  const int dir_fd = ::open(s.dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

const fs::path& AtomicFile::target() const { return state_->target; }

const fs::path& AtomicFile::temp_path() const { return state_->temp; }

void write_file_atomically(const fs::path& target, std::string_view content) {
  AtomicFile file(target);
  file.write(content);
  file.commit();
}

}  // namespace mpos
