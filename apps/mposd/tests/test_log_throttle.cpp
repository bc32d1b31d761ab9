#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "log_throttle.hpp"

namespace mpos::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Issue 9: every malformed datagram was logged, 15 000 lines in 26 s.
TEST(LogThrottle, AFloodIsTheFirstLineAndACountASecond) {
  std::vector<std::string> lines;
  LogThrottle t([&lines](const std::string& l) { lines.push_back(l); });
  std::int64_t now = 0;
  for (int i = 0; i < 13'000; ++i, now += 2 * kMs) {  // 26 s of one every 2 ms
    t.event(LogThrottle::kMalformed, now, "malformed robot datagram: truncated",
            "malformed robot datagrams");
    t.flush(now);
  }
  t.flush(now, true);
  EXPECT_LE(lines.size(), 2U * 27U);
  ASSERT_GE(lines.size(), 2U);
  EXPECT_EQ(lines[0], "malformed robot datagram: truncated");
  EXPECT_EQ(lines[1], "499 more malformed robot datagrams in the last second");
}

TEST(LogThrottle, KindsAreCountedApartAndALoneEventIsLoggedWhole) {
  std::vector<std::string> lines;
  LogThrottle t([&lines](const std::string& l) { lines.push_back(l); });
  t.event(LogThrottle::kMalformed, 0, "a", "malformed");
  t.event(LogThrottle::kBadValue, 1, "b", "bad values");
  t.event(LogThrottle::kBadValue, 2, "c", "bad values");
  t.flush(500 * kMs);
  EXPECT_EQ(lines, (std::vector<std::string>{"a", "b"}));
  t.flush(2000 * kMs);
  EXPECT_EQ(lines, (std::vector<std::string>{"a", "b", "1 more bad values in the last second"}));
  t.event(LogThrottle::kMalformed, 3000 * kMs, "d", "malformed");
  EXPECT_EQ(lines.back(), "d");  // a new second: the next one is whole again
}

}  // namespace
}  // namespace mpos::daemon
