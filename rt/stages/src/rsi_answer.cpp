#include "mpos/rt/rsi_answer.hpp"

namespace mpos::rt {

namespace {

bool moving(LoopState s) {
  return s == LoopState::kPositioning || s == LoopState::kTracking || s == LoopState::kTraining;
}

void bump(std::atomic<std::uint64_t>& counter) { counter.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

RsiAnswerer::RsiAnswerer(const RsiParams& params) noexcept
    : p_(params),
      sequence_(params.robot_port, static_cast<std::uint64_t>(params.silence_cycles),
                params.cycle_ns),
      books_(params.relative, params.holdon),
      period_(params.cycle_ns),
      governor_(params.limits) {}

LinkFault RsiAnswerer::fault() const noexcept {
  switch (books_.problem()) {
    case BooksProblem::kNone:
      break;
    case BooksProblem::kNoDelay:
      return LinkFault::kNoDelay;
    case BooksProblem::kDelayUnreadable:
      return LinkFault::kDelayUnreadable;
    case BooksProblem::kDelayInconsistent:
      return LinkFault::kDelayInconsistent;
  }
  return period_.mismatch() ? LinkFault::kCycleMismatch : LinkFault::kNone;
}

void RsiAnswerer::open_session(const RobotInput& in) noexcept {
  ++session_id_;
  books_.reset();
  books_.settle(0, in);  // takes its Delay.D as the session's start
  period_.reset();
  period_.add(in.arrival_ns, 1);
  connected_ = true;
  silent_ = false;
  last_session_ns_ = in.arrival_ns;
}

PacketOutcome RsiAnswerer::on_packet(const RobotInput& in, LinkCounters& counters) noexcept {
  PacketOutcome out;
  bump(counters.packets);
  if (in.tag_invalid != 0 || in.pose_invalid || in.delay_invalid) {
    bump(counters.bad_values);
  }
  // How many packets can have been lost before this one, by the robot's own count: Delay.D
  // rose by one for each (they were never answered), and by one more if the last answer was
  // not taken either. After a silence only a packet that agrees continues the session; any
  // other (a stray, the controller starting RSI again) can only make a new one, through a run.
  const std::int64_t rise = books_.delay_rise(in);
  const bool known = rise != RsiSession::kAnyMissing;
  const std::int64_t max_missing = !known ? RsiSession::kAnyMissing : rise < 0 ? -1 : rise;
  const std::int64_t min_missing = !silent_ ? 0 : !known ? RsiSession::kAnyMissing : rise - 1;
  const PacketVerdict v =
      sequence_.judge(in.ipoc, in.source_port, in.arrival_ns, min_missing, max_missing);
  out.order = v.order;
  out.answer = v.order != PacketOrder::kForeign;
  switch (v.order) {
    case PacketOrder::kForeign:
      bump(counters.foreign);
      return out;
    case PacketOrder::kOpening:
      bump(counters.opening);
      return out;
    case PacketOrder::kRestart:
      if (session_id_ != 0) {
        bump(counters.restarts);
      }
      [[fallthrough]];
    case PacketOrder::kOpened:
      open_session(in);
      out.drives_loop = true;
      out.new_session = true;
      break;
    case PacketOrder::kNext:
      if (silent_) {
        bump(counters.resumed);
        out.resumed = true;
        silent_ = false;
        connected_ = true;
        sequence_.set_silent(false);
      }
      books_.settle(v.missing, in);
      period_.add(in.arrival_ns, v.missing + 1);
      counters.lost.fetch_add(v.missing, std::memory_order_relaxed);
      last_session_ns_ = in.arrival_ns;
      out.drives_loop = true;
      break;
    case PacketOrder::kDuplicate:
      bump(counters.duplicates);
      out.repeat = true;
      return out;
    case PacketOrder::kStale:
      if (v.seen_before) {
        bump(counters.duplicates);
      } else {
        bump(counters.stale);
        // Its gap was counted as a loss when the newer packet came; it was late, not lost.
        if (counters.lost.load(std::memory_order_relaxed) > 0) {
          counters.lost.fetch_sub(1, std::memory_order_relaxed);
        }
      }
      return out;
    case PacketOrder::kOutOfSequence:
      bump(counters.out_of_sequence);
      return out;
  }
  counters.period_ns.store(period_.period_ns(), std::memory_order_relaxed);
  counters.delay.store(books_.delay(), std::memory_order_relaxed);
  return out;
}

void RsiAnswerer::answer(const RobotInput& in, const PacketOutcome& outcome,
                         const CorrectionCommand& latest, RobotOutput& out) noexcept {
  out.ipoc = in.ipoc;
  if (outcome.drives_loop) {
    const Digits& held = books_.applied();
    // The robot moves only on a command of this session that asks for motion, and only while
    // what it holds is known and its period is the configured one; otherwise it holds.
    const bool may_move = latest.session == session_id_ && moving(latest.state) &&
                          fault() == LinkFault::kNone && period_.ready();
    const Digits next =
        may_move ? governor_.next(held, latest.offset, period_.pacing_ns(), in.arrival_ns) : held;
    const Digits rkorr = p_.relative ? Digits(next - held) : next;
    books_.sent(rkorr);
    out.correction = governor_.to_units(rkorr);
  } else if (p_.relative) {
    out.correction.setZero();  // no new correction
  } else {
    // Stale: what the robot is expected to hold. Opening or out of sequence: if it is the
    // controller starting again, it holds nothing.
    out.correction = outcome.order == PacketOrder::kStale ? governor_.to_units(books_.expected())
                                                          : PoseVector::Zero();
  }

  const auto set = [&out](int index, double value) {
    if (index >= 0) {
      out.outputs[static_cast<std::size_t>(index)] = value;
    }
  };
  const auto tag = static_cast<std::size_t>(p_.request_input);
  const bool unseen_request = p_.request_input >= 0 && ((in.tag_mask >> tag) & 1U) != 0 &&
                              in.tags[tag] >= 0.5 && !latest.request_flag;
  set(p_.status_output, static_cast<double>(latest.state));
  set(p_.done_output, latest.state == LoopState::kDone && !unseen_request ? 1.0 : 0.0);
  set(p_.fault_output, latest.state == LoopState::kFault && !unseen_request ? 1.0 : 0.0);
}

bool RsiAnswerer::check_silence(std::int64_t now_ns, LinkCounters& counters) noexcept {
  if (!connected_ ||
      now_ns - last_session_ns_ < static_cast<std::int64_t>(p_.silence_cycles) * p_.cycle_ns) {
    return false;
  }
  connected_ = false;
  silent_ = true;
  sequence_.set_silent(true);
  bump(counters.silences);
  return true;
}

}  // namespace mpos::rt
