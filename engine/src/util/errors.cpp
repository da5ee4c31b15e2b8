#include <cstdio>
#include <cstdlib>
#include <string>

#include "vkvol/result.h"

namespace vkvol {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::Io: return "I/O error";
    case ErrorCode::Parse: return "parse error";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::DeviceLimit: return "device limit";
    case ErrorCode::Vulkan: return "Vulkan error";
    case ErrorCode::NoDevice: return "no Vulkan device";
    case ErrorCode::Internal: return "internal error";
    case ErrorCode::Cancelled: return "cancelled";
  }
  return "error";
}

void contract_violation(std::string_view what) {
  const std::string line = "vkvol: contract violation: " + printable(what) + "\n";
  std::fputs(line.c_str(), stderr);
  std::abort();
}

}  // namespace vkvol
