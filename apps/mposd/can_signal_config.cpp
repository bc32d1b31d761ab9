#include "can_signal_config.hpp"

#include <charconv>

namespace mpos::config {

namespace {

// A CAN id or byte: decimal, or hexadecimal with 0x (as CAN ids are always written).
std::uint64_t read_number(const MapReader& r, const YAML::Node& n, const char* key,
                          std::uint64_t max) {
  if (!n.IsScalar()) {
    r.fail_key(key, "expected a number such as 0x181");
  }
  std::string_view text = n.Scalar();
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    text.remove_prefix(2);
    base = 16;
  }
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    r.fail_key(key, shown(n.Scalar()) + " is not a number (decimal, or hexadecimal as 0x181)");
  }
  if (value > max) {
    r.fail_key(key, shown(n.Scalar()) + " is above " + std::to_string(max));
  }
  return value;
}

// "01 a0 ff" or "01a0ff": at most 8 bytes (64 for CAN FD).
std::size_t read_bytes(const MapReader& r, const char* key, std::size_t max,
                       std::array<std::uint8_t, socketcan::kMaxCanPayload>& out) {
  std::string text;
  r.optional(key, text);
  std::string digits;
  for (char c : text) {
    if (c != ' ') {
      digits += c;
    }
  }
  if (digits.size() % 2 != 0 || digits.size() / 2 > max) {
    r.fail_key(key, shown(text) + ": expected up to " + std::to_string(max) +
                        " bytes in hexadecimal, such as \"01 00\"");
  }
  for (std::size_t i = 0; i < digits.size() / 2; ++i) {
    unsigned byte = 0;
    const char* first = digits.data() + 2 * i;
    const auto [end, ec] = std::from_chars(first, first + 2, byte, 16);
    if (ec != std::errc{} || end != first + 2) {
      r.fail_key(key, shown(text) + " is not hexadecimal bytes");
    }
    out[i] = static_cast<std::uint8_t>(byte);
  }
  return digits.size() / 2;
}

}  // namespace

void read_scaling(const MapReader& r, double& scale, double& offset, std::string& unit) {
  constexpr double kHuge = 1e12;
  r.optional("scale", scale, -kHuge, kHuge);
  if (scale == 0.0) {
    r.fail_key("scale", "must not be 0");
  }
  r.optional("offset", offset, -kHuge, kHuge);
  r.optional("unit", unit);
}

void read_can_signal(const MapReader& r, CanSignalConfig& out) {
  r.required("interface", out.interface);
  if (!r.has("id")) {
    r.fail_key("id", "missing (required for source: can): the CAN id of the frame, e.g. 0x181");
  }
  r.optional("extended", out.layout.id.extended);
  out.layout.id.value = static_cast<std::uint32_t>(
      read_number(r, r.child("id"), "id", out.layout.id.extended ? 0x1FFFFFFF : 0x7FF));
  r.optional("fd", out.fd);
  int byte = 0;
  int bytes = 2;
  r.optional("byte", byte, 0, out.fd ? 63 : 7);
  r.optional("bytes", bytes, 1, 8);
  if (byte + bytes > (out.fd ? 64 : 8)) {
    r.fail_key("bytes", "bytes " + std::to_string(byte) + ".." + std::to_string(byte + bytes - 1) +
                            " do not fit a " + (out.fd ? "64" : "8") + "-byte frame" +
                            (out.fd ? "" : " (fd: true for CAN FD)"));
  }
  out.layout.byte_offset = static_cast<std::uint8_t>(byte);
  out.layout.length = static_cast<std::uint8_t>(bytes);
  out.layout.order = r.choice("byte_order", {"little", "big"}, 0) == 0
                         ? socketcan::ByteOrder::kLittle
                         : socketcan::ByteOrder::kBig;
  r.optional("signed", out.layout.is_signed);
  read_scaling(r, out.layout.scale, out.layout.offset, out.unit);
  if (!r.has("request")) {
    return;
  }
  const MapReader q(r.child("request"), r.file(), r.path_of("request"),
                    {"id", "extended", "data", "period_ms"});
  out.has_request = true;
  q.optional("extended", out.request.id.extended);
  if (!q.has("id")) {
    q.fail_key("id", "missing: the CAN id the request frame is sent with");
  }
  out.request.id.value = static_cast<std::uint32_t>(
      read_number(q, q.child("id"), "id", out.request.id.extended ? 0x1FFFFFFF : 0x7FF));
  out.request.fd = out.fd;
  out.request.length =
      static_cast<std::uint8_t>(read_bytes(q, "data", out.fd ? 64 : 8, out.request.data));
  if (!q.has("period_ms")) {
    q.fail_key("period_ms", "missing: how often the request is sent, ms");
  }
  q.optional("period_ms", out.request_period_ms, 0.5, 60000.0);
}

}  // namespace mpos::config
