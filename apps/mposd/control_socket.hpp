#pragma once
// mposd's control socket: the shared Unix control server (mpos/net/control_server.hpp) under
// mposd's name, with the socket file's permissions from the configuration. The daemon's main
// loop drives it with serve() and provides the request handler (Daemon::handle).

#include <string>
#include <utility>

#include "mpos/net/control_server.hpp"

namespace mpos::daemon {

using net::check_socket_path;
using net::ControlLimits;
using net::ControlStats;

class ControlSocket : public net::ControlServer {
 public:
  ControlSocket(std::string path, int mode, ControlLimits limits = {})
      : ControlServer(std::move(path), "mposd", mode, limits) {}
};

// Client side, for the mpos CLI: sends one line and returns the reply. Throws
// std::runtime_error when the daemon cannot be reached or does not answer.
inline std::string control_request(const std::string& path, const std::string& request,
                                   int timeout_ms = 5000) {
  return net::control_request(path, request, timeout_ms, "mposd");
}

}  // namespace mpos::daemon
