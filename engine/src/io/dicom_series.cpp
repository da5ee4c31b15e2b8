#include "io/dicom_series.h"

#include <vtkCommand.h>
#include <vtkDICOMImageReader.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkLogger.h>
#include <vtkMatrix3x3.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include "io/loader_common.h"
#include "util/file_input.h"
#include "util/text.h"

namespace vkvol::io {
namespace {

// ---- Keeping VTK's messages out of the terminal ------------------------------------------------

// Errors reported to the output window (by objects without an observer) while a load on this
// thread is running; null outside a load.
thread_local std::vector<std::string>* t_window_errors = nullptr;
thread_local std::vector<std::string>* t_window_warnings = nullptr;

// Replaces VTK's output window: loaders report errors through Result, never through stderr.
class SilentOutputWindow : public vtkOutputWindow {
 public:
  static SilentOutputWindow* New();
  vtkTypeMacro(SilentOutputWindow, vtkOutputWindow)
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override {
    if (t_window_errors && text) t_window_errors->emplace_back(text);
  }
  void DisplayWarningText(const char* text) override {
    if (t_window_warnings && text) t_window_warnings->emplace_back(text);
  }
  void DisplayGenericWarningText(const char* text) override { DisplayWarningText(text); }
  void DisplayDebugText(const char*) override {}
};
vtkStandardNewMacro(SilentOutputWindow)

void install_silent_output_window() {
  static std::once_flag once;
  std::call_once(once, [] {
    vtkSmartPointer<SilentOutputWindow> window = vtkSmartPointer<SilentOutputWindow>::New();
    vtkOutputWindow::SetInstance(window);
    // VTK 9 also logs every error to stderr through loguru, apart from the window.
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  });
}

// Collects the ErrorEvents of the reader it observes.
class ErrorObserver : public vtkCommand {
 public:
  static ErrorObserver* New() { return new ErrorObserver; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    messages.emplace_back(call_data ? static_cast<const char*>(call_data) : "unknown error");
  }
  std::vector<std::string> messages;
};

// VTK messages read "ERROR: In FILE, line N\nClass (0x...): text\n\n"; keep only the text.
std::string clean_vtk_message(const std::string& raw) {
  std::istringstream in(raw);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
        line.rfind("Generic Warning: In ", 0) == 0)
      continue;
    const std::size_t open = line.find(" (0x");
    const std::size_t close = line.find("): ");
    if (open != std::string::npos && close != std::string::npos && open < close && open > 0 &&
        line.find(' ') == open)
      line = line.substr(close + 3);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (line.empty()) continue;
    out += (out.empty() ? "" : " ") + line;
  }
  return out.empty() ? std::string("unknown VTK error") : out;
}

// Sets the thread's error sink for the lifetime of a load.
class WindowErrorScope {
 public:
  WindowErrorScope() {
    t_window_errors = &errors;
    t_window_warnings = &warnings;
  }
  ~WindowErrorScope() {
    t_window_errors = nullptr;
    t_window_warnings = nullptr;
  }
  WindowErrorScope(const WindowErrorScope&) = delete;
  WindowErrorScope& operator=(const WindowErrorScope&) = delete;
  std::vector<std::string> errors, warnings;
};

std::optional<std::string> first_error(const ErrorObserver& observer, const WindowErrorScope& scope) {
  if (!observer.messages.empty()) return clean_vtk_message(observer.messages.front());
  if (!scope.errors.empty()) return clean_vtk_message(scope.errors.front());
  return std::nullopt;
}

// ---- Converting vtkImageData --------------------------------------------------------------------

VoxelType voxel_type_for(int vtk_type) {
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return VoxelType::UInt8;
    case VTK_UNSIGNED_SHORT: return VoxelType::UInt16;
    case VTK_SHORT: return VoxelType::Int16;
    default: return VoxelType::Float32;
  }
}

