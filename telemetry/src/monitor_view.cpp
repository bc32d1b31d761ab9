#include "mpos/telemetry/monitor_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string_view>
#include <utility>

#include "mpos/hal/dof.hpp"
#include "mpos/hal/signal_frame.hpp"

namespace mpos::telemetry {

namespace {

constexpr int kMinWidth = 50;

bool is_continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0U) == 0x80U; }

// Columns of a UTF-8 string (one per code point).
std::size_t columns(std::string_view s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return !is_continuation(c); }));
}

// The first `cols` columns of s, cut at a character boundary.
std::string_view cut(std::string_view s, std::size_t cols) {
  std::size_t seen = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_continuation(s[i])) {
      if (seen == cols) {
        return s.substr(0, i);
      }
      ++seen;
    }
  }
  return s;
}

// s cut or padded with spaces to exactly `cols` columns.
std::string fit(std::string_view s, std::size_t cols) {
  std::string out(cut(s, cols));
  out.append(cols - columns(out), ' ');
  return out;
}

// snprintf into a std::string (checked against the format like printf).
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  std::array<char, 512> buf{};
  std::va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buf.data(), buf.size(), fmt, args);
  va_end(args);
  if (n < 0) {
    return {};
  }
  return {buf.data(), std::min(static_cast<std::size_t>(n), buf.size() - 1)};
}

class Frame {
 public:
  explicit Frame(std::size_t width) : width_(width) { text_ = "\x1b[H"; }

  void line(std::string_view s) {
    text_ += cut(s, width_);
    text_ += "\x1b[K\n";
  }

  // name=value items, as many to a line as fit.
  void items(const std::vector<std::pair<std::string, std::string>>& items) {
    std::string current = " ";
    for (const auto& [name, value] : items) {
      const std::string item = " " + name + " " + value;
      if (columns(current) + columns(item) > width_ && current.size() > 1) {
        line(current);
        current = " ";
      }
      current += item;
    }
    if (current.size() > 1) {
      line(current);
    }
  }

  std::string finish() {
    text_ += "\x1b[J";
    return std::move(text_);
  }

 private:
  std::size_t width_;
  std::string text_;
};

std::string signal_name(const StatusRecord& status, std::size_t i) {
  if (i < status.signals.size() && !status.signals[i].name.empty()) {
    return status.signals[i].name;
  }
  return "s" + std::to_string(i);
}

// The variant's name (hal/model_variant.hpp), with the Status's signal names.
std::string variant_text(const StatusRecord& status, std::uint8_t variant) {
  std::vector<std::string> names;
  names.reserve(status.signals.size());
  for (std::size_t i = 0; i < status.signals.size(); ++i) {
    names.push_back(signal_name(status, i));
  }
  return "model " + model_variant_name(variant, names);
}

// The bar of one DOF: `cells` (odd) characters between brackets.
std::string bar(double value, double tolerance, std::size_t cells) {
  const std::size_t half = cells / 2;
  std::string b(cells, ' ');
  const std::size_t tol_offset = (half + 1) / 2;
  b[half - tol_offset] = ':';
  b[half + tol_offset] = ':';
  b[half] = '|';
  const double tol = tolerance > 0.0 ? tolerance : 1e-300;
  const double magnitude = std::fabs(value);
  const bool within = magnitude <= tol;
  const bool beyond_scale = magnitude > 2.0 * tol;
  const double scaled = magnitude / (2.0 * tol) * static_cast<double>(half);
  const std::size_t filled =
      beyond_scale ? half : std::min(half, static_cast<std::size_t>(std::lround(scaled)));
  const bool negative = value < 0.0;
  for (std::size_t k = 1; k <= filled; ++k) {
    b[negative ? half - k : half + k] = within ? '=' : '#';
  }
  if (beyond_scale) {
    b[negative ? 0 : cells - 1] = negative ? '<' : '>';
  }
  return "[" + b + "]";
}

void dof_section(Frame& f, const std::vector<CycleRecord>& recent, double tol_mm, double tol_deg,
                 std::size_t width) {
  f.line(format("dr of the last cycle (tolerance %g mm, %g deg; max |dr| over %zu cycles)", tol_mm,
                tol_deg, recent.size()));
  if (recent.empty()) {
    f.line("  no cycles received");
    return;
  }
  const CycleRecord& last = recent.back();
  // Each row: "  X   +0.01230 mm  max   0.02000 " (kPrefix columns), the bar in brackets, " OUT".
  constexpr std::size_t kPrefix = 34;
  constexpr std::size_t kRest = kPrefix + 2 + 4;
  std::size_t cells = width > kRest + 11 ? width - kRest : 11;
  cells = std::min<std::size_t>(cells, 61);
  if (cells % 2 == 0) {
    --cells;
  }
  for (std::size_t j = 0; j < kMaxDofs; ++j) {
    const Dof dof = static_cast<Dof>(j);
    const double tol = is_rotational(dof) ? tol_deg : tol_mm;
    double max_abs = 0.0;
    for (const CycleRecord& c : recent) {
      max_abs = std::max(max_abs, std::fabs(c.delta_r[j]));
    }
    const double v = last.delta_r[j];
    const std::string unit(dof_unit(dof));
    const std::string name(dof_name(dof));
    f.line(format("  %-2s %+10.5f %-3s max %9.5f ", name.c_str(), v, unit.c_str(), max_abs) +
           bar(v, tol, cells) + (std::fabs(v) <= tol ? " ok" : " OUT"));
  }
}

