#include "same_file.hpp"

#include <sys/stat.h>

#include <system_error>

namespace mpos::cli {

namespace {

namespace fs = std::filesystem;

// The path made absolute and normalized, symlinks resolved where it exists; empty on error.
fs::path normalized(const fs::path& p) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(p, ec);
  if (ec) {
    return {};
  }
  fs::path resolved = fs::weakly_canonical(absolute, ec);
  if (ec) {
    return absolute.lexically_normal();
  }
  return resolved;
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
      sa.st_ino == sb.st_ino) {
    return true;
  }
  const fs::path na = normalized(a);
  return !na.empty() && na == normalized(b);
}

}  // namespace mpos::cli
