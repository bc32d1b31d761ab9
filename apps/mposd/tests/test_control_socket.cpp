// mposd's control socket: the shared control server (drivers/net/tests/test_control_server.cpp
// tests it on its own) with the configured permissions, mposd's name in what it says, and the
// mpos CLI's client.

#include "control_socket.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"

namespace mpos::daemon {
namespace {

namespace fs = std::filesystem;

std::string echo(const std::string& line) { return line == "ping" ? "pong" : "error: " + line; }

// control_request, as the mpos CLI sends it, answered by `socket` on this thread.
std::string request(ControlSocket& socket, const std::string& line) {
  auto reply = std::async(std::launch::async, [&] { return control_request(socket.path(), line); });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);  // liveness
  while (reply.wait_for(std::chrono::seconds(0)) != std::future_status::ready &&
         std::chrono::steady_clock::now() < give_up) {
    socket.serve(10, echo);
  }
  return reply.get();
}

TEST(MposdControlSocket, AnswersTheCliClientWithTheConfiguredPermissions) {
  const test::TempDir dir("mposd-ctl");
  ControlSocket socket((dir / "s.sock").string(), 0660);
  EXPECT_EQ(request(socket, "ping"), "pong\n");
  EXPECT_EQ(request(socket, "nope"), "error: nope\n");
  EXPECT_EQ((fs::status(dir / "s.sock").permissions() & fs::perms::all),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::group_write);
}

TEST(MposdControlSocket, TwoDaemonsNeverShareASocket) {
  const test::TempDir dir("mposd-ctl");
  const std::string path = (dir / "s.sock").string();
  const ControlSocket first(path, 0600);
  try {
    const ControlSocket second(path, 0600);
    FAIL() << "two daemons on one socket";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another mposd is already serving " + path),
              std::string::npos)
        << e.what();
  }
}

TEST(MposdControlSocket, TheCliNamesADaemonThatIsNotThere) {
  const test::TempDir dir("mposd-ctl");
  const std::string path = (dir / "s.sock").string();
  try {
    (void)control_request(path, "status");
    FAIL() << "reached nobody";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot reach mposd at " + path), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpos::daemon
