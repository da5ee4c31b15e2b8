#include "io/vtk_loaders.h"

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
#include <vtkXMLImageDataReader.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include "io/loader_common.h"
#include "io/payload.h"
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

const char* format_label(VtkFormat f) {
  switch (f) {
    case VtkFormat::XmlImageData: return "VTK image data";
    case VtkFormat::DicomSeries: return "DICOM series";
  }
  return "unknown";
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

vtkSmartPointer<vtkAlgorithm> make_reader(VtkFormat format, const std::string& path) {
  switch (format) {
    case VtkFormat::XmlImageData: {
      auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
      r->SetFileName(path.c_str());
      return r;
    }
    case VtkFormat::DicomSeries: break;  // read file by file in read_dicom_series
  }
  return nullptr;
}

// vtkXMLImageDataReader reads an uncompressed appended section that the file cuts short without
// an error, leaving the rest of the array unset; so the blocks are checked here. Each DataArray
// with format="appended" names an offset into the bytes after the '_' of <AppendedData>; there a
// byte count (UInt32, or UInt64 with header_type="UInt64") precedes its data, both raw or one
// base64 stream. Every block must lie inside the file, and a point-data block must hold every
// sample.
std::string xml_attribute(std::string_view tag, std::string_view name) {
  const std::string key = " " + std::string(name) + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + key.size(), end = tag.find('"', begin);
  return end == std::string_view::npos ? std::string() : std::string(tag.substr(begin, end - begin));
}

// Decodes `n` base64 characters (a multiple of 4) in place into the front of `bytes`.
bool decode_base64_prefix(std::byte* bytes, std::size_t n) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    if (c == '=') return 0;
    return -1;
  };
  std::size_t out = 0;
  for (std::size_t i = 0; i + 4 <= n; i += 4) {
    std::uint32_t group = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const int v = value(char(bytes[i + k]));
      if (v < 0) return false;
      group = group << 6 | std::uint32_t(v);
    }
    bytes[out++] = std::byte(group >> 16);
    bytes[out++] = std::byte(group >> 8);
    bytes[out++] = std::byte(group);
  }
  return true;
}

std::uint64_t xml_type_size(const std::string& type) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 4;
}

Result<void> check_appended_vti(const util::InputFile& file, const std::string& path) {
  VKVOL_ASSIGN(const std::string head, file.read_text(0, 8u << 20));
  const std::size_t appended = head.find("<AppendedData");
  if (appended == std::string::npos) return {};
  const std::size_t appended_end = head.find('>', appended);
  if (appended_end == std::string::npos) return {};
  const std::string_view appended_tag = std::string_view(head).substr(appended, appended_end - appended);
  const std::size_t vtkfile = head.find("<VTKFile");
  const std::string_view file_tag = std::string_view(head).substr(vtkfile == std::string::npos ? 0 : vtkfile, 512);
  // Compressed blocks fail loudly in VTK when cut; uncompressed ones do not.
  if (!xml_attribute(file_tag, "compressor").empty()) return {};
  const bool base64 = xml_attribute(appended_tag, "encoding") == "base64";
  const std::size_t underscore = head.find('_', appended_end);
  if (underscore == std::string::npos) return make_error(ErrorCode::Parse, util::printable(path) + ": appended data has no '_' marker");
  const std::uint64_t data_start = underscore + 1;
  const std::uint64_t header_bytes = xml_attribute(file_tag, "header_type") == "UInt64" ? 8 : 4;

  std::uint64_t voxels = 0;
  {
    const std::size_t image = head.find("<ImageData");
    std::istringstream extent(image == std::string::npos ? "" : xml_attribute(std::string_view(head).substr(image, 512), "WholeExtent"));
    long long e[6];
    if (extent >> e[0] >> e[1] >> e[2] >> e[3] >> e[4] >> e[5])
      voxels = std::uint64_t(std::max(0ll, e[1] - e[0] + 1)) * std::uint64_t(std::max(0ll, e[3] - e[2] + 1)) *
               std::uint64_t(std::max(0ll, e[5] - e[4] + 1));
  }
  const std::size_t point_data = head.find("<PointData"), point_data_end = head.find("</PointData>");
  for (std::size_t at = head.find("<DataArray"); at != std::string::npos && at < appended; at = head.find("<DataArray", at + 1)) {
    const std::size_t close = head.find('>', at);
    if (close == std::string::npos) break;
    const std::string_view tag = std::string_view(head).substr(at, close - at);
    if (xml_attribute(tag, "format") != "appended") continue;
    std::uint64_t offset = 0;
    const std::string offset_text = xml_attribute(tag, "offset");
    const auto [end, ec] = std::from_chars(offset_text.data(), offset_text.data() + offset_text.size(), offset);
    if (ec != std::errc() || end != offset_text.data() + offset_text.size())
      return make_error(ErrorCode::Parse, util::printable(path) + ": a DataArray has no valid offset");
    // Stored bytes of n decoded ones: base64 turns 3 into 4 characters.
    const auto stored = [base64](std::uint64_t n) { return base64 ? (n + 2) / 3 * 4 : n; };
    if (data_start + offset + stored(header_bytes) > file.size())
      return make_error(ErrorCode::Parse, util::printable(path) + ": truncated appended data");
    std::byte header[12] = {};
    VKVOL_TRY(file.read_exact(data_start + offset, std::span(header, std::size_t(stored(header_bytes)))));
    if (base64 && !decode_base64_prefix(header, std::size_t(stored(header_bytes))))
      return make_error(ErrorCode::Parse, util::printable(path) + ": appended data is not base64");
    std::uint64_t length = 0;
    std::memcpy(&length, header, std::size_t(header_bytes));  // little-endian (the writer's byte_order is checked by VTK)
    if (stored(header_bytes + length) > file.size() - (data_start + offset))
      return make_error(ErrorCode::Parse, util::printable(path) + ": truncated appended data: an array of " +
                                              std::to_string(length) + " bytes runs past the end of the file");
    const bool point = point_data != std::string::npos && at > point_data && at < point_data_end;
    const std::uint64_t size = xml_type_size(xml_attribute(tag, "type"));
    const std::string components = xml_attribute(tag, "NumberOfComponents");
    const std::uint64_t n = components.empty() ? 1 : std::uint64_t(std::max(1, std::atoi(components.c_str())));
    if (point && voxels > 0 && length < voxels * n * size)
      return make_error(ErrorCode::Parse, util::printable(path) + ": truncated data, an array holds " +
                                              std::to_string(length) + " of the " + std::to_string(voxels * n * size) +
                                              " bytes its extent needs");
  }
  return {};
}

