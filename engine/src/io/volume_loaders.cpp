// load_volume: picks the loader by source kind and extension.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/legacy_vtk_loader.h"
#include "io/loader_common.h"
#include "io/dicom_series.h"
#include "io/meta_image_loader.h"
#include "io/nifti_loader.h"
#include "io/nrrd_loader.h"
#include "io/raw_loader.h"
#include "io/vti_loader.h"
#include "util/file_input.h"
#include "util/text.h"
#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

constexpr std::string_view kExtensions[] = {".vti", ".vtk", ".mha", ".mhd", ".nrrd", ".nhdr", ".nii", ".nii.gz", ".raw"};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

// The volume extension `source` ends with, or empty.
std::string_view volume_extension(std::string_view source) {
  const std::string l = lower(source);
  std::string_view best;
  for (std::string_view e : kExtensions)
    if (l.size() > e.size() && l.compare(l.size() - e.size(), e.size(), e) == 0 && e.size() > best.size()) best = e;
  return best;
}

}  // namespace

std::span<const std::string_view> volume_extensions() { return kExtensions; }

bool is_volume_source(std::string_view source) { return is_demo_source(source) || !volume_extension(source).empty(); }

namespace {

Result<Volume> load_whole_or_part(const std::string& source, const LoadOptions& options);

}  // namespace

Result<Volume> load_volume(const std::string& source, const LoadOptions& options) {
  return load_whole_or_part(source, options);
}

namespace {

Result<Volume> load_whole_or_part(const std::string& source, const LoadOptions& options) {
  // The formats that cannot read a part alone load whole and are cut (io::cut_region).
  if (is_demo_source(source)) {
    VKVOL_ASSIGN(Volume demo, make_demo_volume(source));
    return io::cut_region(std::move(demo), options, source);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(source, ec);
  if (ec || !fs::exists(status))
    return make_error(ErrorCode::Io, "cannot open " + source + ": " +
                                         (ec ? ec.message() : std::string("no such file or directory")));
  if (fs::is_directory(status)) {
    VKVOL_ASSIGN(Volume series, io::load_dicom_series(source, options.component));
    return io::cut_region(std::move(series), options, source);
  }
  // Only regular files are read (a FIFO or a device would block or never end); opening it here
  // also reports an unreadable file before the format is looked at.
  VKVOL_TRY(util::InputFile::open(source, "volume"));

  const std::string_view ext = volume_extension(source);
  // An explicit raw layout wins over the extension.
  if (options.raw.dims != glm::ivec3(0) || ext == ".raw") {
    if (options.raw.dims == glm::ivec3(0) || options.raw.type.empty())
      return make_error(ErrorCode::InvalidArgument,
                        source + ": a raw volume needs its dims and type (--raw-dims, --raw-type)");
    return io::load_raw_volume(source, options.raw, options);
  }
  if (ext == ".vti") return io::load_vti(source, options);
  if (ext == ".vtk") return io::load_legacy_vtk(source, options);
  if (ext == ".mha" || ext == ".mhd") return io::load_meta_image(source, options);
  if (ext == ".nrrd" || ext == ".nhdr") return io::load_nrrd_volume(source, options);
  if (ext == ".nii" || ext == ".nii.gz") return io::load_nifti_volume(source, options);
  std::string supported;
  for (std::string_view e : kExtensions) supported += std::string(e) + " ";
  return make_error(ErrorCode::InvalidArgument,
                    util::printable(source) + ": unknown volume format '" +
                        util::printable(fs::path(source).extension().string()) + "'; supported: " + supported +
                        "a DICOM directory, or demo:NAME");
}

}  // namespace

}  // namespace vkvol
