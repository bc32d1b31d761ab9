#include "control_socket.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace mpos::daemon {

namespace {

sockaddr_un address_of(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    throw std::runtime_error("control socket path '" + path + "' is empty or longer than " +
                             std::to_string(sizeof addr.sun_path - 1) + " characters");
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

// Reads until EOF or the deadline; with `one_line`, also stops at a newline (a request, capped
// at 64 KiB). A reply is read whole: it may span lines (JSON).
std::string read_text(int fd, int timeout_ms, bool one_line) {
  std::string text;
  char buf[4096];
  while (!one_line || (text.find('\n') == std::string::npos && text.size() < 65536)) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) {
      break;
    }
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) {
        continue;
      }
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

const char* kind_of(mode_t mode) {
  if (S_ISREG(mode)) {
    return "a regular file";
  }
  if (S_ISDIR(mode)) {
    return "a directory";
  }
  if (S_ISLNK(mode)) {
    return "a symbolic link";
  }
  if (S_ISFIFO(mode)) {
    return "a named pipe";
  }
  if (S_ISCHR(mode) || S_ISBLK(mode)) {
    return "a device";
  }
  return "a file that is not a socket";
}

// Whether a process accepts connections on the socket at `addr` (a stale socket file refuses
// them). Non-blocking, so a live daemon with a full backlog does not hold this up: it counts as
// live.
bool socket_is_live(const sockaddr_un& addr, const std::string& path) {
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (probe < 0) {
    fail("cannot create a socket to probe", path);
  }
  const int r = ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  const int err = errno;
  ::close(probe);
  if (r == 0 || err == EAGAIN || err == EINPROGRESS) {
    return true;
  }
  if (err == ECONNREFUSED) {
    return false;
  }
  errno = err;
  fail("cannot probe the control socket", path);
}

}  // namespace

void check_socket_path(const std::string& path) {
  address_of(path);  // empty or too long
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) {
    dir = ".";
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    throw std::runtime_error("control socket " + path + ": directory " + dir.string() + ": " +
                             std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) {
    throw std::runtime_error("control socket " + path + ": " + dir.string() +
                             " is not a directory");
  }
  if (::lstat(path.c_str(), &st) == 0 && !S_ISSOCK(st.st_mode)) {
    throw std::runtime_error("control socket path " + path + " holds " + kind_of(st.st_mode) +
                             ", not a socket; mposd replaces only a stale socket (remove it or "
                             "choose another path)");
  }
}

ControlSocket::ControlSocket(std::string path, int mode) : path_(std::move(path)) {
  check_socket_path(path_);
  const sockaddr_un addr = address_of(path_);
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0) {
    // A socket (check_socket_path let nothing else through); nobody answering on it means it is
    // left over from a crash: replace it.
    if (socket_is_live(addr, path_)) {
      throw std::runtime_error("another mposd is already serving " + path_);
    }
    if (::unlink(path_.c_str()) != 0 && errno != ENOENT) {
      fail("cannot remove the stale control socket", path_);
    }
  }
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    fail("cannot create the control socket", path_);
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    errno = err;
    fail("cannot bind the control socket", path_);
  }
  if (::chmod(path_.c_str(), static_cast<mode_t>(mode)) != 0 || ::listen(fd_, 8) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    ::unlink(path_.c_str());
    errno = err;
    fail("cannot set up the control socket", path_);
  }
}

ControlSocket::~ControlSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
}

bool ControlSocket::serve_one(int timeout_ms, const Handler& handle) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) {
    return false;
  }
  const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (client < 0) {
    return false;
  }
  std::string line = read_text(client, 1000, true);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) {
    line.pop_back();
  }
  std::string reply = handle(line);
  if (reply.empty() || reply.back() != '\n') {
    reply += '\n';
  }
  write_all(client, reply);
  ::close(client);
  return true;
}

std::string control_request(const std::string& path, const std::string& request, int timeout_ms) {
  const sockaddr_un addr = address_of(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    fail("cannot create a socket for", path);
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    fail("cannot reach mposd at", path);
  }
  write_all(fd, request + "\n");
  ::shutdown(fd, SHUT_WR);
  std::string reply = read_text(fd, timeout_ms, false);
  ::close(fd);
  if (reply.empty()) {
    throw std::runtime_error("mposd at " + path + " did not answer");
  }
  return reply;
}

}  // namespace mpos::daemon
