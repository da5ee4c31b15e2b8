#include "exit_status.h"

#include <algorithm>
#include <iostream>
#include <mutex>
#include <set>

namespace vkvol::cli {
namespace {

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return printable(text);
}

}  // namespace

int fail(const std::string& message, int exit_code) {
  std::cerr << "vkvol: error: " << one_line(message) << std::endl;
  return exit_code;
}

int fail(const Error& error, int exit_code) {
  if (error.code == ErrorCode::NoDevice)
    return fail(error.message + "; or render on the CPU with `vkvol render --reference`", kExitNoDevice);
  return fail(error.message, exit_code);
}

std::optional<int> parse_or_exit(const Command& command, std::span<const std::string> args,
                                 std::vector<std::string>& operands) {
  auto parsed = parse_args(command, args);
  if (!parsed.ok()) return fail(parsed.error(), kExitUsage);
  if (parsed->help) {
    std::cout << help_text(command);
    return kExitOk;
  }
  operands = std::move(parsed->operands);
  return std::nullopt;
}

void warn(const std::string& message) {
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::lock_guard<std::mutex> lock(mutex);
  if (said.insert(message).second) std::cerr << "vkvol: warning: " << one_line(message) << std::endl;
}

}  // namespace vkvol::cli
