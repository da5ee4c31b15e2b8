// load_volume: picks the loader by source kind and extension.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/raw_loader.h"
#include "io/vtk_loaders.h"
#include "vkvol/volume_io.h"

namespace vkvol {

Result<Volume> load_volume(const std::string& source, const LoadOptions& options) {
  if (is_demo_source(source)) return make_demo_volume(source);
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(source, ec);
  if (ec || !fs::exists(status))
    return make_error(ErrorCode::Io, "cannot open " + source + ": " +
                                         (ec ? ec.message() : std::string("no such file or directory")));
  if (fs::is_directory(status)) return io::load_vtk_volume(source, io::VtkFormat::DicomSeries, options.component);
  {
    std::ifstream probe(source, std::ios::binary);
    if (!probe) return make_error(ErrorCode::Io, "cannot open " + source + ": " + std::strerror(errno));
  }

  std::string ext = fs::path(source).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  // An explicit raw layout wins over the extension.
  if (options.raw.dims != glm::ivec3(0) || ext == ".raw") {
    if (options.raw.dims == glm::ivec3(0) || options.raw.type.empty())
      return make_error(ErrorCode::InvalidArgument,
                        source + ": a raw volume needs its dims and type (--raw-dims, --raw-type)");
    return io::load_raw_volume(source, options.raw);
  }
  if (ext == ".vti") return io::load_vtk_volume(source, io::VtkFormat::XmlImageData, options.component);
  if (ext == ".vtk") return io::load_vtk_volume(source, io::VtkFormat::LegacyVtk, options.component);
  if (ext == ".mha" || ext == ".mhd") return io::load_vtk_volume(source, io::VtkFormat::MetaImage, options.component);
  if (ext == ".nrrd" || ext == ".nhdr") return io::load_vtk_volume(source, io::VtkFormat::Nrrd, options.component);
  const bool gz_nifti = source.size() > 7 && ext == ".gz" &&
                        fs::path(source).stem().extension().string() == ".nii";
  if (ext == ".nii" || gz_nifti) return io::load_vtk_volume(source, io::VtkFormat::Nifti, options.component);
  return make_error(ErrorCode::InvalidArgument,
                    source + ": unknown volume format '" + ext +
                        "'; supported: .vti .vtk .mha .mhd .nrrd .nhdr .nii .nii.gz .raw, a DICOM directory, or demo:NAME");
}

}  // namespace vkvol
