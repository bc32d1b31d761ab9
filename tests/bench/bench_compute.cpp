// The compute stage per cycle at its largest: n = 64 signals, m = 6 DOFs.
// Jᵀ·Δs alone (the fixed-size product), the controller alone, and a whole ComputeStage::step
// (Δs over the model's signals, validity, Jᵀ·Δs, controller, limits, stop criterion).

#include <benchmark/benchmark.h>

#include <random>

#include "mpos/rt/compute_stage.hpp"

namespace {

mpos::rt::ActiveModel full_model() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> unit(0.0, 1.0);
  mpos::rt::ActiveModel m;
  m.version = 1;
  m.signals = 64;
  m.dofs = 6;
  for (std::size_t i = 0; i < 64; ++i) {
    m.frame_index[i] = static_cast<std::uint8_t>(i);
    m.s0[static_cast<Eigen::Index>(i)] = 50.0 + unit(rng);
  }
  for (std::size_t j = 0; j < 6; ++j) {
    m.dof[j] = static_cast<mpos::Dof>(j);
  }
  for (Eigen::Index i = 0; i < m.jacobian.size(); ++i) {
    m.jacobian.data()[i] = 0.01 * unit(rng);
  }
  m.params.kp = 1e-6;  // keep the offset small over millions of iterations
  m.params.gain = 1e-6;
  m.params.max_offset_mm = 1e9;
  m.params.max_offset_deg = 1e9;
  return m;
}

mpos::SignalFrame frame_near(const mpos::rt::ActiveModel& m) {
  mpos::SignalFrame f;
  f.sequence = 1;
  f.count = 64;
  f.values = m.s0.array() + 0.01;
  return f;
}

void BM_JacobianTransposeTimesDeltaS(benchmark::State& state) {
  const mpos::rt::ActiveModel m = full_model();
  mpos::SignalVector ds = mpos::SignalVector::Constant(0.01);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ds.data());
    const Eigen::Matrix<double, 6, 1> dr = m.jacobian.transpose() * ds;
    benchmark::DoNotOptimize(dr.data());
  }
}
BENCHMARK(BM_JacobianTransposeTimesDeltaS);

void BM_Controller(benchmark::State& state) {
  const mpos::rt::LoopParams p;
  mpos::PoseVector dr;
  dr << 0.3, -0.2, 0.1, 0.01, 0.02, -0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dr.data());
    const mpos::PoseVector inc = mpos::rt::controller_increment(dr, p);
    benchmark::DoNotOptimize(inc.data());
  }
}
BENCHMARK(BM_Controller);

void BM_ComputeStageStep(benchmark::State& state) {
  const mpos::rt::ActiveModel m = full_model();
  mpos::SignalFrame f = frame_near(m);
  mpos::rt::ComputeStage stage;
  stage.request(mpos::rt::LoopRequest::kTrack);
  std::int64_t now = 0;
  for (auto _ : state) {
    f.timestamp_ns = now;
    const auto& cmd = stage.step(m, f, now);
    benchmark::DoNotOptimize(&cmd);
    now += 4'000'000;
  }
  if (stage.last().state != mpos::rt::LoopState::kTracking) {
    state.SkipWithError("the stage left tracking: the figure would not be the full path");
  }
}
BENCHMARK(BM_ComputeStageStep);

}  // namespace

BENCHMARK_MAIN();
