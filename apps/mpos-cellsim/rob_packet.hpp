#pragma once
// The <Rob> packet the simulated controller sends every cycle, shaped like the KRC4 capture in
// docs/rsi-protocol.md: no whitespace between elements, a trailing '\n' after </Rob>.
//   <Rob Type="KUKA"><RIst X=… C=…/><RSol X=… C=…/><Delay D="n"/><AK A1=… A4=…/><In i1="1"/>
//   <IPOC>n</IPOC></Rob>
// The user tags (the sensor tags, then the request tag) are written as the controller's Ethernet
// config maps them: `Group.attr` tags of one group as attributes of one element, in the order of
// the group's first tag; `Name` tags as <Name>v</Name>. Poses and sensor values have 4 decimals
// (Precision = 4), the request flag is an integer.
//
// A NaN sensor value is sent by leaving its tag out (and the element, when all of its
// attributes are left out): a real controller's analog input cannot be NaN, so an absent tag
// is the nearest thing the wire can carry. With nan_as_text it is written as "nan" instead, as
// a DOUBLE signal computed in the robot's RSI context from a broken input would be.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/rsi/tag_set.hpp"

namespace mpos::cellsim {

struct RobValues {
  std::uint64_t ipoc = 0;
  PoseVector rist = PoseVector::Zero();  // actual pose: program + correction
  PoseVector rsol = PoseVector::Zero();  // setpoint: never includes the RSI correction
  std::int64_t delay = 0;                // Delay.D: late answers in this session
  std::span<const double> sensors;       // one per sensor tag; empty: no sensor tags sent
  int request = 0;                       // the request tag's value (when configured)
  bool nan_as_text = false;              // a NaN sensor value is written "nan", not left out
};

class RobPacketWriter {
 public:
  // `request_tag` may be empty (not sent). Throws std::invalid_argument for a bad or repeated
  // tag (rsi::TagSet's rules), naming it.
  RobPacketWriter(std::span<const std::string> sensor_tags, const std::string& request_tag);

  // Writes the packet into buffer[0, capacity); returns its length, or 0 when it does not fit
  // or `v.sensors` is neither empty nor one value per sensor tag. No heap, no locale.
  std::size_t format(const RobValues& v, char* buffer, std::size_t capacity) const noexcept;

  // The sensor tags followed by the request tag (what mposd's input_tags would list).
  const rsi::TagSet& tags() const noexcept { return tags_; }
  std::size_t sensor_tag_count() const noexcept { return sensor_tags_; }
  bool has_request() const noexcept { return has_request_; }

 private:
  rsi::TagSet tags_;
  std::size_t sensor_tags_ = 0;
  bool has_request_ = false;
  // Tag indices by element, elements in order of their first tag.
  std::vector<std::vector<std::size_t>> elements_;
};

}  // namespace mpos::cellsim
