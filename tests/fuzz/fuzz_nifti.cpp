// NIfTI files (.nii, and .nii.gz when the input starts with the gzip magic) through vkvol's
// loader: both header versions, either byte order, every sample type, scaling, 4D volumes.
#include "fuzz_file.h"
#include "io/nifti_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = vkvol::fuzz::write_input(data, size, gzip ? ".nii.gz" : ".nii");
  vkvol::fuzz::check_volume(vkvol::io::load_nifti_volume(path, {.component = size % 2 ? 0 : -1}));
  return 0;
}
