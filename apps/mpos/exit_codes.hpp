#pragma once
// Exit codes of the mpos commands, documented in `mpos --help` (from kExitCodes) and the README.

#include <array>
#include <string>

namespace mpos::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // an output could not be written, or an internal error
inline constexpr int kExitBadInput = 2;    // a malformed file, an unknown name, a bad option
inline constexpr int kExitNoSolution = 3;  // the data gives no usable solution

struct ExitCode {
  int code;
  const char* meaning;
};
// Every code above, as --help lists them.
inline constexpr std::array<ExitCode, 4> kExitCodes{{
    {kExitOk, "success"},
    {kExitFailure, "an output could not be written, or an internal error"},
    {kExitBadInput, "a malformed file, an unknown name, a bad option"},
    {kExitNoSolution, "the data gives no usable solution"},
}};

// The footer of `mpos --help`.
inline std::string exit_codes_help() {
  std::string text = "Exit codes:\n";
  for (const ExitCode& e : kExitCodes) {
    text += "  " + std::to_string(e.code) + "  " + e.meaning + "\n";
  }
  return text;
}

}  // namespace mpos::cli
