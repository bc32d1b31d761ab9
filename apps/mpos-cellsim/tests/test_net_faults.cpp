#include <gtest/gtest.h>

#include <set>

#include "net_faults.hpp"

namespace mpos::cellsim {
namespace {

constexpr std::int64_t kCycle = 4'000'000;

Command net(CommandKind kind, int count, int delay_ms = 0, int depth = 0) {
  Command c;
  c.kind = kind;
  c.count = count;
  c.delay_ms = delay_ms;
  c.depth = depth;
  return c;
}

TEST(NetFaults, LosesDelaysAndDuplicatesExactlyAsManyAsAsked) {
  NetFaults n(1, kCycle);
  n.apply(net(CommandKind::kNetLose, 2), 0);
  EXPECT_TRUE(n.next_packet().lost);
  EXPECT_TRUE(n.next_packet().lost);
  EXPECT_FALSE(n.next_packet().lost);
  n.apply(net(CommandKind::kNetDuplicate, 1), 0);
  n.apply(net(CommandKind::kNetDelay, 1, 30), 0);
  const PacketFate f = n.next_packet();
  EXPECT_EQ(f.copies, 2);
  EXPECT_EQ(f.delay_ns, 30'000'000);
  const PacketFate g = n.next_packet();
  EXPECT_EQ(g.copies, 1);
  EXPECT_EQ(g.delay_ns, 0);
}

TEST(NetFaults, ReordersByUpToTheDepthBetweenPackets) {
  NetFaults n(7, kCycle);
  n.apply(net(CommandKind::kNetReorder, 200, 0, 3), 0);
  std::set<std::int64_t> delays;
  for (int i = 0; i < 200; ++i) {
    delays.insert(n.next_packet().delay_ns);
  }
  // 0, or k and a half cycles: it arrives between the k-th and the (k+1)-th packet after it.
  EXPECT_EQ(delays, (std::set<std::int64_t>{0, 6'000'000, 10'000'000, 14'000'000}));
  EXPECT_EQ(n.next_packet().delay_ns, 0);
}

TEST(NetFaults, AStrayIsSentOnceAndAFloodAtItsPace) {
  NetFaults n(1, kCycle);
  Command stray;
  stray.kind = CommandKind::kNetStray;
  stray.ipoc_offset = -4000;
  n.apply(stray, 0);
  Stray s;
  ASSERT_TRUE(n.take_stray(s));
  EXPECT_EQ(s.ipoc_offset, -4000);
  EXPECT_FALSE(s.same_port);
  EXPECT_FALSE(n.take_stray(s));
  Command flood = net(CommandKind::kNetFlood, 3, 2);
  flood.flood = FloodKind::kRob;
  n.apply(flood, 1'000'000'000);
  FloodKind kind = FloodKind::kGarbage;
  EXPECT_TRUE(n.take_flood(1'000'000'000, kind));
  EXPECT_EQ(kind, FloodKind::kRob);
  EXPECT_FALSE(n.take_flood(1'001'000'000, kind));  // not due yet
  EXPECT_TRUE(n.take_flood(1'002'000'000, kind));
  EXPECT_TRUE(n.take_flood(1'004'000'000, kind));
  EXPECT_FALSE(n.take_flood(2'000'000'000, kind));  // all three sent
}

}  // namespace
}  // namespace mpos::cellsim
