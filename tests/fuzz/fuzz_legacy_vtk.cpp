// Legacy VTK structured points (.vtk) through vkvol's loader: ASCII and binary, SCALARS and FIELD
// arrays, components.
#include "fuzz_file.h"
#include "io/legacy_vtk_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vkvol::fuzz::write_input(data, size, ".vtk");
  vkvol::fuzz::check_volume(vkvol::io::load_legacy_vtk(path, vkvol::LoadOptions{.component = size % 2 ? 0 : -1}));
  return 0;
}
