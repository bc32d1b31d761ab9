#pragma once
// The mpos commands that talk to a running mposd through its control socket:
// status, stop, track, position, train, model, shutdown.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace mpos::cli {

struct DaemonArgs {
  std::string socket = "/run/mpos/mposd.sock";
  bool force = false;        // train: activate even a model below the minimum R²
  bool wait = false;         // position: wait for done or fault
  double timeout_s = 120.0;  // train / position --wait: give up after this long
  // model: nothing (show it), or "accept SIGNAL" / "reteach SIGNAL".
  std::vector<std::string> model_words;
  bool plain_tracking = false;  // track --plain: no velocity feed-forward
  bool no_encoder = false;      // track --no-encoder: the velocity estimated, not the encoder's
};

// Registers the subcommands; returns them so main can tell which was parsed.
std::vector<CLI::App*> add_daemon_commands(CLI::App& app, DaemonArgs& args);

// Sends the subcommand's request; prints the reply. 0 when mposd said ok, 1 when it said error
// or could not be reached; train: 3 when the model was not good enough to activate; position
// --wait: 1 on a fault or timeout; model reteach: waits for the re-teach, 1 when it failed.
int run_daemon_command(const std::string& name, const DaemonArgs& args);

}  // namespace mpos::cli
