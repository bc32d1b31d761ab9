#include "yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "mpos/training/number_text.hpp"

namespace mpos::config {

namespace {

std::size_t one_based(int position) {
  return position >= 0 ? static_cast<std::size_t>(position) + 1 : 0;
}

FileError error_at(const std::string& file, const YAML::Mark& mark, const std::string& what) {
  return FileError(file, one_based(mark.line), one_based(mark.column), what);
}

std::string where(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(one_based(mark.line)) + ":" +
         std::to_string(one_based(mark.column));
}

std::string list(std::initializer_list<const char*> items) {
  std::string out;
  for (const char* item : items) {
    out += (out.empty() ? "" : ", ") + std::string(item);
  }
  return out;
}

// The whole file as text: a directory, an unreadable file or one too large to be a
// configuration is an error for the file as a whole.
std::string read_text(const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec) {
    throw FileError(file, 0, 0, "cannot open the configuration file: " + ec.message());
  }
  if (std::filesystem::is_directory(status)) {
    throw FileError(file, 0, 0, "is a directory, not a configuration file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw FileError(file, 0, 0,
                    std::string("cannot open the configuration file: ") + std::strerror(errno));
  }
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigBytes) {
      throw FileError(file, 0, 0,
                      "larger than " + std::to_string(kMaxConfigBytes >> 20) +
                          " MiB: not a configuration file");
    }
  }
  if (in.bad()) {
    throw FileError(file, 0, 0, "cannot read the configuration file");
  }
  return text;
}

// Walks the parser's events (aliases are not expanded, so this is linear in the file) and
// rejects what YAML accepts but a configuration must not hold: a key given twice in one map
// (yaml-cpp keeps the first and nobody ever sees the second), a key that is not a plain
// scalar, and more than one document. Keys are compared as text, as MapReader looks them up.
class StructureCheck final : public YAML::EventHandler {
 public:
  explicit StructureCheck(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      throw error_at(file_, mark, "a second YAML document: the configuration is a single document");
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    node(mark, Kind::kNull, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    node(mark, Kind::kAlias, nullptr);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& value) override {
    node(mark, Kind::kScalar, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {
    std::string path = node(mark, Kind::kSequence, nullptr);
    frames_.push_back(Frame{false, std::move(path), true, 0, {}, {}});
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                  YAML::EmitterStyle::value /*style*/) override {
    std::string path = node(mark, Kind::kMap, nullptr);
    frames_.push_back(Frame{true, std::move(path), true, 0, {}, {}});
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  enum class Kind { kNull, kAlias, kScalar, kSequence, kMap };

  struct Frame {
    bool map;
    std::string path;   // of this map or sequence, as MapReader names it ("" for the root)
    bool want_key;      // map: the next node is a key (else the value of `key`)
    std::size_t index;  // sequence: the index of the next item
    std::string key;    // map: the key whose value comes next
    std::unordered_map<std::string, YAML::Mark> keys;  // map: the keys seen, where
  };

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  // Every node passes here when it starts; returns its path.
  std::string node(const YAML::Mark& mark, Kind kind, const std::string* scalar) {
    if (frames_.empty()) {
      return "";
    }
    Frame& f = frames_.back();
    if (!f.map) {
      return f.path + "[" + std::to_string(f.index++) + "]";
    }
    if (!f.want_key) {
      f.want_key = true;
      return join(f.path, f.key);
    }
    const std::string in = f.path.empty() ? std::string("the file") : "'" + f.path + "'";
    switch (kind) {
      case Kind::kScalar:
        break;
      case Kind::kNull:
        throw error_at(file_, mark, "an empty key in " + in + " (keys are plain names)");
      case Kind::kAlias:
        throw error_at(file_, mark, "an alias as a key in " + in + " (keys are plain names)");
      case Kind::kSequence:
      case Kind::kMap:
        throw error_at(file_, mark,
                       "a complex key (a " + std::string(kind == Kind::kMap ? "map" : "list") +
                           " used as a key) in " + in + " (keys are plain names)");
    }
    const auto [it, inserted] = f.keys.emplace(*scalar, mark);
    if (!inserted) {
      throw error_at(file_, mark,
                     "duplicate key '" + join(f.path, *scalar) + "' (first at " +
                         where(file_, it->second) + "): each key may appear once");
    }
    f.key = *scalar;
    f.want_key = false;
    return "";
  }

  const std::string& file_;
  std::vector<Frame> frames_;
  int documents_ = 0;
};

}  // namespace

std::string shown(std::string_view value) {
  constexpr std::size_t kShown = 60;
  if (value.size() <= kShown) {
    return "'" + std::string(value) + "'";
  }
  std::size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(value[cut]) & 0xC0U) == 0x80U) {
    --cut;  // not inside a UTF-8 sequence
  }
  return "'" + std::string(value.substr(0, cut)) + "…' (" + std::to_string(value.size()) +
         " bytes)";
}

YAML::Node load_yaml(const std::string& file) {
  const std::string text = read_text(file);
  try {
    std::istringstream events(text);
    YAML::Parser parser(events);
    StructureCheck check(file);
    while (parser.HandleNextDocument(check)) {
    }
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw error_at(file, e.mark, "not valid YAML: " + e.msg);
  }
}

MapReader::MapReader(const YAML::Node& node, const std::string& file, std::string path,
                     std::initializer_list<const char*> allowed)
    : node_(node), file_(file), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw error_at(file_, node_.Mark(),
                   (path_.empty() ? std::string("the file") : "'" + path_ + "'") +
                       " must be a map of keys (allowed: " + list(allowed) + ")");
  }
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {  // load_yaml rejects these; a node built otherwise may not
      throw error_at(file_, entry.first.Mark(), "a key that is not a plain name");
    }
    const std::string& key = entry.first.Scalar();
    bool known = false;
    for (const char* a : allowed) {
      known = known || key == a;
    }
    if (!known) {
      throw error_at(file_, entry.first.Mark(),
                     "unknown key " + shown(path_.empty() ? key : path_ + "." + key) +
                         " (allowed here: " + list(allowed) + ")");
    }
  }
}