// Every sample of an uncompressed file takes at least one byte (one character in ASCII), and a
// zlib-compressed one expands at most 1032:1.
Result<void> check_declared_size(VtkFormat format, const std::string& path, std::uint64_t samples,
                                 std::uint64_t bytes) {
  VKVOL_ASSIGN(const util::InputFile file, util::InputFile::open(path, "volume"));
  if (format == VtkFormat::XmlImageData) VKVOL_TRY(check_appended_vti(file, path));
  bool compressed = false;
  if (format == VtkFormat::XmlImageData) {
    VKVOL_ASSIGN(const std::string head, file.read_text(0, 1u << 16));
    compressed = head.find("compressor=") != std::string::npos;
  }
  const std::string name = util::printable(path);
  if (!compressed && samples > file.size())
    return make_error(ErrorCode::Parse, name + ": declares " + std::to_string(samples) + " samples but the file is only " +
                                            std::to_string(file.size()) + " bytes");
  if (compressed && bytes > max_inflated_bytes(file.size()))
    return make_error(ErrorCode::Parse, name + ": declares " + std::to_string(bytes) + " bytes of data but the file holds only " +
                                            std::to_string(file.size()) +
                                            " compressed bytes (deflate cannot expand more than 1032:1)");
  return {};
}

// Runs `reader` with VTK's errors captured: information first, so the extent is checked
// before anything is allocated, then the data.
Result<vtkSmartPointer<vtkImageData>> run_reader(vtkAlgorithm* reader, VtkFormat format, const std::string& path) {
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
  VKVOL_TRY(check_declared_size(format, path, declared * components, declared * components * sample_bytes));
  reader->Update();
  if (auto e = failed()) return parse_error(*e);
  vtkSmartPointer<vtkImageData> image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!image) return parse_error("the reader produced no image");
  return image;
}

// vtkDICOMImageReader on a directory orders slices and rows its own way and drops the image
// position, so each file is read alone and the series is assembled here: slices sorted by image
// position patient (z), rows kept in file order, pixel spacing taken as (row, column).
Result<vtkSmartPointer<vtkImageData>> read_dicom_series(const std::string& dir) {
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
  for (const auto& file : files) {
    auto reader = vtkSmartPointer<vtkDICOMImageReader>::New();
    reader->SetFileName(file.c_str());
    VKVOL_ASSIGN(auto image, run_reader(reader, VtkFormat::DicomSeries, file));
    const float* o = reader->GetImageOrientationPatient();
    auto near = [&](int i, double v) { return std::fabs(double(o[i]) - v) < 1e-4; };
    const bool absent = near(0, 0) && near(1, 0) && near(2, 0) && near(3, 0) && near(4, 0) && near(5, 0);
    const bool identity = near(0, 1) && near(1, 0) && near(2, 0) && near(3, 0) && near(4, 1) && near(5, 0);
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

Result<Volume> load_with_vtk(const std::string& path, VtkFormat format, int component) {
  vtkSmartPointer<vtkAlgorithm> reader;
  vtkSmartPointer<vtkImageData> image;
  auto parse_error = [&](const std::string& what) { return make_error(ErrorCode::Parse, path + ": " + what); };
  if (format == VtkFormat::DicomSeries) {
    VKVOL_ASSIGN(image, read_dicom_series(path));
  } else {
    reader = make_reader(format, path);
    VKVOL_ASSIGN(image, run_reader(reader, format, path));
  }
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
  finish_volume(volume, placed, name + " (" + format_label(format) + ")", std::move(notes));
  return volume;
}

}  // namespace

Result<Volume> load_vtk_volume(const std::string& path, VtkFormat format, int component) {
  // VTK and the standard library may throw (bad_alloc on a lying header); nothing escapes.
  try {
    return load_with_vtk(path, format, component);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Parse, path + ": " + e.what());
  } catch (...) {
    return make_error(ErrorCode::Parse, path + ": unknown failure while reading");
  }
}

}  // namespace vkvol::io
