#include "commands.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "mpos/text/number_text.hpp"

namespace mpos::cellsim {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

// mpos's one number parser (mpos/text/number_text.hpp): the whole word, an optional '+'.
double number(const std::string& word, const char* what) {
  double v = 0.0;
  if (text::parse_real(word, v) != text::NumberStatus::ok || !std::isfinite(v)) {
    fail(std::string(what) + ": '" + word + "' is not a number");
  }
  return v;
}

int count(const std::string& word, const char* what, int lo, int hi) {
  std::int64_t v = 0;
  if (text::parse_integer(word, v) != text::NumberStatus::ok || v < lo || v > hi) {
    fail(std::string(what) + ": '" + word + "' is not a whole number in " + std::to_string(lo) +
         ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

double timeout(const std::vector<std::string>& w, std::size_t at, double fallback,
               const char* what) {
  if (w.size() <= at) {
    return fallback;
  }
  if (w.size() > at + 1) {
    fail(std::string(what) + ": too many words");
  }
  const double t = number(w[at], what);
  if (t <= 0.0 || t > 86400.0) {
    fail(std::string(what) + ": the timeout must be within (0, 86400] s");
  }
  return t;
}

void expect_words(const std::vector<std::string>& w, std::size_t n, const char* usage) {
  if (w.size() != n) {
    fail(std::string("usage: ") + usage);
  }
}

}  // namespace

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() &&
           (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\n')) {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' &&
           line[i] != '\n') {
      ++i;
    }
    if (i > start) {
      words.emplace_back(line.substr(start, i - start));
    }
  }
  return words;
}

Command parse_command(std::string_view line, std::span<const std::string> sensor_names) {
  const std::vector<std::string> w = split_words(line);
  if (w.empty()) {
    fail("empty request (try: status)");
  }
  Command c;
  const std::string& verb = w[0];
  if (verb == "status") {
    expect_words(w, 1, "status");
    c.kind = CommandKind::kStatus;
  } else if (verb == "part") {
    expect_words(w, 7, "part DX DY DZ DA DB DC (mm, deg)");
    c.kind = CommandKind::kPart;
    for (std::size_t d = 0; d < 6; ++d) {
      const double v = number(w[d + 1], "part");
      const double limit = d < 3 ? 100.0 : 45.0;
      if (std::abs(v) > limit) {
        fail(std::string("part: ") +
             (d < 3 ? "a translation beyond ±100 mm" : "a rotation beyond ±45 deg") + " ('" +
             w[d + 1] + "')");
      }
      c.part[static_cast<Eigen::Index>(d)] = v;
    }
  } else if (verb == "conveyor") {
    if (w.size() != 2 && w.size() != 4) {
      fail("expected 'conveyor VX [VY VZ]' (mm/s)");
    }
    c.kind = CommandKind::kConveyor;
    for (std::size_t d = 1; d < w.size(); ++d) {
      const double v = number(w[d], "conveyor");
      if (std::abs(v) > 1000.0) {
        fail("conveyor: a speed beyond ±1000 mm/s ('" + w[d] + "')");
      }
      c.part[static_cast<Eigen::Index>(d - 1)] = v;
    }
  } else if (verb == "fault" || verb == "zero") {
    expect_words(w, 3, verb == "fault" ? "fault SENSOR dead|freeze|nan|ok" : "zero SENSOR MM");
    c.kind = verb == "fault" ? CommandKind::kFault : CommandKind::kZero;
    bool found = false;
    std::string have;
    for (std::size_t i = 0; i < sensor_names.size(); ++i) {
      have += (i == 0 ? "" : ", ") + sensor_names[i];
      if (sensor_names[i] == w[1]) {
        c.sensor = i;
        found = true;
      }
    }
    if (!found) {
      fail(verb + ": unknown sensor '" + w[1] + "' (have " + have + ")");
    }
    if (verb == "zero") {
      c.value = number(w[2], "zero");
      if (std::abs(c.value) > 100.0) {
        fail("zero: an offset beyond ±100 mm ('" + w[2] + "')");
      }
    } else if (w[2] == "dead") {
      c.fault = sim::SensorFault::kDead;
    } else if (w[2] == "freeze") {
      c.fault = sim::SensorFault::kFrozen;
    } else if (w[2] == "nan") {
      c.fault = sim::SensorFault::kNaN;
    } else if (w[2] == "ok") {
      c.fault = sim::SensorFault::kNone;
    } else {
      fail("fault: '" + w[2] + "' is not one of dead, freeze, nan, ok");
    }
  } else if (verb == "net") {
    if (w.size() >= 2 && w[1] == "lose") {
      expect_words(w, 3, "net lose N");
      c.kind = CommandKind::kNetLose;
      c.count = count(w[2], "net lose", 1, 1'000'000);
    } else if (w.size() >= 2 && w[1] == "delay") {
      expect_words(w, 4, "net delay MS N");
      c.kind = CommandKind::kNetDelay;
      c.delay_ms = count(w[2], "net delay", 1, 5000);
      c.count = count(w[3], "net delay", 1, 1'000'000);
    } else if (w.size() >= 2 && w[1] == "dup") {
      expect_words(w, 3, "net dup N");
      c.kind = CommandKind::kNetDuplicate;
      c.count = count(w[2], "net dup", 1, 1'000'000);
    } else if (w.size() >= 2 && w[1] == "reorder") {
      expect_words(w, 4, "net reorder N DEPTH");
      c.kind = CommandKind::kNetReorder;
      c.count = count(w[2], "net reorder", 1, 1'000'000);
      c.depth = count(w[3], "net reorder", 1, 50);
    } else if (w.size() >= 2 && w[1] == "stray") {
      if (w.size() != 3 && w.size() != 4) {
        fail("usage: net stray IPOC_OFFSET [same|other]");
      }
      c.kind = CommandKind::kNetStray;
      c.ipoc_offset = static_cast<std::int64_t>(number(w[2], "net stray"));
      if (static_cast<double>(c.ipoc_offset) != number(w[2], "net stray")) {
        fail("net stray: the IPOC offset must be a whole number");
      }
      if (w.size() == 4 && w[3] != "same" && w[3] != "other") {
        fail("net stray: '" + w[3] + "' is not same or other");
      }
      c.same_port = w.size() == 4 && w[3] == "same";
    } else if (w.size() >= 2 && w[1] == "flood") {
      expect_words(w, 5, "net flood garbage|rob|foreign EVERY_MS N");
      c.kind = CommandKind::kNetFlood;
      if (w[2] == "garbage") {
        c.flood = FloodKind::kGarbage;
      } else if (w[2] == "rob") {
        c.flood = FloodKind::kRob;
      } else if (w[2] == "foreign") {
        c.flood = FloodKind::kForeign;
      } else {
        fail("net flood: '" + w[2] + "' is not garbage, rob or foreign");
      }
      c.delay_ms = count(w[3], "net flood", 1, 1000);
      c.count = count(w[4], "net flood", 1, 1'000'000);
    } else {
      fail(
          "usage: net lose N | net delay MS N | net dup N | net reorder N DEPTH | net stray "
          "IPOC_OFFSET [same|other] | net flood garbage|rob|foreign EVERY_MS N");
    }
  } else if (verb == "can") {
    if (w.size() >= 2 && w[1] == "error") {
      expect_words(w, 3, "can error N");
      c.kind = CommandKind::kCanError;
      c.count = count(w[2], "can error", 1, 1'000'000);
    } else if (w.size() >= 2 && w[1] == "busoff") {
      expect_words(w, 3, "can busoff MS");
      c.kind = CommandKind::kCanBusOff;
      c.delay_ms = count(w[2], "can busoff", 1, 600'000);
    } else {
      fail("usage: can error N | can busoff MS");
    }
  } else if (verb == "home") {
    expect_words(w, 1, "home");
    c.kind = CommandKind::kHome;
  } else if (verb == "teach") {
    expect_words(w, 1, "teach");
    c.kind = CommandKind::kTeach;
  } else if (verb == "program") {
    if (w.size() < 2 || w[1] != "position") {
      fail("usage: program position [TIMEOUT_S]");
    }
    c.kind = CommandKind::kProgramPosition;
    c.timeout_s = timeout(w, 2, kDefaultProgramTimeoutS, "program position");
  } else if (verb == "wait") {
    c.kind = CommandKind::kWait;
    c.timeout_s = timeout(w, 1, kDefaultWaitTimeoutS, "wait");
  } else if (verb == "quit") {
    expect_words(w, 1, "quit");
    c.kind = CommandKind::kQuit;
  } else {
    fail("unknown request '" + verb +
         "' (status, part, conveyor, fault, zero, net lose, net delay, net dup, net reorder, net "
         "stray, net "
         "flood, "
         "can error, can busoff, home, teach, program position, wait, quit)");
  }
  return c;
}

}  // namespace mpos::cellsim
