// Text that came from outside (file names, JSON keys, header fields) made safe to print: control
// characters and bytes that are not valid UTF-8 become \xNN escapes, so an error message can
// neither move the cursor nor hide a terminal escape sequence.
#pragma once

#include <string>
#include <string_view>

#include "vkvol/result.h"

namespace vkvol::util {

// Defined with the public API (vkvol/result.h): valid UTF-8 outside the C0/C1 controls passes.
using vkvol::printable;

// `v` with `digits` significant digits, as messages print numbers ("0.02449", "1e+06").
std::string short_number(double v, int digits = 4);

// ASCII letters lowered; other bytes unchanged (for case-insensitive keywords in headers).
std::string lower_ascii(std::string_view text);

}  // namespace vkvol::util