void signal_section(Frame& f, const StatusRecord& status) {
  f.line(format("signals (%zu, model mask 0x%llx)", status.signals.size(),
                static_cast<unsigned long long>(status.signal_mask)));
  for (std::size_t i = 0; i < status.signals.size(); ++i) {
    const SignalHealth& s = status.signals[i];
    const bool used = i < 64 && ((status.signal_mask >> i) & 1U) != 0;
    const char* state = to_string(static_cast<SignalState>(s.state));
    f.line("  " + fit(signal_name(status, i), 16) +
           format(" %14.6g  %-12s %s", s.value, state, used ? "in model" : "unused"));
  }
}

void latency_section(Frame& f, const LatencyRecord* latency) {
  if (latency == nullptr) {
    f.line("latency: none received yet");
    return;
  }
  f.line(
      fit(format("latency over %.3f s (us)", static_cast<double>(latency->period_ns) * 1e-9), 34) +
      format(" %10s %10s %10s %10s", "count", "p50", "p99", "max"));
  for (const LatencySeries& s : latency->series) {
    f.line("  " + fit(s.name, 32) +
           format(" %10llu %10.1f %10.1f %10.1f", static_cast<unsigned long long>(s.count),
                  static_cast<double>(s.p50_ns) * 1e-3, static_cast<double>(s.p99_ns) * 1e-3,
                  static_cast<double>(s.max_ns) * 1e-3));
  }
}

void counter_section(Frame& f, const StatusRecord& status) {
  f.line("counters");
  std::vector<std::pair<std::string, std::string>> items;
  items.reserve(kStatusCounterNames.size());
  for (const CounterName& c : kStatusCounterNames) {
    items.emplace_back(c.name, std::to_string(status.counters.*c.value));
  }
  f.items(items);
  for (const SourceStatus& s : status.sources) {
    f.line("source " + s.kind + (s.device.empty() ? "" : " " + s.device) + ": " + s.state +
           (s.last_error.empty() ? "" : " (last error: " + s.last_error + ")"));
    const SourceCounters& k = s.counters;
    f.items({{"received", std::to_string(k.received)},
             {"malformed", std::to_string(k.malformed)},
             {"lost", std::to_string(k.lost)},
             {"stale", std::to_string(k.stale)},
             {"foreign", std::to_string(k.foreign)},
             {"errors", std::to_string(s.errors)},
             {"reopens", std::to_string(s.reopens)}});
  }
}

}  // namespace

std::string render_monitor(const StatusRecord& status, const LatencyRecord* latency,
                           const std::vector<CycleRecord>& recent, double tolerance_mm,
                           double tolerance_deg, int width) {
  const auto w = static_cast<std::size_t>(std::max(width, kMinWidth));
  Frame f(w);
  const std::string state =
      status.state_name.empty() ? std::to_string(status.state) : status.state_name;
  f.line("mpos monitor  daemon " + (status.daemon.empty() ? std::string("?") : status.daemon) +
         "  state " + state + "  robot " +
         (status.robot_connected ? "connected" : "not connected"));
  if (status.fault == 0) {
    f.line("fault: none");
  } else {
    f.line(format("fault: %u detail %llu  ", static_cast<unsigned>(status.fault),
                  static_cast<unsigned long long>(status.fault_detail)) +
           status.fault_text);
  }
  std::string model = "model " + (status.model_id.empty() ? std::string("none") : status.model_id) +
                      " v" + std::to_string(status.model_version);
  if (!recent.empty()) {
    model += "  " + variant_text(status, recent.back().model_variant) + "  ipoc " +
             std::to_string(recent.back().ipoc);
  }
  f.line(model);
  f.line("");
  dof_section(f, recent, tolerance_mm, tolerance_deg, w);
  f.line("");
  signal_section(f, status);
  f.line("");
  latency_section(f, latency);
  f.line("");
  counter_section(f, status);
  return f.finish();
}

}  // namespace mpos::telemetry