bool MapReader::has(const char* key) const { return static_cast<bool>(node_[key]); }

YAML::Node MapReader::child(const char* key) const { return node_[key]; }

std::string MapReader::path_of(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

std::string MapReader::where(const YAML::Node& at) const { return config::where(file_, at.Mark()); }

void MapReader::fail(const YAML::Node& at, const std::string& what) const {
  throw error_at(file_, at.Mark(), what);
}

void MapReader::fail_key(const char* key, const std::string& what) const {
  const YAML::Node n = node_[key];
  throw error_at(file_, n ? n.Mark() : node_.Mark(), "'" + path_of(key) + "': " + what);
}

void MapReader::refuse(std::initializer_list<const char*> keys, const std::string& why) const {
  for (const char* key : keys) {
    if (has(key)) {
      fail_key(key, why);
    }
  }
}

void MapReader::optional(const char* key, bool& out) const {
  const YAML::Node n = node_[key];
  if (!n) {
    return;
  }
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, out)) {
    fail_key(key, "expected true or false");
  }
}

void MapReader::optional(const char* key, int& out, int min, int max) const {
  const YAML::Node n = node_[key];
  if (!n) {
    return;
  }
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
    fail_key(key, "expected a whole number, found " + (n.IsScalar() ? shown(n.Scalar()) : "'?'"));
  }
  if (v < min || v > max) {
    fail_key(key, std::to_string(v) + " is outside [" + std::to_string(min) + ", " +
                      std::to_string(max) + "]");
  }
  out = v;
}

void MapReader::optional(const char* key, double& out, double min, double max) const {
  const YAML::Node n = node_[key];
  if (!n) {
    return;
  }
  const auto v = n.IsScalar() ? parse_number(n.Scalar()) : std::nullopt;
  if (!v || !std::isfinite(*v)) {
    fail_key(key, "expected a finite number, found " + (n.IsScalar() ? shown(n.Scalar()) : "'?'"));
  }
  if (*v < min || *v > max) {
    fail_key(key, format_significant(*v, 6) + " is outside [" + format_significant(min, 6) + ", " +
                      format_significant(max, 6) + "]");
  }
  out = *v;
}

void MapReader::optional(const char* key, std::string& out) const {
  const YAML::Node n = node_[key];
  if (!n) {
    return;
  }
  if (!n.IsScalar()) {
    fail_key(key, "expected a text value");
  }
  out = n.Scalar();
}

void MapReader::required(const char* key, std::string& out) const {
  if (!node_[key]) {
    fail_key(key, "missing (required)");
  }
  optional(key, out);
}

std::size_t MapReader::choice(const char* key, std::initializer_list<const char*> choices,
                              std::size_t fallback) const {
  const YAML::Node n = node_[key];
  if (!n) {
    return fallback;
  }
  if (n.IsScalar()) {
    std::size_t i = 0;
    for (const char* c : choices) {
      if (n.Scalar() == c) {
        return i;
      }
      ++i;
    }
  }
  fail_key(key, "expected one of " + list(choices) + ", found " +
                    (n.IsScalar() ? shown(n.Scalar()) : "'?'"));
}

std::string element(const std::string& path, std::size_t k) {
  return path + "[" + std::to_string(k) + "]";
}

YAML::Node scalar_list(const MapReader& r, const char* key) {
  const YAML::Node list = r.child(key);
  if (!list.IsSequence() || list.size() == 0) {
    r.fail_key(key, "expected a list, e.g. [s1, s4]");
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (!list[k].IsScalar()) {
      r.fail(list[k], "'" + element(r.path_of(key), k) + "': expected a single value");
    }
  }
  return list;
}

std::vector<double> number_list(const MapReader& r, const char* key, const char* what) {
  const YAML::Node list = scalar_list(r, key);
  std::vector<double> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string& text = list[k].Scalar();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v)) {
      r.fail(list[k], "'" + element(r.path_of(key), k) + "': expected a finite number (" + what +
                          "), found " + shown(text));
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace mpos::config
