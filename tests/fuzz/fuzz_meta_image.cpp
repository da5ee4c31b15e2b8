// Whole MetaImage files through vkvol's loader: header, raw/ASCII/zlib payloads, channels, a
// detached data file (in.raw, a copy of the input).
#include "fuzz_file.h"
#include "io/meta_image_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vkvol::fuzz::write_input(data, size, ".mha");
  vkvol::fuzz::check_volume(vkvol::io::load_meta_image(path, vkvol::LoadOptions{.component = size % 2 ? 0 : -1}));
  return 0;
}
