// Whole NRRD files through vkvol's NRRD loader: header, raw/ASCII/gzip payloads, skips, a detached
// data file (in.raw, a copy of the input).
#include "fuzz_file.h"
#include "io/nrrd_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vkvol::fuzz::write_input(data, size, ".nrrd");
  vkvol::fuzz::check_volume(vkvol::io::load_nrrd_volume(path, vkvol::LoadOptions{.component = size % 2 ? 0 : -1}));
  return 0;
}
