#include "daemon_commands.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "control_socket.hpp"
#include "exit_codes.hpp"

namespace mpos::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Polls `request` until `finished` says so or the timeout passes; returns the last reply. A
// reply may take as long as the time left: mposd answers only between the steps of its main
// loop, and the solve at the end of a training is one step (seconds on a slow or emulated box).
template <typename Finished>
nlohmann::json poll(const DaemonArgs& args, const std::string& request, Finished finished) {
  const auto until = Clock::now() + std::chrono::duration<double>(args.timeout_s);
  while (true) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    const int wait_ms = static_cast<int>(std::clamp<std::int64_t>(left, 5000, 600'000));
    nlohmann::json j =
        nlohmann::json::parse(daemon::control_request(args.socket, request, wait_ms));
    if (finished(j) || Clock::now() > until) {
      return j;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

int train(const DaemonArgs& args) {
  const std::string reply =
      daemon::control_request(args.socket, args.force ? "train force" : "train");
  std::cerr << reply << "\n";
  if (reply.rfind("error", 0) == 0) {
    return kExitFailure;
  }
  const nlohmann::json t = poll(
      args, "training", [](const nlohmann::json& j) { return j.value("state", "") != "running"; });
  const std::string state = t.value("state", "");
  if (state == "running") {
    std::cerr << "mpos train: still running after " << args.timeout_s << " s\n";
    return kExitFailure;
  }
  if (state != "done") {
    std::cerr << "mpos train: " << t.value("error", "failed") << "\n";
    return kExitFailure;
  }
  std::cout << t.value("report", "");
  std::cout << "trace: " << t.value("trace", "") << "\nmodel: " << t.value("model", "") << "\n";
  if (t.contains("response")) {
    std::cout << "robot response: dead time " << t["response"].value("delay_cycles", 0)
              << " cycles, lag " << t["response"].value("lag_s", 0.0) * 1000.0 << " ms\n";
  }
  if (!t.value("activated", false)) {
    std::cout << "not activated: " << t.value("verdict", "") << " (use --force)\n";
    return kExitNoSolution;
  }
  std::cout << "activated\n";
  return kExitOk;
}

// `mpos model reteach SIGNAL`: starts it, then waits for its record in `model`.
int reteach_and_wait(const DaemonArgs& args, const std::string& request) {
  const std::string reply = daemon::control_request(args.socket, request);
  std::cerr << reply << "\n";
  if (reply.rfind("error", 0) == 0) {
    return kExitFailure;
  }
  const nlohmann::json m = poll(args, "model", [](const nlohmann::json& j) {
    return j.contains("reteach") && j["reteach"].value("state", "") != "running";
  });
  if (!m.contains("reteach") || m["reteach"].value("state", "") != "done") {
    std::cerr << "mpos model reteach: "
              << (m.contains("reteach") ? m["reteach"].value("error", "still running")
                                        : std::string("no re-teach record"))
              << "\n";
    return kExitFailure;
  }
  const nlohmann::json& r = m["reteach"];
  std::cout << r.value("signal", "") << ": nominal " << r.value("old_nominal", 0.0) << " -> "
            << r.value("new_nominal", 0.0) << " (zero shift " << r.value("shift", 0.0) << ", "
            << r.value("rows", 0) << " cycles)\nmodel: " << m.value("model", "") << "\n";
  return kExitOk;
}

int position_and_wait(const DaemonArgs& args) {
  const std::string reply = daemon::control_request(args.socket, "position");
  if (reply.rfind("error", 0) == 0) {
    std::cerr << reply << "\n";
    return kExitFailure;
  }
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let the request take effect
  const nlohmann::json s = poll(args, "status", [](const nlohmann::json& j) {
    const std::string state = j.value("state", "");
    return state == "done" || state == "fault" || state == "idle";
  });
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string state = s.value("state", "");
  std::cout << state << " after about " << took << " s";
  if (state == "fault") {
    std::cout << ": " << s.value("fault", "");
    if (s.contains("fault_dof")) {
      std::cout << " (" << s["fault_dof"].get<std::string>() << ")";
    }
  }
  std::cout << "\n";
  return state == "done" ? kExitOk : kExitFailure;
}

}  // namespace

std::vector<CLI::App*> add_daemon_commands(CLI::App& app, DaemonArgs& args) {
  const std::pair<const char*, const char*> commands[] = {
      {"status", "Show mposd's state, signals, counters and latency (JSON)"},
      {"stop", "Stop any motion: zero corrections from now on"},
      {"track",
       "Follow the part without end (a moving conveyor), its velocity fed forward; --plain "
       "without (for comparison)"},
      {"position", "Correct until every DOF is within tolerance for the hold time"},
      {"train", "Train: move the robot along each DOF, record the trace, solve and activate"},
      {"model",
       "Show the active model, its drop models, the signals added since its training (JSON); "
       "'model accept SIGNAL' activates a model with an added signal, 'model reteach SIGNAL' "
       "re-teaches a replaced sensor's zero"},
      {"shutdown", "Ask mposd to exit cleanly"},
  };
  std::vector<CLI::App*> out;
  for (const auto& [name, help] : commands) {
    CLI::App* cmd = app.add_subcommand(name, help);
    cmd->add_option("--socket", args.socket, "mposd's control socket")->capture_default_str();
    out.push_back(cmd);
  }
  out[3]->add_flag("--wait", args.wait, "Wait until positioning is done (exit 0) or faults (1)");
  out[3]->add_option("--timeout", args.timeout_s, "Seconds to wait")->capture_default_str();
  out[4]->add_flag("--force", args.force, "Activate the model even if its R² is too low");
  out[4]->add_option("--timeout", args.timeout_s, "Seconds to wait")->capture_default_str();
  out[2]->add_flag(
      "--plain", args.plain_tracking,
      "Track without feeding the part's velocity forward (it then lags a moving part)");
  out[2]->add_flag("--no-encoder", args.no_encoder,
                   "Feed forward the velocity estimated from the loop's measurements, not the "
                   "configured conveyor encoder's (for comparison)");
  out[5]->add_option("action", args.model_words, "accept SIGNAL | reteach SIGNAL")->expected(0, 2);
  return out;
}

int run_daemon_command(const std::string& name, const DaemonArgs& args) {
  try {
    if (name == "train") {
      return train(args);
    }
    if (name == "position" && args.wait) {
      return position_and_wait(args);
    }
    std::string request = name;
    if (name == "track" && args.plain_tracking) {
      request = "track plain";
    } else if (name == "track" && args.no_encoder) {
      request = "track no-encoder";
    }
    if (name == "model") {
      for (const std::string& w : args.model_words) {
        request += " " + w;
      }
      if (!args.model_words.empty() && args.model_words.front() == "reteach") {
        return reteach_and_wait(args, request);
      }
    }
    const std::string reply = daemon::control_request(args.socket, request);
    std::cout << reply;
    if (reply.empty() || reply.back() != '\n') {
      std::cout << "\n";
    }
    return reply.rfind("error", 0) == 0 ? kExitFailure : kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "mpos " << name << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace mpos::cli
