// VTK XML image data (.vti) through vkvol's loader: the XML, ASCII, inline base64 and appended
// (raw or base64) arrays, zlib blocks, components.
#include "fuzz_file.h"
#include "io/vti_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vkvol::fuzz::write_input(data, size, ".vti");
  vkvol::fuzz::check_volume(vkvol::io::load_vti(path, {.component = size % 2 ? 0 : -1}));
  return 0;
}