template <class T>
void copy_component(const T* src, int components, int component, Volume& volume) {
  const std::size_t n = volume.voxel_count(), stride = std::size_t(components);
  auto copy = [&](auto* dst) {
    using D = std::remove_pointer_t<decltype(dst)>;
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (std::is_same_v<D, float>)
        dst[i] = to_float(double(src[i * stride + std::size_t(component)]));
      else
        dst[i] = static_cast<D>(src[i * stride + std::size_t(component)]);
    }
  };
  switch (volume.type()) {
    case VoxelType::UInt8: copy(reinterpret_cast<std::uint8_t*>(volume.data())); break;
    case VoxelType::UInt16: copy(reinterpret_cast<std::uint16_t*>(volume.data())); break;
    case VoxelType::Int16: copy(reinterpret_cast<std::int16_t*>(volume.data())); break;
    case VoxelType::Float32: copy(reinterpret_cast<float*>(volume.data())); break;
  }
}

// Reverses the row order (the j axis) of a flat buffer laid out as dims x components.
void reverse_rows(std::byte* data, glm::ivec3 dims, std::size_t bytes_per_voxel) {
  const std::size_t row = std::size_t(dims.x) * bytes_per_voxel;
  for (int k = 0; k < dims.z; ++k) {
    std::byte* slice = data + std::size_t(k) * std::size_t(dims.y) * row;
    for (int j = 0; j < dims.y / 2; ++j)
      std::swap_ranges(slice + std::size_t(j) * row, slice + std::size_t(j + 1) * row,
                       slice + std::size_t(dims.y - 1 - j) * row);
  }
}

// A DICOM slice's pixels take at least a byte each (vtkDICOMImageReader reads no compressed
// transfer syntax): what the header declares is held against the file before VTK allocates it.
Result<void> check_declared_size(const std::string& path, std::uint64_t samples) {
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "DICOM file"));
  if (samples > file.size())
    return make_error(ErrorCode::Parse, util::printable(path) + ": declares " + std::to_string(samples) +
                                            " samples but the file is only " + std::to_string(file.size()) + " bytes");
  return {};
}

// Runs `reader` with VTK's errors captured: information first, so the extent is checked
// before anything is allocated, then the data.
Result<vtkSmartPointer<vtkImageData>> run_reader(vtkAlgorithm* reader, const std::string& path) {
  install_silent_output_window();
  WindowErrorScope scope;
  auto observer = vtkSmartPointer<ErrorObserver>::New();
  reader->AddObserver(vtkCommand::ErrorEvent, observer);
  auto parse_error = [&](const std::string& what) { return make_error(ErrorCode::Parse, path + ": " + what); };
  auto failed = [&]() -> std::optional<std::string> {
    if (auto e = first_error(*observer, scope)) return e;
    return std::nullopt;
  };

  reader->UpdateInformation();
  if (auto e = failed()) return parse_error(*e);
  vtkInformation* info = reader->GetOutputInformation(0);
  int whole[6] = {0, -1, 0, -1, 0, -1};
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    return parse_error("the reader found no image extent");
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  std::uint64_t declared = 1;
  for (int a = 0; a < 3; ++a) {
    const long long n = (long long)whole[2 * a + 1] - whole[2 * a] + 1;
    if (n < 1) return parse_error("empty extent (dims must be at least 1)");
    declared *= std::uint64_t(n);
    if (declared > kMaxVoxels) return make_error(ErrorCode::DeviceLimit, path + ": the volume exceeds the host limit");
  }
  // VTK allocates the whole extent before it reads a sample, so what the header declares is
  // held against what the file can contain first.
  const std::uint64_t components = std::uint64_t(std::max(1, vtkImageData::GetNumberOfScalarComponents(info)));
  const std::uint64_t sample_bytes = std::uint64_t(std::max(1, vtkDataArray::GetDataTypeSize(vtkImageData::GetScalarType(info))));
  VKVOL_TRY(check_declared_size(path, declared * components * sample_bytes));
  reader->Update();
  if (auto e = failed()) return parse_error(*e);
  vtkSmartPointer<vtkImageData> image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image) return parse_error("the reader produced no image");
  return image;
}

