#include "robot_side.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "mpos/hal/clock.hpp"
#include "mpos/rsi/reply_layout.hpp"
#include "mpos/rsi/sensor_reply_parser.hpp"
#include "mpos/rsi/tag_set.hpp"

namespace mpos::robotsim {

namespace {

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::size_t format_rob(char* buf, std::size_t cap, std::uint64_t ipoc, const PoseVector& p,
                       std::uint64_t delay) {
  const int n = std::snprintf(
      buf, cap,
      "<Rob Type=\"KUKA\"><RIst X=\"%.4f\" Y=\"%.4f\" Z=\"%.4f\" A=\"%.4f\" B=\"%.4f\" C=\"%.4f\"/>"
      "<RSol X=\"%.4f\" Y=\"%.4f\" Z=\"%.4f\" A=\"%.4f\" B=\"%.4f\" C=\"%.4f\"/>"
      "<Delay D=\"%llu\"/><IPOC>%llu</IPOC></Rob>",
      p[0], p[1], p[2], p[3], p[4], p[5], p[0], p[1], p[2], p[3], p[4], p[5],
      static_cast<unsigned long long>(delay), static_cast<unsigned long long>(ipoc));
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace

RobotSideResult run_robot_side(const RobotSideConfig& config) {
  net::UdpSocket socket(net::make_endpoint("0.0.0.0", 0));
  // The kernel stamps each answer's arrival, so a hiccup of this process does not count as
  // mposd being late (and a late mposd shows, however quickly we read).
  const int on = 1;
  setsockopt(socket.fd(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  const rsi::ReplyLayout layout(config.expect_type,
                                rsi::TagSet(std::span<const std::string>(config.output_tags)));
  const std::int64_t cycle_ns = static_cast<std::int64_t>(config.cycle_ms) * 1'000'000;
  const std::uint64_t step =
      config.ipoc_step != 0 ? config.ipoc_step : static_cast<std::uint64_t>(config.cycle_ms);
  const auto cycles = static_cast<std::uint64_t>(config.seconds * 1000.0 / config.cycle_ms);

  RobotSideResult result;
  result.records.resize(cycles);
  std::vector<std::int64_t> sent_at(cycles, 0);  // CLOCK_REALTIME, like the kernel stamps
  PoseVector offset = PoseVector::Zero();
  std::array<char, 2048> tx{};
  std::array<char, 65536> rx{};

  // Takes every answer waiting (or arriving before `until`), matching it to its packet by IPOC.
  // Only the answer to `awaited`, the packet sent last, is applied, as a controller does: one
  // that comes after the next packet went out is late, and Delay.D counts it.
  std::uint64_t awaited = cycles;  // none yet
  PoseVector last_taken = PoseVector::Zero();
  std::uint64_t missed = 0;
  const auto collect = [&](std::int64_t until) {
    while (true) {
      const std::int64_t left = until - monotonic_ns();
      pollfd p{socket.fd(), POLLIN, 0};
      const timespec ts{static_cast<time_t>(std::max<std::int64_t>(left, 0) / 1'000'000'000),
                        static_cast<long>(std::max<std::int64_t>(left, 0) % 1'000'000'000)};
      if (ppoll(&p, 1, &ts, nullptr) <= 0) {
        return;
      }
      iovec iov{rx.data(), rx.size()};
      std::array<char, 256> control{};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control.data();
      msg.msg_controllen = control.size();
      const ssize_t n = recvmsg(socket.fd(), &msg, MSG_DONTWAIT);
      if (n <= 0) {
        continue;
      }
      std::int64_t arrived = realtime_ns();
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec stamp{};
          std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
          arrived = static_cast<std::int64_t>(stamp.tv_sec) * 1'000'000'000 + stamp.tv_nsec;
        }
      }
      rsi::ParsedSensorReply reply;
      if (rsi::parse_sensor_reply(std::string_view(rx.data(), static_cast<std::size_t>(n)), layout,
                                  reply) != rsi::ParseResult::ok) {
        ++result.malformed;
        continue;
      }
      const std::uint64_t index = (reply.ipoc - config.first_ipoc) / step;
      if (reply.ipoc < config.first_ipoc || (reply.ipoc - config.first_ipoc) % step != 0 ||
          index >= cycles || sent_at[index] == 0 || result.records[index].latency_ns >= 0) {
        ++result.bad_ipoc;
        continue;
      }
      if (reply.type.view() != config.expect_type) {
        ++result.bad_type;
      }
      AnswerRecord& rec = result.records[index];
      rec.latency_ns = arrived - sent_at[index];
      for (std::size_t d = 0; d < 6; ++d) {
        rec.correction[static_cast<Eigen::Index>(d)] =
            reply.has_correction ? reply.correction[d] : 0.0;
      }
      ++result.answers;
      if (index != awaited) {
        ++result.late;  // its cycle is over: not applied
        continue;
      }
      rec.taken = true;
      last_taken = rec.correction;
      offset = config.relative ? (offset + rec.correction).eval() : rec.correction;
      rec.offset = offset;
      if (rec.latency_ns > cycle_ns) {
        ++result.late;
      }
    }
  };

  std::int64_t next = monotonic_ns() + cycle_ns;
  for (std::uint64_t c = 0; c < cycles; ++c) {
    collect(next);  // the previous packet's answer is due before this packet goes out
    if (c > 0 && !result.records[c - 1].taken) {
      ++missed;
      // What the RKorr channel holds without a fresh value (docs/rsi-protocol.md §4).
      if (config.relative && config.holdon) {
        offset += last_taken;
      } else if (!config.relative && !config.holdon) {
        offset.setZero();
      }
    }
    awaited = c;
    const std::uint64_t ipoc = config.first_ipoc + c * step;
    const std::size_t n = format_rob(tx.data(), tx.size(), ipoc, config.nominal + offset, missed);
    result.records[c].ipoc = ipoc;
    result.records[c].offset = offset;
    sent_at[c] = realtime_ns();
    socket.send_to(tx.data(), n, config.mposd);
    ++result.packets;
    next += cycle_ns;
  }
  collect(monotonic_ns() + 2 * cycle_ns);
  awaited = cycles;
  for (const AnswerRecord& rec : result.records) {
    if (rec.latency_ns < 0) {
      ++result.late;  // never answered
    }
  }
  return result;
}

}  // namespace mpos::robotsim
