// Raw bricks: the first 24 bytes choose the layout (dims, type, endianness, header size), the
// rest is the file. Sizes are kept small so the fuzzer explores logic rather than allocation.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "io/raw_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 24) return 0;
  static const char* kTypes[] = {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64", "bad"};
  std::int32_t dims[3];
  std::memcpy(dims, data, sizeof dims);
  float spacing[3];
  std::memcpy(spacing, data + 12, sizeof spacing);
  vkvol::RawLayout layout;
  // Small positive dims most of the time, raw (possibly hostile) values otherwise.
  const bool hostile = data[20] & 0x80;
  for (int a = 0; a < 3; ++a) layout.dims[a] = hostile ? dims[a] : 1 + int(std::uint32_t(dims[a]) % 16);
  for (int a = 0; a < 3; ++a) layout.spacing[a] = (data[20] & 0x40) ? double(spacing[a]) : 1.0;
  layout.type = kTypes[data[21] % 9];
  layout.big_endian = data[22] & 1;
  layout.header_bytes = data[23] % 8;
  const std::span<const std::byte> file(reinterpret_cast<const std::byte*>(data + 24), size - 24);
  auto volume = vkvol::io::parse_raw_volume(file, layout, "fuzz.raw");
  if (!volume.ok()) return 0;
  // The rule: a decoded volume is finite everywhere, with a finite range.
  if (!std::isfinite(volume->value_min()) || !std::isfinite(volume->value_max())) __builtin_trap();
  return 0;
}
