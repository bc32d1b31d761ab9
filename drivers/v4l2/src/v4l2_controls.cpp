#include "mpos/v4l2/v4l2_controls.hpp"

#include <linux/videodev2.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>

#include "mpos/v4l2/frame_source.hpp"

namespace mpos::v4l2 {

namespace {

std::string name_of(const char* text, std::size_t size) { return {text, strnlen(text, size)}; }

[[noreturn]] void refuse(const std::string& device, std::string_view name, const std::string& why,
                         int error) {
  std::string message = "camera " + device + ": control '" + std::string(name) + "': " + why;
  if (error != 0) {
    message += ": " + std::string(std::strerror(error));
  }
  throw CaptureError(message, error);
}

ControlInfo require(int fd, const std::string& device, std::string_view name) {
  std::optional<ControlInfo> c = find_control(fd, name);
  if (!c) {
    refuse(device, name, "the device has no such control", 0);
  }
  return *c;
}

void write_value(int fd, const std::string& device, const ControlInfo& c, std::int64_t value) {
  v4l2_ext_control ctrl{};
  ctrl.id = c.id;
  if (c.type == V4L2_CTRL_TYPE_INTEGER64) {
    ctrl.value64 = value;
  } else {
    ctrl.value = static_cast<std::int32_t>(value);
  }
  v4l2_ext_controls ctrls{};
  ctrls.which = V4L2_CTRL_WHICH_CUR_VAL;
  ctrls.count = 1;
  ctrls.controls = &ctrl;
  if (::ioctl(fd, VIDIOC_S_EXT_CTRLS, &ctrls) < 0) {
    refuse(device, c.name, "VIDIOC_S_EXT_CTRLS " + std::to_string(value), errno);
  }
}

}  // namespace

std::optional<ControlInfo> find_control(int fd, std::string_view name) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    const std::string found = name_of(reinterpret_cast<const char*>(q.name), sizeof q.name);
    if ((q.flags & V4L2_CTRL_FLAG_DISABLED) == 0 && found == name) {
      return ControlInfo{q.id, q.type, q.minimum, q.maximum, found};
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  return std::nullopt;
}

std::optional<std::int64_t> find_menu_item(int fd, const ControlInfo& control,
                                           std::string_view item) {
  for (std::int64_t i = control.minimum; i <= control.maximum; ++i) {
    v4l2_querymenu m{};
    m.id = control.id;
    m.index = static_cast<std::uint32_t>(i);
    if (::ioctl(fd, VIDIOC_QUERYMENU, &m) < 0) {
      continue;  // a skipped item
    }
    if (name_of(reinterpret_cast<const char*>(m.name), sizeof m.name) == item) {
      return i;
    }
  }
  return std::nullopt;
}

void set_control(int fd, const std::string& device, std::string_view name, std::int64_t value) {
  const ControlInfo c = require(fd, device, name);
  if (value < c.minimum || value > c.maximum) {
    refuse(device, name,
           std::to_string(value) + " is outside " + std::to_string(c.minimum) + ".." +
               std::to_string(c.maximum),
           0);
  }
  write_value(fd, device, c, value);
}

void set_menu_control(int fd, const std::string& device, std::string_view name,
                      std::string_view item) {
  const ControlInfo c = require(fd, device, name);
  const std::optional<std::int64_t> index = find_menu_item(fd, c, item);
  if (!index) {
    refuse(device, name, "has no menu item '" + std::string(item) + "'", 0);
  }
  write_value(fd, device, c, *index);
}

void press_button(int fd, const std::string& device, std::string_view name) {
  const ControlInfo c = require(fd, device, name);
  write_value(fd, device, c, 1);
}

}  // namespace mpos::v4l2
