#pragma once
// Loopback UDP ports and DDS domain ids for one test, chosen free at run time: the same leases,
// lock files and ranges as tests/support/test_lease.py (its header says why these ranges). A
// lease is an flock on a file in $MPOS_TEST_LEASE_DIR (default /tmp/mpos-test-leases), held
// while the Lease lives; the kernel drops it when the process ends, however it ends.

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mpos::test {

class Lease {
 public:
  Lease(int value, int fd) : value_(value), fd_(fd) {}
  Lease(Lease&& other) noexcept : value_(other.value_), fd_(std::exchange(other.fd_, -1)) {}
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Lease& operator=(Lease&&) = delete;
  ~Lease() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  // The first port of the block, or the domain id.
  int value() const { return value_; }

 private:
  int value_;
  int fd_;
};

namespace detail {

constexpr int kPortFirst = 30000;
constexpr int kPortEnd = 32700;
constexpr int kPortBlock = 16;
constexpr int kDomainFirst = 1;
constexpr int kDomainEnd = 50;

inline std::string lease_dir() {
  const char* env = std::getenv("MPOS_TEST_LEASE_DIR");
  std::string dir = env != nullptr ? env : "/tmp/mpos-test-leases";
  if (::mkdir(dir.c_str(), 01777) == 0) {
    ::chmod(dir.c_str(), 01777);  // past the umask: every user's tests share the directory
  }
  return dir;
}

// The locked descriptor, or -1 when another test holds `name`.
inline int try_lock(const std::string& name) {
  const std::string path = lease_dir() + "/" + name;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw std::runtime_error("test lease: cannot open " + path);
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline bool udp_free(int port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

inline std::vector<int> shuffled(int first, int end, int step) {
  std::vector<int> v;
  for (int x = first; x < end; x += step) {
    v.push_back(x);
  }
  std::shuffle(v.begin(), v.end(), std::mt19937(std::random_device{}()));
  return v;
}

}  // namespace detail

// `count` (1 to 16) consecutive UDP ports on 127.0.0.1, free now and leased to this test.
inline Lease lease_ports(int count) {
  using namespace detail;
  if (count < 1 || count > kPortBlock) {
    throw std::invalid_argument("a port lease is 1 to 16 ports");
  }
  for (const int first : shuffled(kPortFirst, kPortEnd - kPortBlock + 1, kPortBlock)) {
    const int fd = try_lock("ports-" + std::to_string(first));
    if (fd < 0) {
      continue;
    }
    bool free = true;
    for (int p = first; p < first + count && free; ++p) {
      free = udp_free(p);
    }
    if (free) {
      return {first, fd};
    }
    ::close(fd);
  }
  throw std::runtime_error("test lease: no block of free UDP ports in 30000-32699");
}

// A DDS domain id (1-49) that no other test on this machine holds.
inline Lease lease_domain() {
  using namespace detail;
  for (const int domain : shuffled(kDomainFirst, kDomainEnd, 1)) {
    const int fd = try_lock("dds-domain-" + std::to_string(domain));
    if (fd >= 0) {
      return {domain, fd};
    }
  }
  throw std::runtime_error("test lease: every DDS domain 1-49 is leased");
}

// The leased DDS domain this test process uses for `purpose` (a test's own name for one of
// its domains): the same id for every call with the same purpose, a different one per purpose.
inline std::uint32_t domain_for(int purpose) {
  static std::map<int, Lease> leases;
  auto it = leases.find(purpose);
  if (it == leases.end()) {
    it = leases.emplace(purpose, lease_domain()).first;
  }
  return static_cast<std::uint32_t>(it->second.value());
}

}  // namespace mpos::test
