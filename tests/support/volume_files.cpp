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

}  // namespace vkvol::test
