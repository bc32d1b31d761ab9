#include "linear_range_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpos/training/file_error.hpp"

namespace mpos::detail {

namespace {

constexpr const char* kKey = "signal_linear_ranges";

nlohmann::json bound(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw FileError(source, 0, 0, std::string("key '") + kKey + "': " + what);
}

double parse_bound(const nlohmann::json& entry, const char* name, double unbounded,
                   const std::string& source) {
  if (!entry.contains(name) || entry[name].is_null()) {
    return unbounded;
  }
  const nlohmann::json& v = entry[name];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    fail(source, std::string("'") + name + "' must be a finite number or null, found " + v.dump());
  }
  return v.get<double>();
}

bool parse_flag(const nlohmann::json& entry, const char* name, const std::string& source) {
  if (!entry.contains(name)) {
    return false;
  }
  if (!entry[name].is_boolean()) {
    fail(source, std::string("'") + name + "' must be true or false, found " + entry[name].dump());
  }
  return entry[name].get<bool>();
}

}  // namespace

nlohmann::json linear_ranges_json(const std::vector<SignalLinearRange>& ranges) {
  nlohmann::json out = nlohmann::json::array();
  for (const SignalLinearRange& r : ranges) {
    out.push_back({{"signal", r.signal},
                   {"min", bound(r.min)},
                   {"max", bound(r.max)},
                   {"min_cut", r.min_cut},
                   {"max_cut", r.max_cut}});
  }
  return out;
}

std::vector<SignalLinearRange> parse_linear_ranges(const nlohmann::json& value,
                                                   const std::vector<std::string>& signals,
                                                   const std::string& source) {
  if (!value.is_array()) {
    fail(source, "expected an array of {\"signal\", \"min\", \"max\"}");
  }
  std::vector<SignalLinearRange> out;
  for (const nlohmann::json& entry : value) {
    if (!entry.is_object() || !entry.contains("signal") || !entry["signal"].is_string()) {
      fail(source,
           "expected {\"signal\": name, \"min\": value, \"max\": value}, found " + entry.dump());
    }
    SignalLinearRange r;
    r.signal = entry["signal"].get<std::string>();
    if (std::find(signals.begin(), signals.end(), r.signal) == signals.end()) {
      fail(source, "signal '" + r.signal + "' is not one of the model's signals");
    }
    if (std::any_of(out.begin(), out.end(),
                    [&](const SignalLinearRange& o) { return o.signal == r.signal; })) {
      fail(source, "signal '" + r.signal + "' is listed twice");
    }
    r.min = parse_bound(entry, "min", -std::numeric_limits<double>::infinity(), source);
    r.max = parse_bound(entry, "max", std::numeric_limits<double>::infinity(), source);
    if (r.min > r.max) {
      fail(source, "signal '" + r.signal + "': min is above max");
    }
    r.min_cut = parse_flag(entry, "min_cut", source);
    r.max_cut = parse_flag(entry, "max_cut", source);
    out.push_back(r);
  }
  return out;
}

}  // namespace mpos::detail
