// A scalar volume held on the CPU, as loaded from a file or generated.
//
// Sample convention (VTK image data): voxel (i,j,k) is a point sample at
//   origin + (i,j,k) * spacing,
// so the volume's box runs from `origin` to `origin + (dims - 1) * spacing`. Between samples the
// field is reconstructed trilinearly; outside the box it is empty. The GPU texture and the CPU
// reference use the same convention.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vkvol/result.h"

namespace vkvol {

// Storage type of the voxels. Other source types (int8, int32, double, ...) are converted to
// Float32 by the loaders.
enum class VoxelType { UInt8, UInt16, Int16, Float32 };

const char* to_string(VoxelType type);
std::size_t voxel_size_bytes(VoxelType type);

struct Box {
  glm::dvec3 min{0.0};
  glm::dvec3 max{1.0};
  glm::dvec3 size() const { return max - min; }
  glm::dvec3 center() const { return 0.5 * (min + max); }
  double diagonal() const { return glm::length(max - min); }
  // Corner i of 8: bit 0 picks max.x, bit 1 max.y, bit 2 max.z.
  glm::dvec3 corner(int i) const {
    return {(i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z};
  }
};

class Volume {
 public:
  Volume() = default;
  // Allocates a zeroed volume. Fails on empty or overflowing dims, non-finite or zero spacing.
  static Result<Volume> create(glm::ivec3 dims, VoxelType type, glm::dvec3 spacing = glm::dvec3(1.0),
                               glm::dvec3 origin = glm::dvec3(0.0));

  glm::ivec3 dims() const { return dims_; }
  glm::dvec3 spacing() const { return spacing_; }
  glm::dvec3 origin() const { return origin_; }
  VoxelType type() const { return type_; }
  std::size_t voxel_count() const;
  std::size_t size_bytes() const { return data_.size(); }

  // World-space box of the sample points (see the convention above). Negative spacing is not
  // allowed: loaders flip the data instead.
  Box bounds() const;

  const std::byte* data() const { return data_.data(); }
  std::byte* data() { return data_.data(); }

  double value(int i, int j, int k) const;  // raw value (no normalisation) at a voxel
  void set_value(int i, int j, int k, double v);

  // Trilinear reconstruction at a continuous voxel coordinate (0..dims-1 on each axis), clamped
  // to the box: the CPU twin of a clamp-to-edge 3D texture fetch.
  double sample_voxel(glm::dvec3 voxel_coord) const;
  glm::dvec3 world_to_voxel(glm::dvec3 p) const { return (p - origin_) / spacing_; }

  // Minimum and maximum over all voxels; computed on first use and cached.
  double value_min() const;
  double value_max() const;
  // Recomputes the cached range after the data was modified through data()/set_value().
  void update_range();

  std::string description;  // where it came from, for `vkvol info` and error messages

 private:
  void compute_range() const;

  glm::ivec3 dims_{0};
  glm::dvec3 spacing_{1.0};
  glm::dvec3 origin_{0.0};
  VoxelType type_ = VoxelType::Float32;
  std::vector<std::byte> data_;
  mutable bool range_valid_ = false;
  mutable double min_ = 0.0, max_ = 0.0;
};

}  // namespace vkvol
