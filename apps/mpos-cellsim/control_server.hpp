#pragma once
// The cell simulator's control socket: a Unix stream socket, one text request per connection
// (a line), one reply, then the connection closes. Each connection is served on its own thread,
// so a blocking request (`wait`) does not hold up `status`. Replies starting with "error: " are
// errors; `mpos-cellsim ctl` exits 1 on them.

#include <atomic>
#include <functional>
#include <list>
#include <memory>
#include <string>
#include <thread>

namespace mpos::cellsim {

class ControlServer {
 public:
  // request line (without newline), and a flag that turns true when the server stops (a
  // blocking handler should give up then) → reply text.
  using Handler = std::function<std::string(const std::string&, const std::atomic<bool>&)>;

  // Creates the socket at `path`. A stale socket file (nobody listening) is replaced; a live one,
  // or a path that is not a socket, is an error. Throws std::runtime_error naming the path.
  ControlServer(std::string path, Handler handler);
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  ~ControlServer();  // stop(), then the socket file is removed

  void start();
  void stop();

 private:
  struct Worker {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };

  void accept_loop();
  void serve(int fd) const;
  void reap(bool all);

  std::string path_;
  Handler handler_;
  int fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  std::list<Worker> workers_;  // only touched by the accept thread and, after it ends, stop()
};

// Sends one request and returns the reply. Throws std::runtime_error when the simulator cannot
// be reached or does not answer within timeout_ms.
std::string control_request(const std::string& path, const std::string& request, int timeout_ms);

}  // namespace mpos::cellsim
