#include "volume_files.h"

#include <vtkDataArray.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkPointData.h>
#include <vtkStructuredPointsWriter.h>
#include <vtkXMLImageDataWriter.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace vkvol::test {

double pattern(int vtk_type, std::size_t n, int c) {
  const std::uint64_t h = (n * 2654435761u + std::uint64_t(c) * 40503u) % 65536u;
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return double(h % 256);
    case VTK_UNSIGNED_SHORT: return double(h);
    case VTK_SHORT: return double(h) - 32768.0;
    default: return (double(h) - 30000.0) * 0.37;
  }
}

vtkSmartPointer<vtkImageData> make_image(glm::ivec3 dims, int vtk_type, int components, glm::dvec3 spacing,
                                         glm::dvec3 origin) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims.x, dims.y, dims.z);
  image->SetSpacing(spacing.x, spacing.y, spacing.z);
  image->SetOrigin(origin.x, origin.y, origin.z);
  image->AllocateScalars(vtk_type, components);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (vtkIdType n = 0; n < a->GetNumberOfTuples(); ++n)
    for (int c = 0; c < components; ++c) a->SetComponent(n, c, pattern(vtk_type, std::size_t(n), c));
  return image;
}

bool write_vti(const std::string& path, vtkImageData* image, VtiEncoding encoding) {
  auto w = vtkSmartPointer<vtkXMLImageDataWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  switch (encoding) {
    case VtiEncoding::Ascii: w->SetDataModeToAscii(); break;
    case VtiEncoding::Binary: w->SetDataModeToBinary(); break;
    case VtiEncoding::Appended: w->SetDataModeToAppended(); break;
    case VtiEncoding::AppendedRaw:
      w->SetDataModeToAppended();
      w->EncodeAppendedDataOff();
      break;
    case VtiEncoding::Compressed:
      w->SetDataModeToAppended();
      w->SetCompressorTypeToZLib();
      break;
  }
  if (encoding != VtiEncoding::Compressed) w->SetCompressorTypeToNone();
  return w->Write() == 1;
}

bool write_legacy(const std::string& path, vtkImageData* image, bool binary) {
  auto w = vtkSmartPointer<vtkStructuredPointsWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  if (binary) w->SetFileTypeToBinary();
  else w->SetFileTypeToASCII();
  return w->Write() == 1;
}

bool write_mha(const std::string& path, vtkImageData* image, bool compressed) {
  auto w = vtkSmartPointer<vtkMetaImageWriter>::New();
  w->SetFileName(path.c_str());
  w->SetCompression(compressed);
  w->SetInputData(image);
  w->Write();
  return std::filesystem::exists(path);
}

bool write_nifti(const std::string& path, vtkImageData* image) {
  auto w = vtkSmartPointer<vtkNIFTIImageWriter>::New();
  w->SetFileName(path.c_str());
  w->SetInputData(image);
  w->Write();
  return std::filesystem::exists(path);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string read_bytes(const std::string& path) {
  std::string s(std::filesystem::file_size(path), '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(s.data(), std::streamsize(s.size()));
  return s;
}

std::string gzip_of(const std::string& bytes) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);  // 15 + 16: a gzip header
  std::string out(deflateBound(&z, uLong(bytes.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

namespace {
template <class T>
void put(std::string& h, std::size_t offset, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  std::memcpy(h.data() + offset, b, sizeof(T));
}
}  // namespace

std::string nifti_header(const NiftiSpec& n) {
  const bool be = n.big_endian;
  const std::size_t size = n.version == 1 ? 348 : 540, data = n.version == 1 ? 352 : 544;
  std::string h(data, '\0');
  put<std::int32_t>(h, 0, std::int32_t(size), be);
  const std::int64_t offset = n.vox_offset < 0 ? std::int64_t(data) : n.vox_offset;
  if (n.version == 1) {
    for (std::size_t i = 0; i < n.dim.size(); ++i) put<std::int16_t>(h, 40 + 2 * i, std::int16_t(n.dim[i]), be);
    put<std::int16_t>(h, 70, std::int16_t(n.datatype), be);
    put<float>(h, 76, n.pixdim0, be);
    for (int i = 1; i < 4; ++i) put<float>(h, 76 + 4 * std::size_t(i), 0.5f * float(i), be);
    put<float>(h, 108, float(offset), be);
    put<float>(h, 112, float(n.slope), be);
    put<float>(h, 116, float(n.inter), be);
    put<std::int16_t>(h, 252, std::int16_t(n.qform_code), be);
    put<std::int16_t>(h, 254, std::int16_t(n.sform_code), be);
    for (std::size_t i = 0; i < 3; ++i) {
      put<float>(h, 256 + 4 * i, float(n.quatern[i]), be);
      put<float>(h, 268 + 4 * i, float(n.qoffset[i]), be);
      for (std::size_t c = 0; c < 4; ++c) put<float>(h, 280 + 16 * i + 4 * c, float(n.srow[i][c]), be);
    }
    std::memcpy(h.data() + 344, "n+1\0", 4);
  } else {
    std::memcpy(h.data() + 4, "n+2\0\r\n\032\n", 8);
    put<std::int16_t>(h, 12, std::int16_t(n.datatype), be);
    for (std::size_t i = 0; i < n.dim.size(); ++i) put<std::int64_t>(h, 16 + 8 * i, n.dim[i], be);
    put<double>(h, 104, double(n.pixdim0), be);
    for (int i = 1; i < 4; ++i) put<double>(h, 104 + 8 * std::size_t(i), 0.5 * i, be);
    put<std::int64_t>(h, 168, offset, be);
    put<double>(h, 176, n.slope, be);
    put<double>(h, 184, n.inter, be);
    put<std::int32_t>(h, 344, n.qform_code, be);
    put<std::int32_t>(h, 348, n.sform_code, be);
    for (std::size_t i = 0; i < 3; ++i) {
      put<double>(h, 352 + 8 * i, n.quatern[i], be);
      put<double>(h, 376 + 8 * i, n.qoffset[i], be);
      for (std::size_t c = 0; c < 4; ++c) put<double>(h, 400 + 32 * i + 8 * c, n.srow[i][c], be);
    }
  }
  return h;
}

}  // namespace vkvol::test
