#pragma once
// Which J the compute stage ran on, as CorrectionCommand::model_variant, the Cycle topic, the
// status reply and the log carry it, and the one set of names they all show it by:
//   "full"           the model as trained
//   "without <name>" the drop model solved at training time without model signal <name>
//   "mask"           the model re-solved on demand without two or more lost signals
//   "none"           no variant for the current set of lost signals (yet): the robot holds

#include <cstdint>
#include <span>
#include <string>

namespace mpos {

inline constexpr std::uint8_t kFullModelVariant = 0;  // then 1 + i: without model signal i
inline constexpr std::uint8_t kNoModelVariant = 254;
inline constexpr std::uint8_t kMaskModelVariant = 255;

// `signals` are the model's signal names (row i of J); a signal beyond them shows as s<i>.
inline std::string model_variant_name(std::uint8_t variant, std::span<const std::string> signals) {
  if (variant == kFullModelVariant) {
    return "full";
  }
  if (variant == kMaskModelVariant) {
    return "mask";
  }
  if (variant == kNoModelVariant) {
    return "none";
  }
  const std::size_t i = variant - 1U;
  return "without " + (i < signals.size() ? signals[i] : "s" + std::to_string(i));
}

}  // namespace mpos
