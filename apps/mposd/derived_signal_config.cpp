#include "derived_signal_config.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <unordered_map>

namespace mpos::config {

namespace {

bool is_line(rt::DerivedOp op) {
  return op == rt::DerivedOp::kLineOffset || op == rt::DerivedOp::kLineAngle;
}

void read_inputs(const MapReader& r, DerivedSignalConfig& d) {
  if (!r.has("inputs")) {
    r.fail_key("inputs", "missing (required for source: derived: the signals it is computed from)");
  }
  const YAML::Node list = scalar_list(r, "inputs");
  const bool pair = d.op == rt::DerivedOp::kDifference;
  if (list.size() < 2 || list.size() > rt::kMaxDerivedInputs || (pair && list.size() != 2)) {
    r.fail_key(
        "inputs",
        std::to_string(list.size()) + " inputs; op " + to_string(d.op) + " takes " +
            (pair ? std::string("2 (a − b)") : "2 to " + std::to_string(rt::kMaxDerivedInputs)));
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string name = list[k].Scalar();
    for (std::size_t j = 0; j < k; ++j) {
      if (d.inputs[j] == name) {
        r.fail(list[k], "'" + element(r.path_of("inputs"), k) + "': " + shown(name) +
                            " is already inputs[" + std::to_string(j) + "]");
      }
    }
    d.inputs.push_back(name);
  }
}

void read_positions(const MapReader& r, DerivedSignalConfig& d) {
  if (!is_line(d.op)) {
    r.refuse({"positions"}, "only for op: line_offset or line_angle");
    return;
  }
  if (!r.has("positions")) {
    r.fail_key("positions", "missing (required for op " + std::string(to_string(d.op)) +
                                ": each input's position along the line, mm)");
  }
  const std::vector<double> positions = number_list(r, "positions", "mm");
  if (positions.size() != d.inputs.size()) {
    r.fail_key("positions", std::to_string(positions.size()) + " positions for " +
                                std::to_string(d.inputs.size()) + " inputs: one per input");
  }
  const YAML::Node list = r.child("positions");
  for (std::size_t k = 0; k < positions.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (positions[j] == positions[k]) {
        r.fail(list[k], "'" + element(r.path_of("positions"), k) +
                            "': the same position as positions[" + std::to_string(j) +
                            "]: no line is fitted through one point");
      }
    }
  }
  d.positions = positions;
}

// Depth first from derived signal `i`: appends it to the order after its derived inputs, and
// fails on an input that leads back to a signal still being visited.
void visit(const MapReader& top, DaemonConfig& cfg, std::size_t i, std::vector<int>& mark,
           std::vector<std::string>& path) {
  if (mark[i] == 2) {
    return;
  }
  path.push_back(cfg.signals[i].name);
  if (mark[i] == 1) {
    std::string chain;
    for (const std::string& name : path) {
      chain += (chain.empty() ? "" : " → ") + name;
    }
    top.fail(top.child("signals")[i]["inputs"],
             "'signals[" + std::to_string(i) + "].inputs': derived signals in a cycle: " + chain);
  }
  mark[i] = 1;
  for (const std::size_t in : cfg.signals[i].derived.input_of) {
    if (cfg.signals[in].source == SourceKind::kDerived) {
      visit(top, cfg, in, mark, path);
    }
  }
  mark[i] = 2;
  path.pop_back();
  cfg.derived_order.push_back(i);
}

}  // namespace

void read_derived_signal(const MapReader& r, SignalConfig& s) {
  if (!r.has("op")) {
    r.fail_key("op",
               "missing (required for source: derived: difference, mean, line_offset or "
               "line_angle)");
  }
  static constexpr std::array<rt::DerivedOp, 4> kOps = {
      rt::DerivedOp::kDifference, rt::DerivedOp::kMean, rt::DerivedOp::kLineOffset,
      rt::DerivedOp::kLineAngle};
  s.derived.op = kOps[r.choice("op", {"difference", "mean", "line_offset", "line_angle"}, 0)];
  read_inputs(r, s.derived);
  read_positions(r, s.derived);
  r.refuse(kMeasuredSignalKeys, "not for source: derived (it is valid when its inputs are)");
}

void resolve_derived_signals(const MapReader& top, DaemonConfig& cfg) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    index.emplace(cfg.signals[i].name, i);
  }
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    SignalConfig& s = cfg.signals[i];
    if (s.source != SourceKind::kDerived) {
      continue;
    }
    const YAML::Node list = top.child("signals")[i]["inputs"];
    for (std::size_t k = 0; k < s.derived.inputs.size(); ++k) {
      const std::string path = "'signals[" + std::to_string(i) + "].inputs[" + std::to_string(k) +
                               "]' of '" + s.name + "': ";
      const auto found = index.find(s.derived.inputs[k]);
      if (found == index.end()) {
        top.fail(list[k], path + shown(s.derived.inputs[k]) + " is not a configured signal");
      }
      if (found->second == i) {
        top.fail(list[k], path + "a signal cannot be its own input");
      }
      s.derived.input_of.push_back(found->second);
    }
  }
  std::vector<int> mark(cfg.signals.size(), 0);  // 0 not yet, 1 being visited, 2 ordered
  std::vector<std::string> path;
  for (std::size_t i = 0; i < cfg.signals.size(); ++i) {
    if (cfg.signals[i].source == SourceKind::kDerived) {
      visit(top, cfg, i, mark, path);
    }
  }
}

rt::DerivedSignals make_derived_signals(const DaemonConfig& cfg) {
  rt::DerivedSignals out;
  for (const std::size_t i : cfg.derived_order) {
    const SignalConfig& s = cfg.signals[i];
    rt::DerivedSignal d;
    d.op = s.derived.op;
    d.slot = static_cast<std::uint32_t>(i);
    d.min = s.min;
    d.max = s.max;
    for (std::size_t k = 0; k < s.derived.input_of.size(); ++k) {
      d.input[d.inputs] = static_cast<std::uint32_t>(s.derived.input_of[k]);
      if (k < s.derived.positions.size()) {
        d.position[d.inputs] = s.derived.positions[k];
      }
      ++d.inputs;
    }
    out.add(d);
  }
  return out;
}

}  // namespace mpos::config
