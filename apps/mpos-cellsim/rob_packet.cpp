#include "rob_packet.hpp"

#include <cmath>
#include <string_view>

#include "mpos/text/buffer_writer.hpp"

namespace mpos::cellsim {

namespace {

rsi::TagSet make_tags(std::span<const std::string> sensor_tags, const std::string& request_tag) {
  std::vector<std::string> all(sensor_tags.begin(), sensor_tags.end());
  if (!request_tag.empty()) {
    all.push_back(request_tag);
  }
  return rsi::TagSet(std::span<const std::string>(all));
}

using text::BufferWriter;

// Poses and sensor values as the controller writes them (Precision = 4); a value that rounds to
// zero has no sign (0.0000, not -0.0000), as a controller writes it.
constexpr int kDecimals = 4;

void pose_element(BufferWriter& out, std::string_view name, const PoseVector& p) noexcept {
  static constexpr std::string_view kAttr[6] = {" X=\"",   "\" Y=\"", "\" Z=\"",
                                                "\" A=\"", "\" B=\"", "\" C=\""};
  out.put("<");
  out.put(name);
  for (Eigen::Index d = 0; d < 6; ++d) {
    out.put(kAttr[d]);
    out.put_fixed(p[d], kDecimals);
  }
  out.put("\"/>");
}

}  // namespace

RobPacketWriter::RobPacketWriter(std::span<const std::string> sensor_tags,
                                 const std::string& request_tag)
    : tags_(make_tags(sensor_tags, request_tag)),
      sensor_tags_(sensor_tags.size()),
      has_request_(!request_tag.empty()) {
  for (std::size_t i = 0; i < tags_.size(); ++i) {
    bool placed = false;
    for (std::vector<std::size_t>& element : elements_) {
      if (tags_[element.front()].element() == tags_[i].element()) {
        element.push_back(i);
        placed = true;
        break;
      }
    }
    if (!placed) {
      elements_.push_back({i});
    }
  }
}

std::size_t RobPacketWriter::format(const RobValues& v, char* buffer,
                                    std::size_t capacity) const noexcept {
  const bool with_sensors = !v.sensors.empty();
  if (with_sensors && v.sensors.size() != sensor_tags_) {
    return 0;
  }
  // A tag is written when it is the request tag or a sensor tag with a finite value.
  const auto written = [&](std::size_t tag) {
    if (tag >= sensor_tags_) {
      return true;
    }
    return with_sensors && (v.nan_as_text || std::isfinite(v.sensors[tag]));
  };
  const auto value = [&](BufferWriter& out, std::size_t tag) {
    if (tag >= sensor_tags_) {
      out.put_integer(v.request);
    } else if (std::isfinite(v.sensors[tag])) {
      out.put_fixed(v.sensors[tag], kDecimals);
    } else {
      out.put("nan");
    }
  };

  BufferWriter out(buffer, capacity);
  out.put("<Rob Type=\"KUKA\">");
  pose_element(out, "RIst", v.rist);
  pose_element(out, "RSol", v.rsol);
  out.put("<Delay D=\"");
  out.put_integer(v.delay);
  out.put("\"/>");
  for (const std::vector<std::size_t>& element : elements_) {
    const rsi::Tag& first = tags_[element.front()];
    if (first.is_text()) {
      if (!written(element.front())) {
        continue;
      }
      out.put("<");
      out.put(first.element());
      out.put(">");
      value(out, element.front());
      out.put("</");
      out.put(first.element());
      out.put(">");
      continue;
    }
    bool open = false;
    for (const std::size_t tag : element) {
      if (!written(tag)) {
        continue;
      }
      if (!open) {
        out.put("<");
        out.put(first.element());
        open = true;
      }
      out.put(" ");
      out.put(tags_[tag].attribute());
      out.put("=\"");
      value(out, tag);
      out.put("\"");
    }
    if (open) {
      out.put("/>");
    }
  }
  out.put("<IPOC>");
  out.put_integer(v.ipoc);
  out.put("</IPOC></Rob>\n");
  return out.size();
}

}  // namespace mpos::cellsim
