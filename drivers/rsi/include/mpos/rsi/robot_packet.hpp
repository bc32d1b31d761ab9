#pragma once
// The packet the robot controller sends every sensor cycle (<Rob …>), and its parser.
//
// What parse_robot_packet accepts (a strict subset of XML 1.0, ASCII):
// - An optional XML declaration `<?xml …?>` at the very start, comments `<!-- -->` and
//   processing instructions anywhere outside tags, CDATA sections in content, and whitespace
//   (space, tab, CR, LF) between elements, in tags, after the root and around values.
// - Exactly one root element named `Rob`. Its `Type` or `TYPE` attribute is copied (the first
//   one, as written, cut to kMaxTypeLength) and never checked.
// - Children of the root read by mpos, in any order, each at most once:
//     RIst, RSol  attributes X Y Z A B C (mm, deg)     all six required when the element is sent
//     AIPos, ASPos attributes A1 … A6 (deg)             all six required when the element is sent
//     Delay       attribute D, a signed integer          required when the element is sent
//     IPOC        text, an unsigned 64-bit decimal        required
//     input tags  `Name` as text, `Group.attr` as attributes (see TagSet), read as doubles
//   Everything else (other elements, other attributes, deeper elements) is skipped but must
//   be well-formed: matching close tags, quoted attribute values without `<`, entity
//   references limited to &lt; &gt; &amp; &apos; &quot; and &#…;, no control characters,
//   names [A-Za-z_:][A-Za-z0-9_.:-]* (ASCII only), whitespace between attributes, no DOCTYPE,
//   nothing but whitespace, comments and processing instructions after the root.
// - Numbers mpos reads: mpos's one parser (mpos/text/number_text.hpp: std::from_chars,
//   locale-free) over the whole value after trimming whitespace; a leading '+' is also accepted.
//   Reals are decimal with an optional exponent (no hex); "nan", "inf" and values beyond double's
//   range give non_finite. Values are taken literally: a character reference or comment inside one
//   makes it not_numeric, and a text value must be a single run of text with no child elements.
// - At most kMaxPacketBytes bytes, kMaxDepth levels and kMaxAttributesPerElement attributes per
//   element.
// When several problems are present, a structural one (truncated, malformed, too_deep,
// duplicate_attribute, wrong_root) is reported before an IPOC one (not_numeric, non_finite,
// two IPOC elements), and missing_ipoc last.
// A packet whose framing and IPOC are good is ok whatever its other values: a tag or a group
// (RIst, RSol, AIPos, ASPos, Delay) whose value is not a number, not finite, incomplete or sent
// twice is only marked invalid (tag_invalid, *_invalid), and the first such problem is kept in
// value_problem. One sensor wired to the robot's I/O that reads NaN must not take the link down.
//
// The parse allocates nothing, throws nothing, uses no locale or stdio and is linear in the
// datagram length (with the attribute limits above as constant factors): it is called on the
// RT thread for every packet.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mpos/hal/dof.hpp"
#include "mpos/rsi/limits.hpp"
#include "mpos/rsi/parse_result.hpp"
#include "mpos/rsi/root_type.hpp"
#include "mpos/rsi/tag_set.hpp"

namespace mpos::rsi {

// X Y Z A B C, indexed by mpos::Dof.
using CartesianValues = std::array<double, kMaxDofs>;
// A1 … A6, index 0 is A1.
using AxisValues = std::array<double, 6>;

struct RobotPacket {
  std::uint64_t ipoc = 0;
  // The KRC2 / RSI <= 2.3 start-up packet: IPOC is the root's only child element. It carries no
  // pose; ROSI and KROSHU skip it and answer the next packet.
  bool ipoc_only = false;

  bool has_rist = false;   // actual Cartesian TCP pose: mpos's feedback
  bool has_rsol = false;   // Cartesian setpoint (never includes the RSI correction)
  bool has_aipos = false;  // actual axis angles: mpos's feedback
  bool has_aspos = false;  // axis setpoint
  bool has_delay = false;
  // Sent, but a value was not usable (the group is then not has_…).
  bool rist_invalid = false;
  bool rsol_invalid = false;
  bool aipos_invalid = false;
  bool aspos_invalid = false;
  bool delay_invalid = false;
  CartesianValues rist{};
  CartesianValues rsol{};
  AxisValues aipos{};
  AxisValues aspos{};
  std::int64_t delay = 0;  // Delay.D: late packets counted by the controller

  // Input tags, in TagSet order; bit i of tag_present says tag i was in the packet.
  std::array<double, kMaxTags> tag_values{};
  std::uint32_t tag_present = 0;
  std::uint32_t tag_invalid = 0;  // bit i: tag i was sent but its value was not usable
  ParseResult value_problem = ParseResult::ok;  // the first value that was not usable

  RootType type;

  bool has_tag(std::size_t index) const noexcept { return ((tag_present >> index) & 1U) != 0; }
};

static_assert(sizeof(std::uint32_t) * 8 >= kMaxTags, "tag_present needs a bit per tag");

// Parses one datagram. `out` is reset first; it holds usable values only when the result is ok.
ParseResult parse_robot_packet(std::string_view datagram, const TagSet& input_tags,
                               RobotPacket& out) noexcept;

}  // namespace mpos::rsi
