#include <array>

#include "mpos/rsi/robot_packet.hpp"
#include "packet_extractor.hpp"

namespace mpos::rsi {

namespace {
constexpr std::array<std::string_view, 6> kAxisNames{"A1", "A2", "A3", "A4", "A5", "A6"};
constexpr std::array<std::string_view, 1> kDelayNames{"D"};
}  // namespace

ParseResult parse_robot_packet(std::string_view datagram, const TagSet& input_tags,
                               RobotPacket& out) noexcept {
  out = RobotPacket{};
  if (datagram.size() > kMaxPacketBytes) {
    return ParseResult::oversized;
  }
  const std::array<detail::FieldGroup, 5> groups{{
      {"RIst", kDofNames, out.rist, {}, &out.has_rist, &out.rist_invalid},
      {"RSol", kDofNames, out.rsol, {}, &out.has_rsol, &out.rsol_invalid},
      {"AIPos", kAxisNames, out.aipos, {}, &out.has_aipos, &out.aipos_invalid},
      {"ASPos", kAxisNames, out.aspos, {}, &out.has_aspos, &out.aspos_invalid},
      {"Delay", kDelayNames, {}, {&out.delay, 1}, &out.has_delay, &out.delay_invalid},
  }};
  detail::PacketFields fields{groups, out.tag_values, &out.tag_present, &out.ipoc, &out.type};
  fields.values_invalidate_only = true;
  fields.tag_invalid = &out.tag_invalid;
  fields.value_problem = &out.value_problem;
  std::size_t children = 0;
  const ParseResult result = detail::extract_packet(datagram, "Rob", input_tags, fields, children);
  if (result != ParseResult::ok) {
    out = RobotPacket{};  // no half-filled packet for a caller that forgets to check
    return result;
  }
  out.ipoc_only = children == 1;  // ok means IPOC is there, so it is the only child
  return result;
}

}  // namespace mpos::rsi
