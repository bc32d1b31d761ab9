#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <type_traits>

#include <Eigen/Core>

#include "mpos/hal/signal_frame.hpp"
#include "mpos/rt/triple_buffer.hpp"

namespace mpos::rt {
namespace {

#ifdef MPOS_RT_TSAN
constexpr std::uint64_t kPublications = 20'000;
#else
constexpr std::uint64_t kPublications = 200'000;
#endif

// 4 KB of fields, far more than one cache line: a torn read would show fields from two
// publications.
struct Model {
  std::array<std::uint64_t, 512> fields;
};

Model model(std::uint64_t seq) {
  Model m{};
  m.fields.fill(seq);
  return m;
}

bool untorn(const Model& m) {
  for (std::uint64_t f : m.fields) {
    if (f != m.fields[0]) {
      return false;
    }
  }
  return true;
}

// Shaped like the model the compute stage runs on: Eigen fixed-size members, not trivially
// copyable, but copied without the heap, so the slot takes it.
struct EigenModel {
  std::uint64_t id = 0;
  SignalVector s0 = SignalVector::Zero();
  Eigen::Matrix<double, 64, 6> jacobian = Eigen::Matrix<double, 64, 6>::Zero();
};

TEST(TripleBuffer, CarriesAModelMadeOfEigenFixedSizeMatrices) {
  static_assert(!std::is_trivially_copyable_v<EigenModel>);
  TripleBuffer<EigenModel> slot;
  EigenModel m;
  m.id = 3;
  m.jacobian(63, 5) = 2.5;
  m.s0.setConstant(1.0);
  slot.publish(m);
  const EigenModel& got = slot.latest();
  EXPECT_EQ(got.id, 3U);
  EXPECT_EQ(got.jacobian(63, 5), 2.5);
  EXPECT_EQ(got.s0, m.s0);
}

TEST(TripleBuffer, StartsWithTheInitialValueAtVersionZero) {
  TripleBuffer<Model> slot(model(7));
  EXPECT_EQ(slot.latest().fields[0], 7U);
  EXPECT_FALSE(slot.updated());
  EXPECT_EQ(slot.version(), 0U);
}

TEST(TripleBuffer, TheReaderPicksUpAPublicationOnce) {
  TripleBuffer<Model> slot;
  EXPECT_EQ(slot.publish(model(1)), 1U);
  EXPECT_EQ(slot.latest().fields[0], 1U);
  EXPECT_TRUE(slot.updated());
  EXPECT_EQ(slot.version(), 1U);
  // Nothing new: the same value, not flagged again.
  EXPECT_EQ(slot.latest().fields[0], 1U);
  EXPECT_FALSE(slot.updated());
  EXPECT_EQ(slot.version(), 1U);
}

TEST(TripleBuffer, TheReaderGetsOnlyTheNewestOfSeveralPublications) {
  TripleBuffer<Model> slot;
  for (std::uint64_t i = 1; i <= 5; ++i) {
    slot.publish(model(i * 10));
  }
  EXPECT_EQ(slot.published(), 5U);
  EXPECT_EQ(slot.latest().fields[0], 50U);
  EXPECT_EQ(slot.version(), 5U);
  EXPECT_TRUE(slot.updated());
  // Interleaved publications and reads, so every buffer takes every role.
  for (std::uint64_t i = 6; i < 100; ++i) {
    slot.publish(model(i * 10));
    if (i % 3 == 0) {
      slot.publish(model(i * 10 + 1));
    }
    const Model& m = slot.latest();
    EXPECT_TRUE(slot.updated());
    EXPECT_EQ(m.fields[0], i % 3 == 0 ? i * 10 + 1 : i * 10);
    EXPECT_EQ(slot.version(), slot.published());
  }
}

TEST(TripleBuffer, AReadValueStaysPutWhileTheWriterPublishes) {
  TripleBuffer<Model> slot;
  slot.publish(model(1));
  const Model& held = slot.latest();
  for (std::uint64_t i = 2; i < 10; ++i) {
    slot.publish(model(i));
  }
  EXPECT_EQ(held.fields[0], 1U);
  EXPECT_TRUE(untorn(held));
}

// A writer thread publishes models whose every field is its sequence number; the reader checks
// that each value it gets is whole, matches its version and never goes back in time.
TEST(TripleBuffer, AConcurrentReaderNeverSeesATornOrOlderModel) {
  TripleBuffer<Model> slot(model(0));
  std::atomic<bool> writer_done{false};
  std::thread writer([&] {
    for (std::uint64_t seq = 1; seq <= kPublications; ++seq) {
      slot.publish(model(seq));
    }
    writer_done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t mismatched = 0;
  std::uint64_t updates = 0;
  for (;;) {
    const bool finished = writer_done.load(std::memory_order_acquire);
    const Model& m = slot.latest();
    if (!untorn(m)) {
      ++torn;
    }
    if (m.fields[0] < last) {
      ++backwards;
    }
    if (m.fields[0] != slot.version()) {
      ++mismatched;
    }
    if (slot.updated()) {
      ++updates;
    }
    last = m.fields[0];
    if (finished && last == kPublications) {
      break;
    }
  }
  writer.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_EQ(mismatched, 0U);
  EXPECT_EQ(last, kPublications);  // the final publication always arrives
  EXPECT_GE(updates, 1U);
  EXPECT_LE(updates, kPublications);
}

}  // namespace
}  // namespace mpos::rt
