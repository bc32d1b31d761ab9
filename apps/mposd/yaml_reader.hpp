#pragma once
// Strict reading of a YAML configuration: every map names the keys it allows, so an unknown key
// (often a typo) is an error instead of a silently ignored setting; every error names the file,
// the line and column, and the key's full path.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/training/file_error.hpp"

namespace mpos::config {

class MapReader {
 public:
  // Throws FileError if `node` is not a map or holds a key outside `allowed`.
  MapReader(const YAML::Node& node, const std::string& file, std::string path,
            std::initializer_list<const char*> allowed);

  bool has(const char* key) const;
  YAML::Node child(const char* key) const;  // a null node when absent
  std::string path_of(const char* key) const;

  // "file:line:column" of a node, for messages that point at a second place.
  std::string where(const YAML::Node& at) const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const;
  [[noreturn]] void fail_key(const char* key, const std::string& what) const;
  // Fails on the first of `keys` present (keys another kind of entry uses), saying `why`.
  void refuse(std::initializer_list<const char*> keys, const std::string& why) const;

  // Reads a scalar into `out` if present; keeps the default otherwise. Throws FileError on a
  // wrong type, or when `check` says the value is out of its range.
  void optional(const char* key, bool& out) const;
  void optional(const char* key, int& out, int min, int max) const;
  void optional(const char* key, double& out, double min, double max) const;
  void optional(const char* key, std::string& out) const;
  void required(const char* key, std::string& out) const;

  // One of `choices`, returned as its index.
  std::size_t choice(const char* key, std::initializer_list<const char*> choices,
                     std::size_t fallback) const;

  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  const std::string& file_;
  std::string path_;
};

// The largest configuration file read; anything bigger is not a configuration (and a device
// such as /dev/zero given by mistake must not be read without end).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{16} << 20;

// Loads a YAML file. Throws FileError with line and column for syntax errors, and also for what
// YAML allows but a configuration must not hold: a key given twice in one map (YAML keeps one
// of them silently; the error names both places), a key that is not a plain name (a list, a
// map, an alias or nothing), or more than one document. A directory, an unreadable file or one
// larger than kMaxConfigBytes is a FileError for the file as a whole.
YAML::Node load_yaml(const std::string& file);

// A value as it is quoted in an error message: in single quotes, cut after 60 characters (a
// 5 MB value must not make a 5 MB message).
std::string shown(std::string_view value);

// "path[k]": element k of the list at `path`, for error messages.
std::string element(const std::string& path, std::size_t k);

// A YAML list under `key` of at least one scalar; fails naming the key or the element.
YAML::Node scalar_list(const MapReader& r, const char* key);

// A list of finite numbers under `key` (`what` says what one is, for the message, e.g. "mm").
std::vector<double> number_list(const MapReader& r, const char* key, const char* what);

}  // namespace mpos::config
