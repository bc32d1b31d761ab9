#pragma once
// The daemon's control socket: a Unix stream socket with file permissions, one request line in,
// one reply out, then the connection closes. Served from the non-RT main loop, which it never
// holds up: the listening and client sockets are non-blocking, several clients are in flight at
// once, and each client has a deadline, so a slow or silent client delays nobody.

#include <poll.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mpos::daemon {

struct ControlLimits {
  std::size_t max_clients = 16;          // in flight at once; more are told "busy" and closed
  int deadline_ms = 2000;                // to send the request line; again, to take the whole reply
  std::size_t max_request_bytes = 4096;  // a longer request line drops the client
};

// What happened to the clients since the socket was created.
struct ControlStats {
  std::uint64_t answered = 0;   // requests handled
  std::uint64_t timed_out = 0;  // dropped at their deadline (no request line, or reply not taken)
  std::uint64_t oversized = 0;  // dropped for a request line over max_request_bytes
  std::uint64_t refused = 0;    // turned away: max_clients were in flight
};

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
  ControlSocket(std::string path, int mode, ControlLimits limits = {});
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;
  ~ControlSocket();

  // Waits up to timeout_ms for something to do (less when a client's deadline comes first),
  // then does what is ready without blocking: accepts new clients, reads request lines, answers
  // complete ones with `handle` (request line without the newline → reply text; it runs on the
  // caller's thread, and an exception it throws becomes an "error: …" reply), writes replies as
  // far as the clients take them, and drops clients past their deadline. Returns the number of
  // requests answered.
  std::size_t serve(int timeout_ms, const Handler& handle);

  std::size_t clients() const { return clients_.size(); }  // in flight
  const ControlStats& stats() const { return stats_; }
  const std::string& path() const { return path_; }

 private:
  struct Client {
    int fd = -1;
    std::int64_t deadline_ms = 0;
    std::string in;   // the request line so far
    std::string out;  // the reply
    std::size_t sent = 0;
    bool replying = false;
    bool done = false;  // to be closed
  };

  void accept_clients(std::int64_t now_ms);
  // Reads what the client sent; answers a complete line. True when a request was answered.
  bool read_request(Client& c, const Handler& handle, std::int64_t now_ms);
  void answer(Client& c, const std::string& line, const Handler& handle, std::int64_t now_ms);
  void write_reply(Client& c);
  void close_done();

  std::string path_;
  ControlLimits limits_;
  int fd_ = -1;
  std::vector<Client> clients_;
  std::vector<pollfd> poll_;  // reused: the listening socket, then each client
  ControlStats stats_;
};

// Client side, for the mpos CLI: sends one line and returns the reply. Throws
// std::runtime_error when the daemon cannot be reached.
std::string control_request(const std::string& path, const std::string& request,
                            int timeout_ms = 5000);

}  // namespace mpos::daemon
