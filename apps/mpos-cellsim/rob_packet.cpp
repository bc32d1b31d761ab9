#include "rob_packet.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

namespace mpos::cellsim {

namespace {

rsi::TagSet make_tags(std::span<const std::string> sensor_tags, const std::string& request_tag) {
  std::vector<std::string> all(sensor_tags.begin(), sensor_tags.end());
  if (!request_tag.empty()) {
    all.push_back(request_tag);
  }
  return rsi::TagSet(std::span<const std::string>(all));
}

// Appends to a fixed buffer; once something does not fit, everything after is refused too.
class Out {
 public:
  Out(char* buffer, std::size_t capacity) : buf_(buffer), cap_(capacity) {}

  void text(std::string_view s) noexcept {
    if (!ok_ || cap_ - len_ < s.size()) {
      ok_ = false;
      return;
    }
    for (const char c : s) {
      buf_[len_++] = c;
    }
  }

  void fixed4(double v) noexcept {
    // −0.0000 would parse fine, but a controller writes 0.0000.
    if (std::abs(v) < 0.00005) {
      v = 0.0;
    }
    number([v](char* first, char* last) {
      return std::to_chars(first, last, v, std::chars_format::fixed, 4);
    });
  }

  void integer(std::int64_t v) noexcept {
    number([v](char* first, char* last) { return std::to_chars(first, last, v); });
  }

  void unsigned_integer(std::uint64_t v) noexcept {
    number([v](char* first, char* last) { return std::to_chars(first, last, v); });
  }

  std::size_t length() const noexcept { return ok_ ? len_ : 0; }

 private:
  template <typename F>
  void number(F&& write) noexcept {
    if (!ok_) {
      return;
    }
    const std::to_chars_result r = write(buf_ + len_, buf_ + cap_);
    if (r.ec != std::errc{}) {
      ok_ = false;
      return;
    }
    len_ = static_cast<std::size_t>(r.ptr - buf_);
  }

  char* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  bool ok_ = true;
};

void pose_element(Out& out, std::string_view name, const PoseVector& p) noexcept {
  static constexpr std::string_view kAttr[6] = {" X=\"",   "\" Y=\"", "\" Z=\"",
                                                "\" A=\"", "\" B=\"", "\" C=\""};
  out.text("<");
  out.text(name);
  for (Eigen::Index d = 0; d < 6; ++d) {
    out.text(kAttr[d]);
    out.fixed4(p[d]);
  }
  out.text("\"/>");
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
  const auto value = [&](Out& out, std::size_t tag) {
    if (tag >= sensor_tags_) {
      out.integer(v.request);
    } else if (std::isfinite(v.sensors[tag])) {
      out.fixed4(v.sensors[tag]);
    } else {
      out.text("nan");
    }
  };

  Out out(buffer, capacity);
  out.text("<Rob Type=\"KUKA\">");
  pose_element(out, "RIst", v.rist);
  pose_element(out, "RSol", v.rsol);
  out.text("<Delay D=\"");
  out.integer(v.delay);
  out.text("\"/>");
  for (const std::vector<std::size_t>& element : elements_) {
    const rsi::Tag& first = tags_[element.front()];
    if (first.is_text()) {
      if (!written(element.front())) {
        continue;
      }
      out.text("<");
      out.text(first.element());
      out.text(">");
      value(out, element.front());
      out.text("</");
      out.text(first.element());
      out.text(">");
      continue;
    }
    bool open = false;
    for (const std::size_t tag : element) {
      if (!written(tag)) {
        continue;
      }
      if (!open) {
        out.text("<");
        out.text(first.element());
        open = true;
      }
      out.text(" ");
      out.text(tags_[tag].attribute());
      out.text("=\"");
      value(out, tag);
      out.text("\"");
    }
    if (open) {
      out.text("/>");
    }
  }
  out.text("<IPOC>");
  out.unsigned_integer(v.ipoc);
  out.text("</IPOC></Rob>\n");
  return out.length();
}

}  // namespace mpos::cellsim
