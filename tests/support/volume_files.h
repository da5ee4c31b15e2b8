// Volume files written for tests and fuzz seeds: VTK's own writers for .vti, legacy .vtk, .mha
// and .nii, and NRRD / MetaImage text built by hand where VTK writes none or one form only.
#pragma once

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace vkvol::test {

// A value that differs at every voxel and component and spans the type's range.
double pattern(int vtk_type, std::size_t n, int c);

vtkSmartPointer<vtkImageData> make_image(glm::ivec3 dims, int vtk_type, int components = 1,
                                         glm::dvec3 spacing = {0.5, 1.25, 2.0}, glm::dvec3 origin = {-3.0, 1.5, 10.0});

enum class VtiEncoding { Ascii, Binary, Appended, AppendedRaw, Compressed };  // Appended: base64
// Each returns false when the writer failed.
bool write_vti(const std::string& path, vtkImageData* image, VtiEncoding encoding = VtiEncoding::Appended);
bool write_legacy(const std::string& path, vtkImageData* image, bool binary = true);
bool write_mha(const std::string& path, vtkImageData* image, bool compressed = false);
bool write_nifti(const std::string& path, vtkImageData* image);  // .nii or .nii.gz by the name

void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

template <class T>
std::string raw_bytes(const std::vector<T>& values, bool big_endian = false) {
  std::string s(values.size() * sizeof(T), '\0');
  std::memcpy(s.data(), values.data(), s.size());
  if (big_endian)
    for (std::size_t i = 0; i < s.size(); i += sizeof(T)) std::reverse(s.begin() + long(i), s.begin() + long(i + sizeof(T)));
  return s;
}

// A NIfTI header built field by field (VTK writes one form only), the data to follow at
// vox_offset. pixdim[1..3] are 0.5, 1, 1.5.
struct NiftiSpec {
  int version = 1;
  bool big_endian = false;
  std::vector<std::int64_t> dim = {3, 3, 2, 2};  // dim[0], then the sizes
  int datatype = 4;                               // int16
  float pixdim0 = 1.0f;                           // qfac
  double slope = 0.0, inter = 0.0;
  std::int64_t vox_offset = -1;                   // -1: right after the header
  int qform_code = 0, sform_code = 0;
  double quatern[3] = {0, 0, 0}, qoffset[3] = {0, 0, 0};
  double srow[3][4] = {{0.5, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1.5, 0}};
};
std::string nifti_header(const NiftiSpec& spec);

// A gzip (RFC 1952) stream of `bytes`, as NRRD's gzip encoding stores it.
std::string gzip_of(const std::string& bytes);

}  // namespace vkvol::test
