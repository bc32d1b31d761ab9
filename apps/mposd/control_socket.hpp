#pragma once
// The daemon's control socket: a Unix stream socket with file permissions, one request line in,
// one reply out, then the connection closes. Served from the non-RT main loop.

#include <functional>
#include <string>

namespace mpos::daemon {

// Whether a control socket can be created at `path`: not empty, short enough for a Unix socket
// address, in an existing directory, and with nothing but (at most) a socket there: mposd
// replaces only a stale socket, never a regular file, directory or symbolic link. Throws
// std::runtime_error naming the path and what is wrong.
void check_socket_path(const std::string& path);

class ControlSocket {
 public:
  using Handler = std::function<std::string(const std::string&)>;

  // Creates the socket at `path` with permissions `mode`. A stale socket file (nobody listening)
  // is replaced; a live one is an error, so two daemons never share a socket; anything that is
  // not a socket is left alone and is an error (check_socket_path). Throws std::runtime_error
  // naming the path and the reason.
  ControlSocket(std::string path, int mode);
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;
  ~ControlSocket();

  // Waits up to timeout_ms for a client; serves one request with `handle` (request line without
  // the newline → reply text). Returns false on timeout.
  bool serve_one(int timeout_ms, const Handler& handle);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Client side, for the mpos CLI: sends one line and returns the reply. Throws
// std::runtime_error when the daemon cannot be reached.
std::string control_request(const std::string& path, const std::string& request,
                            int timeout_ms = 5000);

}  // namespace mpos::daemon