// vtkDICOMImageReader on a directory orders slices and rows its own way and drops the image
// position, so each file is read alone and the series is assembled here: slices sorted by image
// position patient (z), rows kept in file order, pixel spacing taken as (row, column).
// `oriented`: every slice gave its image orientation (the series is in DICOM's LPS patient space).
Result<vtkSmartPointer<vtkImageData>> read_dicom_series(const std::string& dir, bool& oriented) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    // Files without the part-10 preamble (DICOMDIR aside, notes, thumbnails) are not slices.
    std::ifstream in(entry.path(), std::ios::binary);
    char magic[132] = {};
    if (in.read(magic, 132) && std::memcmp(magic + 128, "DICM", 4) == 0) files.push_back(entry.path().string());
  }
  if (ec) return make_error(ErrorCode::Io, "cannot open " + dir + ": " + ec.message());
  if (files.empty()) return make_error(ErrorCode::Parse, dir + ": no DICOM files (with a DICM preamble) found");

  struct Slice {
    vtkSmartPointer<vtkImageData> image;
    glm::dvec3 position;
  };
  std::vector<Slice> slices;
  oriented = true;
  for (const auto& file : files) {
    auto reader = vtkSmartPointer<vtkDICOMImageReader>::New();
    reader->SetFileName(file.c_str());
    VKVOL_ASSIGN(auto image, run_reader(reader, file));
    const float* o = reader->GetImageOrientationPatient();
    auto near = [&](int i, double v) { return std::fabs(double(o[i]) - v) < 1e-4; };
    const bool absent = near(0, 0) && near(1, 0) && near(2, 0) && near(3, 0) && near(4, 0) && near(5, 0);
    const bool identity = near(0, 1) && near(1, 0) && near(2, 0) && near(3, 0) && near(4, 1) && near(5, 0);
    oriented = oriented && !absent;
    if (!absent && !identity)
      return make_error(ErrorCode::Unsupported,
                        file + ": oblique DICOM slices (image orientation patient is not 1\\0\\0\\0\\1\\0) "
                               "are not supported");
    const float* p = reader->GetImagePositionPatient();
    slices.push_back({image, glm::dvec3(double(p[0]), double(p[1]), double(p[2]))});
  }
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.position.z < b.position.z; });

  vtkImageData* first = slices.front().image;
  int dims[3];
  first->GetDimensions(dims);
  vtkDataArray* first_scalars = first->GetPointData()->GetScalars();
  if (!first_scalars || dims[2] != 1) return make_error(ErrorCode::Parse, files.front() + ": not a single 2D slice");
  const int components = first_scalars->GetNumberOfComponents();
  const double* s = first->GetSpacing();
  double z_step = s[2];
  if (slices.size() > 1) {
    z_step = (slices.back().position.z - slices.front().position.z) / double(slices.size() - 1);
    for (std::size_t n = 1; n < slices.size(); ++n)
      if (std::fabs(slices[n].position.z - slices[n - 1].position.z - z_step) > 1e-3 * std::fabs(z_step) + 1e-6)
        return make_error(ErrorCode::Unsupported, dir + ": the slices are not evenly spaced");
    if (z_step <= 0) return make_error(ErrorCode::Parse, dir + ": two slices share an image position");
  }
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(dims[0], dims[1], int(slices.size()));
  // vtkDICOMImageReader puts PixelSpacing's first value (the row spacing, along y) in x.
  volume->SetSpacing(s[1], s[0], z_step);
  volume->SetOrigin(slices.front().position.x, slices.front().position.y, slices.front().position.z);
  volume->AllocateScalars(first_scalars->GetDataType(), components);
  vtkDataArray* out = volume->GetPointData()->GetScalars();
  const std::size_t slice_bytes = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(components) *
                                  std::size_t(out->GetDataTypeSize());
  for (std::size_t n = 0; n < slices.size(); ++n) {
    int d[3];
    slices[n].image->GetDimensions(d);
    vtkDataArray* a = slices[n].image->GetPointData()->GetScalars();
    if (!a || d[0] != dims[0] || d[1] != dims[1] || d[2] != 1 || a->GetDataType() != out->GetDataType() ||
        a->GetNumberOfComponents() != components)
      return make_error(ErrorCode::Parse, dir + ": the slices differ in size or pixel type");
    std::byte* dst = static_cast<std::byte*>(out->GetVoidPointer(0)) + n * slice_bytes;
    std::memcpy(dst, a->GetVoidPointer(0), slice_bytes);
    // The reader turns each slice upside down for VTK's bottom-up images; undo it.
    reverse_rows(dst, {dims[0], dims[1], 1}, std::size_t(out->GetDataTypeSize()) * std::size_t(components));
  }
  return volume;
}

