#include <cmath>

#include "mpos/rsi/sensor_reply.hpp"
#include "mpos/text/buffer_writer.hpp"

namespace mpos::rsi {

namespace {

using text::BufferWriter;
using text::TrailingZeros;

// Corrections in 0.1 µm / 0.0001 deg: finer than any robot resolves.
constexpr int kCorrectionDecimals = 4;
constexpr int kTagDecimals = 6;

void put_tag_value(BufferWriter& out, double value) {
  const bool integral = std::trunc(value) == value;
  out.put_fixed(value, integral ? 0 : kTagDecimals,
                integral ? TrailingZeros::keep : TrailingZeros::trim);
}

bool all_finite(const SensorReply& reply, std::size_t tag_count) {
  for (const double v : reply.correction) {
    if (!std::isfinite(v)) {
      return false;
    }
  }
  for (std::size_t t = 0; t < tag_count; ++t) {
    if (!std::isfinite(reply.tag_values[t])) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::size_t format_sensor_reply(const SensorReply& reply, const ReplyLayout& layout, char* buffer,
                                std::size_t capacity) noexcept {
  const TagSet& tags = layout.output_tags();
  if (buffer == nullptr || !all_finite(reply, tags.size())) {
    return 0;
  }
  BufferWriter out(buffer, capacity);
  out.put("<Sen Type=\"");
  out.put(layout.sensor_type());
  out.put("\"><");
  out.put(element_name(layout.correction()));
  const auto names = attribute_names(layout.correction());
  for (std::size_t i = 0; i < names.size(); ++i) {
    out.put(" ");
    out.put(names[i]);
    out.put("=\"");
    out.put_fixed(reply.correction[i], kCorrectionDecimals);
    out.put("\"");
  }
  out.put("/>");
  for (std::size_t e = 0; e < layout.element_count(); ++e) {
    const auto members = layout.element_tags(e);
    const Tag& first = tags[members.front()];
    out.put("<");
    out.put(first.element());
    if (first.is_text()) {
      out.put(">");
      put_tag_value(out, reply.tag_values[members.front()]);
      out.put("</");
      out.put(first.element());
      out.put(">");
      continue;
    }
    for (const std::uint8_t t : members) {
      out.put(" ");
      out.put(tags[t].attribute());
      out.put("=\"");
      put_tag_value(out, reply.tag_values[t]);
      out.put("\"");
    }
    out.put("/>");
  }
  out.put("<IPOC>");
  out.put_integer(reply.ipoc);
  out.put("</IPOC></Sen>");
  return out.size();
}

}  // namespace mpos::rsi
