// Writes the seed corpora of the loader fuzzers into DIR/<target>/: small valid files of every
// encoding each loader reads, made by the writers the loader tests use. tools/sanitize.sh runs it
// before fuzzing; the committed seeds (tests/fuzz/corpus) hold the text-only formats and past
// crashes.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "volume_files.h"

namespace fs = std::filesystem;
using namespace vkvol::test;

namespace {

std::string nrrd_header(const std::string& type, const std::string& sizes, const std::string& encoding,
                        const std::string& extra = "") {
  return "NRRD0004\ntype: " + type + "\ndimension: " + std::to_string(1 + std::count(sizes.begin(), sizes.end(), ' ')) +
         "\nsizes: " + sizes + "\nencoding: " + encoding + "\n" + extra + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: vkvol_fuzz_seeds DIR\n";
    return 2;
  }
  const fs::path root = argv[1];
  for (const char* t : {"vti", "legacy_vtk", "meta_image", "nifti", "nrrd_volume"}) fs::create_directories(root / t);
  const auto file = [&](const char* target, const std::string& name) { return (root / target / name).string(); };
  bool ok = true;

  const glm::ivec3 dims{4, 3, 2};
  for (int type : {VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_FLOAT}) {
    const std::string t = std::to_string(type);
    auto image = make_image(dims, type);
    ok &= write_vti(file("vti", "ascii-" + t + ".vti"), image, VtiEncoding::Ascii);
    ok &= write_vti(file("vti", "binary-" + t + ".vti"), image, VtiEncoding::Binary);
    ok &= write_vti(file("vti", "appended-" + t + ".vti"), image, VtiEncoding::Appended);
    ok &= write_vti(file("vti", "appended-raw-" + t + ".vti"), image, VtiEncoding::AppendedRaw);
    ok &= write_vti(file("vti", "zlib-" + t + ".vti"), image, VtiEncoding::Compressed);
    ok &= write_legacy(file("legacy_vtk", "binary-" + t + ".vtk"), image, true);
    ok &= write_legacy(file("legacy_vtk", "ascii-" + t + ".vtk"), image, false);
    ok &= write_mha(file("meta_image", "raw-" + t + ".mha"), image, false);
    ok &= write_mha(file("meta_image", "zlib-" + t + ".mha"), image, true);
    ok &= write_nifti(file("nifti", "plain-" + t + ".nii"), image);
    ok &= write_nifti(file("nifti", "gzip-" + t + ".nii.gz"), image);
  }
  auto rgb = make_image(dims, VTK_UNSIGNED_CHAR, 3);
  ok &= write_vti(file("vti", "three-components.vti"), rgb, VtiEncoding::Appended);
  ok &= write_mha(file("meta_image", "three-channels.mha"), rgb, false);
  write_bytes(file("meta_image", "ascii-2d.mha"),
              "ObjectType = Image\nNDims = 2\nDimSize = 3 2\nElementType = MET_SHORT\nBinaryData = False\n"
              "ElementDataFile = LOCAL\n-3 -2 -1\n0 1 2\n");
  write_bytes(file("meta_image", "detached-msb.mhd"),
              "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_USHORT\n"
              "BinaryDataByteOrderMSB = True\nHeaderSize = -1\nElementDataFile = in.raw\n0123456789abcdef");

  std::vector<std::uint16_t> values(24);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::uint16_t(pattern(VTK_UNSIGNED_SHORT, n, 0));
  const std::string samples = raw_bytes(values), samples_be = raw_bytes(values, true);
  write_bytes(file("nrrd_volume", "raw.nrrd"), nrrd_header("ushort", "4 3 2", "raw") + samples);
  write_bytes(file("nrrd_volume", "raw-big-endian.nrrd"),
              nrrd_header("ushort", "4 3 2", "raw", "endian: big\nspacings: 0.5 1 2\n") + samples_be);
  write_bytes(file("nrrd_volume", "gzip.nrrd"), nrrd_header("ushort", "2 2 3 2", "gzip") + gzip_of(samples));
  std::string ascii;
  for (std::uint16_t v : values) ascii += std::to_string(v) + " ";
  write_bytes(file("nrrd_volume", "ascii.nrrd"), nrrd_header("ushort", "4 3 2", "ascii") + ascii + "\n");
  write_bytes(file("nrrd_volume", "directions.nrrd"),
              nrrd_header("ushort", "4 3 2", "raw",
                          "space: left-posterior-superior\nspace directions: (-0.5,0,0) (0,1,0) (0,0,2)\n"
                          "space origin: (1,2,3)\n") + samples);
  // Detached: the data file is in.raw, the fuzzer's copy of this very input; the header's lines
  // are skipped to reach the samples.
  write_bytes(file("nrrd_volume", "detached.nhdr"),
              nrrd_header("ushort", "4 3 2", "raw", "data file: in.raw\nline skip: 8\n") + samples);
  write_bytes(file("nrrd_volume", "byte-skip-end.nhdr"),
              nrrd_header("ushort", "4 3 2", "raw", "data file: in.raw\nbyte skip: -1\n") + samples);
  if (!ok) {
    std::cerr << "vkvol_fuzz_seeds: a VTK writer failed\n";
    return 1;
  }
  return 0;
}
