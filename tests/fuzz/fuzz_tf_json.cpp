// Transfer functions: any bytes parse or fail cleanly; what parses must validate and bake to a
// finite table.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vkvol/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto tf = vkvol::TransferFunction::from_json(text, "fuzz.json");
  if (!tf.ok()) return 0;
  if (!tf->validate().ok()) __builtin_trap();  // the parser accepted what validate() rejects
  const vkvol::TransferTable table = tf->bake(-1.0, 3.0, 64);
  for (const auto& e : table.entries)
    if (!std::isfinite(e.r) || !std::isfinite(e.g) || !std::isfinite(e.b) || !std::isfinite(e.a)) __builtin_trap();
  return 0;
}
