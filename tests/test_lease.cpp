// The test leases (tests/support/test_lease.hpp): what one test holds, no other gets.

#include "test_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

using mpos::test::Lease;

// Whether another open file description can lock `name` now.
bool lockable(const std::string& name) {
  const std::string path = mpos::test::detail::lease_dir() + "/" + name;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  const bool ok = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (fd >= 0) {
    ::close(fd);
  }
  return ok;
}

TEST(TestLease, APortBlockIsHeldUntilTheLeaseEnds) {
  std::string name;
  {
    const Lease ports = mpos::test::lease_ports(4);
    EXPECT_GE(ports.value(), 30000);
    EXPECT_LE(ports.value() + 4, 32700);
    EXPECT_EQ((ports.value() - 30000) % 16, 0);
    name = "ports-" + std::to_string(ports.value());
    EXPECT_FALSE(lockable(name));
    EXPECT_TRUE(mpos::test::detail::udp_free(ports.value()));
  }
  EXPECT_TRUE(lockable(name));
}

TEST(TestLease, HeldLeasesAreNeverHandedOutTwice) {
  std::vector<Lease> ports;
  std::vector<Lease> domains;
  for (int i = 0; i < 8; ++i) {
    ports.push_back(mpos::test::lease_ports(16));
    domains.push_back(mpos::test::lease_domain());
  }
  for (std::size_t i = 0; i < ports.size(); ++i) {
    EXPECT_GE(domains[i].value(), 1);
    EXPECT_LE(domains[i].value(), 49);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(ports[i].value(), ports[j].value());
      EXPECT_NE(domains[i].value(), domains[j].value());
    }
  }
}

TEST(TestLease, RejectsABlockLargerThanSixteen) {
  EXPECT_THROW(mpos::test::lease_ports(17), std::invalid_argument);
  EXPECT_THROW(mpos::test::lease_ports(0), std::invalid_argument);
}

}  // namespace
