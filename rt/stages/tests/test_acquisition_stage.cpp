#include <gtest/gtest.h>

#include <cmath>

#include "mpos/rt/acquisition_stage.hpp"

namespace mpos::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A source that delivers what the test sets, on channel 0 → frame slot 0.
class FakeSource final : public SignalSource {
 public:
  std::string_view kind() const noexcept override { return "fake"; }
  void poll(std::int64_t /*now_ns*/, SignalFrame& frame) noexcept override {
    if (pending_) {
      frame.values[0] = value_;
      frame.sample_ns[0] = at_;
      frame.state[0] = error_ ? SignalState::kSourceError : SignalState::kValid;
      pending_ = false;
    }
  }
  SourceCounters source_counters() const noexcept override { return {}; }
  void deliver(double v, std::int64_t at, bool error = false) {
    value_ = v;
    at_ = at;
    error_ = error;
    pending_ = true;
  }

 private:
  double value_ = 0.0;
  std::int64_t at_ = 0;
  bool error_ = false;
  bool pending_ = false;
};

class AcquisitionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::array<SignalLimits, kMaxSignals> limits{};
    limits[0].min = 0.0;
    limits[0].max = 100.0;
    limits[0].timeout_ns = 50 * kMs;
    limits[0].max_jump = 1.0;
    stage_.configure(1, limits);
    stage_.add_source(&source_);
  }
  SignalState at(std::int64_t now) { return stage_.step(now).state[0]; }

  FakeSource source_;
  AcquisitionStage stage_;
};

TEST_F(AcquisitionTest, NoDataUntilTheFirstSample) {
  EXPECT_EQ(at(0), SignalState::kNoData);
  source_.deliver(50.0, 1 * kMs);
  EXPECT_EQ(at(2 * kMs), SignalState::kValid);
  EXPECT_DOUBLE_EQ(stage_.step(3 * kMs).values[0], 50.0);
}

TEST_F(AcquisitionTest, AnOldValueTimesOutAndAFreshOneRecovers) {
  source_.deliver(50.0, 0);
  EXPECT_EQ(at(10 * kMs), SignalState::kValid);
  EXPECT_EQ(at(49 * kMs), SignalState::kValid);
  EXPECT_EQ(at(51 * kMs), SignalState::kTimeout);
  source_.deliver(50.2, 60 * kMs);
  EXPECT_EQ(at(61 * kMs), SignalState::kValid);
}

TEST_F(AcquisitionTest, NaNAndOutOfRangeAreInvalid) {
  source_.deliver(std::nan(""), 0);
  EXPECT_EQ(at(1 * kMs), SignalState::kNotFinite);
  source_.deliver(150.0, 2 * kMs);
  EXPECT_EQ(at(3 * kMs), SignalState::kOutOfRange);
  EXPECT_EQ(at(4 * kMs), SignalState::kOutOfRange);  // still the same bad sample
  source_.deliver(-1.0, 5 * kMs);
  EXPECT_EQ(at(6 * kMs), SignalState::kOutOfRange);
  EXPECT_EQ(stage_.invalid_count(SignalState::kOutOfRange), 2U);
}

TEST_F(AcquisitionTest, SourceErrorsPassThrough) {
  source_.deliver(50.0, 0, true);
  EXPECT_EQ(at(1 * kMs), SignalState::kSourceError);
}

TEST_F(AcquisitionTest, ASpikeIsImplausibleButANewLevelIsBelievedAfterItSettles) {
  source_.deliver(50.0, 0);
  EXPECT_EQ(at(1 * kMs), SignalState::kValid);
  source_.deliver(55.0, 2 * kMs);  // a spike
  EXPECT_EQ(at(3 * kMs), SignalState::kImplausible);
  source_.deliver(50.1, 4 * kMs);  // back: fine
  EXPECT_EQ(at(5 * kMs), SignalState::kValid);
  // A new part: the signal stays 5 mm further for three samples.
  source_.deliver(55.0, 6 * kMs);
  EXPECT_EQ(at(7 * kMs), SignalState::kImplausible);
  source_.deliver(55.1, 8 * kMs);
  EXPECT_EQ(at(9 * kMs), SignalState::kImplausible);
  source_.deliver(55.05, 10 * kMs);
  EXPECT_EQ(at(11 * kMs), SignalState::kValid);
  source_.deliver(55.2, 12 * kMs);
  EXPECT_EQ(at(13 * kMs), SignalState::kValid);
}

}  // namespace
}  // namespace mpos::rt
