// The flags that say how to read a volume (headerless raw layout, component choice), shared by
// every command that loads one.
#pragma once

#include <optional>

#include "flags.h"
#include "vkvol/volume_io.h"

namespace vkvol::cli {

struct VolumeFlags {
  std::optional<glm::ivec3> raw_dims;
  std::optional<std::string> raw_type;
  std::optional<glm::dvec3> raw_spacing, raw_origin;
  bool raw_big_endian = false;
  std::optional<std::uint64_t> raw_header_bytes;
  std::optional<int> component;

  // Overrides what `load` says (a scene's values) with the flags given.
  void apply_to(LoadOptions& load) const;
};

FlagGroup volume_flag_group(VolumeFlags& flags);

}  // namespace vkvol::cli
