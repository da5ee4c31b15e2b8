// NRRD headers: any bytes give a header or an Error; an accepted header is self-consistent.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/nrrd_header.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto header = vkvol::io::parse_nrrd_header(text, "fuzz.nrrd");
  if (!header.ok()) return 0;
  const auto& h = *header;
  if (h.dims.x < 1 || h.dims.y < 1 || h.dims.z < 1 || h.components < 1 || !h.has_type) __builtin_trap();
  if (h.data_file == "fuzz.nrrd" && h.data_offset > size) __builtin_trap();
  return 0;
}
