#pragma once
// Device controls looked up by the name the driver gives them (what `v4l2-ctl -l` lists, e.g.
// "Exposure Time, Absolute", or vivid's "Test Pattern"), never by a numeric id: driver-private
// ids differ between drivers and kernel versions, names are what a setup sheet says. Non-RT:
// for set-up and the device tests.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mpos::v4l2 {

struct ControlInfo {
  std::uint32_t id = 0;
  std::uint32_t type = 0;  // V4L2_CTRL_TYPE_*
  std::int64_t minimum = 0;
  std::int64_t maximum = 0;
  std::string name;
};

// Walks the device's controls (VIDIOC_QUERYCTRL with V4L2_CTRL_FLAG_NEXT_CTRL) for `name`.
std::optional<ControlInfo> find_control(int fd, std::string_view name);

// The index of menu item `item` of a menu control (VIDIOC_QUERYMENU), if it has one.
std::optional<std::int64_t> find_menu_item(int fd, const ControlInfo& control,
                                           std::string_view item);

// Sets a control through VIDIOC_S_EXT_CTRLS (works for every control class). These throw
// CaptureError naming the control (and `device`) when it is missing, the item or value is not
// one it takes, or the driver refuses.
void set_control(int fd, const std::string& device, std::string_view name, std::int64_t value);
void set_menu_control(int fd, const std::string& device, std::string_view name,
                      std::string_view item);
// A button control (a one-shot action, such as vivid's "Disconnect").
void press_button(int fd, const std::string& device, std::string_view name);

}  // namespace mpos::v4l2
