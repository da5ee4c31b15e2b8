// VTK XML image data (.vti)
// through vtkXMLImageDataReader and vkvol's checks around it.
#include "fuzz_file.h"
#include "io/vtk_loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vkvol::fuzz::write_input(data, size, ".vti");
  vkvol::fuzz::check_volume(vkvol::io::load_vtk_volume(path, vkvol::io::VtkFormat::XmlImageData, size % 2 ? 0 : -1));
  return 0;
}
