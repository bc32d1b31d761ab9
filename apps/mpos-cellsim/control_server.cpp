#include "control_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace mpos::cellsim {

namespace {

constexpr std::size_t kMaxRequestBytes = 4096;
constexpr int kRequestTimeoutMs = 2000;

sockaddr_un address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) {
    throw std::runtime_error("control socket path '" + path + "' is empty or longer than " +
                             std::to_string(sizeof a.sun_path - 1) + " characters");
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

std::runtime_error error(const std::string& what, int err) {
  return std::runtime_error(what + ": " + std::strerror(err));
}

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Waits for `events` on fd until the absolute deadline (steady ms); false on timeout.
bool wait_for(int fd, short events, std::int64_t deadline_ms) {
  while (true) {
    const std::int64_t left = deadline_ms - now_ms();
    if (left <= 0) {
      return false;
    }
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<std::int64_t>(left, 100)));
    if (r > 0) {
      return true;
    }
    if (r < 0 && errno != EINTR) {
      return false;
    }
  }
}

bool send_all(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// A socket file nobody listens on is left by a crashed run and may be replaced.
void remove_stale(const std::string& path, const sockaddr_un& a) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    return;  // nothing there
  }
  if (!S_ISSOCK(st.st_mode)) {
    throw std::runtime_error("control socket path " + path + " exists and is not a socket");
  }
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (probe < 0) {
    throw error("cannot open a Unix socket", errno);
  }
  const bool live = ::connect(probe, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(probe);
  if (live) {
    throw std::runtime_error("another process is serving the control socket " + path);
  }
  ::unlink(path.c_str());
}

}  // namespace

ControlServer::ControlServer(std::string path, Handler handler)
    : path_(std::move(path)), handler_(std::move(handler)) {
  const sockaddr_un a = address(path_);
  remove_stale(path_, a);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw error("cannot open a Unix socket", errno);
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 16) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw error("cannot listen on the control socket " + path_, err);
  }
}

ControlServer::~ControlServer() {
  stop();
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
}

void ControlServer::start() {
  thread_ = std::thread([this] { accept_loop(); });
}

void ControlServer::stop() {
  stopping_.store(true);
  if (thread_.joinable()) {
    thread_.join();
  }
  reap(true);
}

void ControlServer::reap(bool all) {
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (all || it->done->load()) {
      it->thread.join();
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
}

void ControlServer::accept_loop() {
  while (!stopping_.load()) {
    reap(false);
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) {
      continue;
    }
    const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) {
      continue;
    }
    auto done = std::make_shared<std::atomic<bool>>(false);
    workers_.push_back(Worker{std::thread([this, client, done] {
                                serve(client);
                                ::close(client);
                                done->store(true);
                              }),
                              done});
  }
}

void ControlServer::serve(int fd) const {
  std::string request;
  const std::int64_t deadline = now_ms() + kRequestTimeoutMs;
  std::array<char, 512> buf{};
  while (request.find('\n') == std::string::npos && request.size() < kMaxRequestBytes) {
    if (!wait_for(fd, POLLIN, deadline)) {
      send_all(fd, "error: no request within 2 s\n");
      return;
    }
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      break;  // end of the request without a newline
    }
    request.append(buf.data(), static_cast<std::size_t>(n));
  }
  const std::size_t nl = request.find('\n');
  if (nl != std::string::npos) {
    request.resize(nl);
  }
  std::string reply;
  try {
    reply = handler_(request, stopping_);
  } catch (const std::exception& e) {
    reply = std::string("error: ") + e.what();
  }
  if (reply.empty() || reply.back() != '\n') {
    reply += '\n';
  }
  send_all(fd, reply);
}

std::string control_request(const std::string& path, const std::string& request, int timeout_ms) {
  const sockaddr_un a = address(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    throw error("cannot open a Unix socket", errno);
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd);
    throw error("cannot reach the cell simulator at " + path, err);
  }
  const std::int64_t deadline = now_ms() + timeout_ms;
  std::string reply;
  bool ok = send_all(fd, request + "\n");
  ::shutdown(fd, SHUT_WR);
  std::array<char, 4096> buf{};
  while (ok) {
    if (!wait_for(fd, POLLIN, deadline)) {
      ::close(fd);
      throw std::runtime_error("no reply from " + path + " within " + std::to_string(timeout_ms) +
                               " ms");
    }
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      break;
    }
    reply.append(buf.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!ok) {
    throw std::runtime_error("cannot send the request to " + path);
  }
  return reply;
}

}  // namespace mpos::cellsim
