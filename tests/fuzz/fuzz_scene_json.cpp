// Scene files: any bytes must give a Scene or an Error, never a crash, hang or exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vkvol/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // An empty base dir: a "transfer_function" path then names a (missing) relative file.
  auto scene = vkvol::parse_scene_json(text, "fuzz.json", "");
  if (!scene.ok() && scene.error().message.empty()) __builtin_trap();  // every error says why
  return 0;
}
