// How every vkvol command ends: one "vkvol: error:" line on stderr and a documented exit status.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flags.h"
#include "vkvol/result.h"

namespace vkvol::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // a runtime failure: a bad file, a full disk, a device error
inline constexpr int kExitUsage = 2;     // the command line is wrong
inline constexpr int kExitNoDevice = 3;  // no Vulkan driver or no usable device

// Prints the error as one line (control characters escaped) and returns its exit status:
// `exit_code`, or kExitNoDevice for ErrorCode::NoDevice (with how to get a driver, or render on
// the CPU).
int fail(const Error& error, int exit_code = kExitFailure);
int fail(const std::string& message, int exit_code);

// Parses a command's words into its flag table. Returns the exit status where the run ends here
// (a usage error printed, or --help printed on stdout); otherwise the operands are in `operands`.
std::optional<int> parse_or_exit(const Command& command, std::span<const std::string> args,
                                 std::vector<std::string>& operands);

// "vkvol: warning: ..." on stderr, each distinct message once per run.
void warn(const std::string& message);

}  // namespace vkvol::cli
