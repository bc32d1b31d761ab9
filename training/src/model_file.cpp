#include "mpos/training/model_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "linear_range_json.hpp"
#include "mpos/training/atomic_file.hpp"
#include "mpos/training/file_error.hpp"
#include "mpos/training/number_text.hpp"

namespace mpos {

namespace {

using nlohmann::json;

json to_array(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    a.push_back(v[i]);
  }
  return a;
}

json dof_names(const std::vector<Dof>& dofs) {
  json a = json::array();
  for (Dof d : dofs) {
    a.push_back(std::string(dof_name(d)));
  }
  return a;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw FileError(path.string(), 0, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

// Validates one key of a parsed model and reports it by name.
class ModelReader {
 public:
  ModelReader(const json& doc, const std::string& source) : doc_(doc), source_(source) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw FileError(source_, 0, 0, "key '" + key + "': " + what);
  }

  const json& get(const std::string& key) const {
    if (!doc_.contains(key)) {
      throw FileError(source_, 0, 0, "missing the required key '" + key + "'");
    }
    return doc_.at(key);
  }

  double number(const json& v, const std::string& key) const {
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      fail(key, "expected a finite number, found " + v.dump());
    }
    return v.get<double>();
  }

  std::size_t count(const std::string& key) const {
    const json& v = get(key);
    if (!v.is_number_unsigned()) {
      fail(key, "expected a whole number ≥ 0, found " + v.dump());
    }
    return v.get<std::size_t>();
  }

  Eigen::VectorXd vector(const std::string& key, std::size_t size) const {
    const json& v = get(key);
    if (!v.is_array() || v.size() != size) {
      fail(key, "expected an array of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(size));
    for (std::size_t i = 0; i < size; ++i) {
      out[static_cast<Eigen::Index>(i)] = number(v[i], key);
    }
    return out;
  }

  std::vector<std::string> strings(const std::string& key) const {
    const json& v = get(key);
    if (!v.is_array() || v.empty()) {
      fail(key, "expected a non-empty array of names");
    }
    std::vector<std::string> out;
    for (const json& e : v) {
      if (!e.is_string()) {
        fail(key, "expected names, found " + e.dump());
      }
      out.push_back(e.get<std::string>());
    }
    return out;
  }

 private:
  const json& doc_;
  const std::string& source_;
};

json alignment_json(const TraceAlignment& a) {
  json out = {{"applied", a.applied},
              {"delay_s", a.delay_s},
              {"delay_cycles", a.delay_cycles},
              {"cycle_s", a.cycle_s},
              {"dof", dof_names(a.dofs)},
              {"backlash", to_array(a.backlash)},
              {"mean_square_before", a.mean_square_before},
              {"mean_square_after", a.mean_square_after}};
  if (!a.reason.empty()) {
    out["reason"] = a.reason;
  }
  return out;
}

// The optional "alignment" key (absent from models solved before it existed).
TraceAlignment parse_alignment(const json& v, const ModelReader& r) {
  if (!v.is_object() || !v.contains("applied") || !v["applied"].is_boolean() ||
      !v.contains("delay_s") || !v.contains("dof") || !v["dof"].is_array() ||
      !v.contains("backlash") || !v["backlash"].is_array() ||
      v["backlash"].size() != v["dof"].size()) {
    r.fail("alignment",
           "expected {\"applied\": true|false, \"delay_s\": seconds, \"dof\": "
           "[names], \"backlash\": [one per DOF], ...}");
  }
  TraceAlignment a;
  a.applied = v["applied"].get<bool>();
  a.delay_s = r.number(v["delay_s"], "alignment.delay_s");
  if (v.contains("cycle_s")) {
    a.cycle_s = r.number(v["cycle_s"], "alignment.cycle_s");
  }
  a.delay_cycles = a.cycle_s > 0.0 ? a.delay_s / a.cycle_s : 0.0;
  a.backlash.resize(static_cast<Eigen::Index>(v["dof"].size()));
  for (std::size_t j = 0; j < v["dof"].size(); ++j) {
    const json& name = v["dof"][j];
    const auto dof = name.is_string() ? dof_from_name(name.get<std::string>()) : std::nullopt;
    if (!dof) {
      r.fail("alignment.dof", "unknown DOF " + name.dump());
    }
    const double b = r.number(v["backlash"][j], "alignment.backlash");
    if (b < 0.0) {
      r.fail("alignment.backlash", "a backlash cannot be negative, found " + format_number(b));
    }
    a.backlash[static_cast<Eigen::Index>(j)] = b;
    a.dofs.push_back(*dof);
  }
  if (v.contains("reason") && v["reason"].is_string()) {
    a.reason = v["reason"].get<std::string>();
  }
  return a;
}

}  // namespace

SolveOptions solve_options_of(const Model& model) {
  SolveOptions o;
  o.min_r2 = model.min_r2;
  o.rank_tolerance = model.rank_tolerance;
  o.align = model.align;
  if (model.align) {
    o.alignment = model.alignment;
  }
  return o;
}

std::string format_model(const Solution& s, const ModelProvenance& p) {
  json doc;
  doc["format"] = kModelFormat;
  doc["dof"] = dof_names(s.dofs);
  doc["signals"] = s.signals;
  doc["nominal_r"] = to_array(s.nominal_r);
  doc["nominal_s"] = to_array(s.nominal_s);
  json rows = json::array();
  for (Eigen::Index i = 0; i < s.jacobian.rows(); ++i) {
    rows.push_back(to_array(s.jacobian.row(i).transpose()));
  }
  doc["jacobian"] = rows;
  doc["r2"] = to_array(s.r2);
  doc["r2_total"] = s.r2_total;
  doc["singular_values"] = to_array(s.singular_values);
  doc["condition_number"] =
      std::isfinite(s.condition_number) ? json(s.condition_number) : json(nullptr);
  doc["rank"] = s.rank;
  doc["samples_used"] = s.samples_used;
  doc["samples_excluded"] = s.samples_excluded;
  doc["source_trace"] = p.source_trace;
  doc["source_trace_fnv1a64"] = p.trace_digest;
  doc["created"] = p.created;
  doc["options"] = {{"min_r2", p.options.min_r2},
                    {"rank_tolerance", p.options.rank_tolerance},
                    {"align", p.options.align},
                    {"linear_range_only", p.options.linear_range_only}};
  if (s.alignment) {
    doc["alignment"] = alignment_json(*s.alignment);
  }
  if (p.response) {
    doc["response"] = {{"delay_cycles", p.response->delay_cycles},
                       {"lag_s", p.response->lag_s},
                       {"cycle_s", p.response->cycle_s},
                       {"rms_error", p.response->rms_error}};
  }
  json poor = json::array();
  for (const DofFigures& d : s.dof_figures) {
    if (d.poorly_observable) {
      poor.push_back({{"dof", std::string(dof_name(d.dof))},
                      {"r2", std::isfinite(d.r2) ? json(d.r2) : json(nullptr)},
                      {"reason", d.reason}});
    }
  }
  doc["poorly_observable"] = poor;
  json figures = json::array();
  for (const SignalFigures& f : s.signal_figures) {
    json sens;
    for (std::size_t j = 0; j < s.dofs.size(); ++j) {
      sens[std::string(dof_name(s.dofs[j]))] = f.sensitivity[static_cast<Eigen::Index>(j)];
    }
    figures.push_back({{"name", f.name},
                       {"range", f.range},
                       {"noise_rms", f.noise_rms},
                       {"fit_residual_rms", f.fit_residual_rms},
                       {"sensitivity", sens},
                       {"invalid_samples", f.invalid_samples}});
  }
  doc["signal_figures"] = figures;
  if (!s.linear_ranges.empty()) {
    doc["signal_linear_ranges"] = detail::linear_ranges_json(signal_linear_ranges(s.linear_ranges));
  }
  doc["warnings"] = s.warnings;
  return doc.dump(2) + "\n";
}

void write_model(const std::filesystem::path& path, const Solution& solution,
                 const ModelProvenance& provenance) {
  write_file_atomically(path, format_model(solution, provenance));
}

Model parse_model(std::string_view text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // Turn the byte offset into line and column.
    std::size_t line = 1;
    std::size_t column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw FileError(source, line, column, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) {
    throw FileError(source, 0, 0, "expected a JSON object");
  }
  const ModelReader r(doc, source);
  const json& format = r.get("format");
  if (format != kModelFormat) {
    r.fail("format", std::string("expected \"") + kModelFormat + "\", found " + format.dump());
  }
  Model model;
  for (const std::string& name : r.strings("dof")) {
    const auto d = dof_from_name(name);
    if (!d) {
      r.fail("dof", "unknown DOF '" + name + "'");
    }
    model.dofs.push_back(*d);
  }
  model.signals = r.strings("signals");
  for (const std::string& name : model.signals) {
    if (!is_valid_signal_name(name)) {
      r.fail("signals", "invalid signal name '" + name + "'");
    }
  }
  const std::size_t m = model.dofs.size();
  const std::size_t n = model.signals.size();
  model.nominal_r = r.vector("nominal_r", m);
  model.nominal_s = r.vector("nominal_s", n);
  const json& rows = r.get("jacobian");
  if (!rows.is_array() || rows.size() != n) {
    r.fail("jacobian", "expected " + std::to_string(n) + " rows (one per signal)");
  }
  model.jacobian.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < n; ++i) {
    if (!rows[i].is_array() || rows[i].size() != m) {
      r.fail("jacobian", "row " + std::to_string(i + 1) + ": expected " + std::to_string(m) +
                             " numbers (one per DOF)");
    }
    for (std::size_t j = 0; j < m; ++j) {
      model.jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          r.number(rows[i][j], "jacobian");
    }
  }
  model.r2 = r.vector("r2", m);
  model.r2_total = r.number(r.get("r2_total"), "r2_total");
  r.get("singular_values");
  model.samples_used = r.count("samples_used");
  model.samples_excluded = r.count("samples_excluded");
  const json& src = r.get("source_trace");
  if (!src.is_string()) {
    r.fail("source_trace", "expected the trace's path as a string");
  }
  model.source_trace = src.get<std::string>();
  r.get("created");
  if (doc.contains("source_trace_fnv1a64") && doc["source_trace_fnv1a64"].is_string()) {
    model.trace_digest = doc["source_trace_fnv1a64"].get<std::string>();
  }
  if (doc.contains("options") && doc["options"].is_object()) {
    const json& o = doc["options"];
    if (o.contains("min_r2")) {
      model.min_r2 = r.number(o["min_r2"], "options.min_r2");
    }
    if (o.contains("rank_tolerance")) {
      model.rank_tolerance = r.number(o["rank_tolerance"], "options.rank_tolerance");
    }
    if (o.contains("align")) {
      if (!o["align"].is_boolean()) {
        r.fail("options.align", "expected true or false, found " + o["align"].dump());
      }
      model.align = o["align"].get<bool>();
    }
  }
  if (doc.contains("alignment")) {
    model.alignment = parse_alignment(doc["alignment"], r);
  }
  if (doc.contains("response")) {
    const json& resp = doc["response"];
    if (!resp.is_object() || !resp.contains("delay_cycles") || !resp.contains("lag_s") ||
        !resp["delay_cycles"].is_number_integer() || resp["delay_cycles"].get<int>() < 0 ||
        resp["delay_cycles"].get<int>() > 63) {
      r.fail("response", "expected {\"delay_cycles\": 0..63, \"lag_s\": seconds, ...}");
    }
    RobotResponse rr;
    rr.delay_cycles = resp["delay_cycles"].get<int>();
    rr.lag_s = r.number(resp["lag_s"], "response.lag_s");
    if (!(rr.lag_s >= 0.0) || rr.lag_s > 10.0) {
      r.fail("response", "lag_s must be between 0 and 10 s");
    }
    rr.cycle_s = resp.contains("cycle_s") ? r.number(resp["cycle_s"], "response.cycle_s") : 0.0;
    rr.rms_error =
        resp.contains("rms_error") ? r.number(resp["rms_error"], "response.rms_error") : 0.0;
    model.response = rr;
  }
  if (doc.contains("signal_linear_ranges")) {
    model.signal_linear_ranges =
        detail::parse_linear_ranges(doc["signal_linear_ranges"], model.signals, source);
  }
  return model;
}

Model read_model(const std::filesystem::path& path) {
  return parse_model(read_text(path), path.string());
}

std::string file_digest(const std::filesystem::path& path) {
  const std::string bytes = read_text(path);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  std::ostringstream hex;
  hex << std::hex;
  hex.width(16);
  hex.fill('0');
  hex << h;
  return hex.str();
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

}  // namespace mpos
