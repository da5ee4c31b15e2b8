// Reading a VolumeView row by row as doubles: the one place that knows element types, strides and
// the rule for non-finite values. The texture upload, the brick ranges and the coarse copy all
// read through it, so they see the same values.
#pragma once

#include "vkvol/volume_view.h"

namespace vkvol {

struct ValueRange {
  double min = 0.0, max = 0.0;
};

class VoxelRows {
 public:
  // Scans the view once for its finite range. The view must be valid (VolumeView::validate).
  explicit VoxelRows(const VolumeView& view);

  const VolumeView& view() const { return view_; }
  glm::ivec3 dims() const { return view_.dims; }
  // The smallest and largest finite value ({0, 0} when none is).
  ValueRange range() const { return range_; }
  bool had_non_finite() const { return had_non_finite_; }
  // Voxels (0..dims.x-1, j, k) into out[0..dims.x-1]; NaN and −Inf read as range().min, +Inf as
  // range().max.
  void read(int j, int k, double* out) const;

 private:
  VolumeView view_;  // a copy: cheap, and safe when made from a temporary
  std::array<std::int64_t, 3> strides_;
  ValueRange range_;
  bool had_non_finite_ = false;
};

}  // namespace vkvol
