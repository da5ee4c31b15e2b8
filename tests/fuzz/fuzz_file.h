// Loader fuzzers read files, as the loaders do: the input is written to a file of the format's
// extension in a private directory (a second copy named in.raw, so a detached-data header can
// name it), then loaded. An accepted volume must be self-consistent and finite.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol::fuzz {

inline const std::string& work_dir() {
  static const std::string dir = [] {
    const char* shm = "/dev/shm";
    std::string base = access(shm, W_OK) == 0 ? shm : (getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    std::string pattern = base + "/vkvol-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) __builtin_trap();
    return pattern;
  }();
  return dir;
}

// Writes the input to work_dir()/in<ext> (and in.raw) and returns the first path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const std::string path = work_dir() + "/in" + ext;
  for (const std::string& p : {path, work_dir() + "/in.raw"}) {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f) __builtin_trap();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
    std::fclose(f);
  }
  return path;
}

// What every accepted volume must satisfy.
inline void check_volume(const Result<Volume>& volume) {
  if (!volume.ok()) {
    if (volume.error().message.empty()) __builtin_trap();
    return;
  }
  const glm::ivec3 d = volume->dims();
  if (d.x < 1 || d.y < 1 || d.z < 1) __builtin_trap();
  if (volume->size_bytes() != volume->voxel_count() * voxel_size_bytes(volume->type())) __builtin_trap();
  if (!std::isfinite(volume->value_min()) || !std::isfinite(volume->value_max())) __builtin_trap();
  if (volume->value_min() > volume->value_max()) __builtin_trap();
  const Box b = volume->bounds();
  if (!std::isfinite(b.diagonal())) __builtin_trap();
}

}  // namespace vkvol::fuzz