Result<Volume> load_series(const std::string& path, int component) {
  auto parse_error = [&](const std::string& what) { return make_error(ErrorCode::Parse, path + ": " + what); };
  bool oriented = false;
  VKVOL_ASSIGN(vtkSmartPointer<vtkImageData> image, read_dicom_series(path, oriented));
  vtkPointData* point_data = image->GetPointData();
  vtkDataArray* scalars = point_data ? point_data->GetScalars() : nullptr;
  if (!scalars && point_data && point_data->GetNumberOfArrays() > 0) scalars = point_data->GetArray(0);
  if (!scalars) return parse_error("no point scalars");
  if (!scalars->HasStandardMemoryLayout()) return make_error(ErrorCode::Unsupported, path + ": unusual array layout");

  int ext[6];
  image->GetExtent(ext);
  const glm::ivec3 dims{ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1};
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return parse_error("empty extent (dims must be at least 1)");
  const int components = scalars->GetNumberOfComponents();
  const std::uint64_t voxels = std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z);
  const std::uint64_t tuples = std::uint64_t(scalars->GetNumberOfTuples());
  if (tuples != voxels)
    return parse_error("truncated data, expected " + std::to_string(voxels) + " values, got " + std::to_string(tuples));

  SourceGeometry geometry;
  geometry.dims = dims;
  const double* spacing = image->GetSpacing();
  geometry.spacing = {spacing[0], spacing[1], spacing[2]};
  // The first voxel's world position, honouring an extent that does not start at 0.
  double first[3];
  image->TransformIndexToPhysicalPoint(ext[0], ext[2], ext[4], first);
  geometry.origin = {first[0], first[1], first[2]};
  if (vtkMatrix3x3* m = image->GetDirectionMatrix())
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) geometry.direction[r * 3 + c] = m->GetElement(r, c);
  if (oriented) geometry.anatomy = AnatomicalFrame::lps();

  VKVOL_ASSIGN(const int chosen, choose_component(components, component, path));
  std::vector<std::string> notes;
  if (components > 1) notes.push_back("component " + std::to_string(chosen) + " of " + std::to_string(components));

  VKVOL_ASSIGN(const PlacedGeometry placed, place_axis_aligned(geometry, path));
  VKVOL_ASSIGN(Volume volume,
               Volume::create(dims, voxel_type_for(scalars->GetDataType()), placed.spacing, placed.origin));
  const void* src = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
    vtkTemplateMacro(copy_component(static_cast<const VTK_TT*>(src), components, chosen, volume));
    default:
      return make_error(ErrorCode::Unsupported, path + ": scalar type " +
                                                    std::string(scalars->GetDataTypeAsString()) +
                                                    " is not supported");
  }
  volume.update_range();
  std::filesystem::path p(path);
  const std::string name = p.has_filename() ? p.filename().string() : p.parent_path().filename().string();
  VKVOL_TRY(finish_volume(volume, placed, name + " (DICOM series)", std::move(notes)));
  return volume;
}

}  // namespace

Result<Volume> load_dicom_series(const std::string& path, int component) {
  // VTK and the standard library may throw (bad_alloc on a lying header); nothing escapes.
  try {
    return load_series(path, component);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Parse, path + ": " + e.what());
  } catch (...) {
    return make_error(ErrorCode::Parse, path + ": unknown failure while reading");
  }
}

}  // namespace vkvol::io
