// Whether early ray termination pays for a frame, predicted on the CPU at plan time: a coarse grid
// of eye rays marched through a coarse copy of the volume finds where each ray's alpha reaches the
// threshold, hence the eye fragments the stencil would reject (the saving) against the saturation
// passes (the cost). docs/MODEL.md "Early ray termination".
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <vector>

#include "scene/voxel_rows.h"
#include "vkvol/camera.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::plan {

// The volume's data values averaged over blocks of voxels, at most `max_cells` blocks per axis:
// enough to tell where rays saturate, small enough to march a few hundred rays in a millisecond.
// Averaging before the transfer function smooths thin opaque layers into thicker fainter ones;
// the estimate is a cost prediction, never a correctness one.
class CoarseVolume {
 public:
  static constexpr int kMaxCells = 48;
  static CoarseVolume average(const VoxelRows& volume, int max_cells = kMaxCells);

  bool empty() const { return means_.empty(); }
  // Trilinear between block centres, clamped at the edges; raw data values like Volume::value.
  double value(glm::dvec3 world) const;
  // The smallest block extent (world), the march's natural step.
  double cell_world() const { return std::min({cell_.x, cell_.y, cell_.z}); }

 private:
  glm::ivec3 dims_{0};
  glm::dvec3 first_centre_{0.0}, cell_{1.0};  // world centre of block (0,0,0) and block extent
  std::vector<float> means_;                  // x fastest
};

// Where and how the eye passes are drawn, from the slice plan.
struct EyeSlicing {
  const CameraMatrices& matrices;
  glm::dvec3 view_dir{0, 0, 1};  // the camera's, to orient unprojected rays
  glm::dvec3 axis{0, 0, 1};      // slice normal; eye passes draw in increasing dot(axis, p)
  double spacing_world = 0.0;    // between slice planes along `axis`
  Box draw_box;                  // every eye fragment lies in it
  int width = 0, height = 0;     // image
  int slices_drawn = 0;
  int interval = 1;              // drawn slices between saturation passes
};

struct TerminationEstimate {
  double footprint_pixels = 0.0;  // the saturation pass's rectangle
  double eye_fragments = 0.0;     // predicted eye-pass fragments with termination off
  double saved_fragments = 0.0;   // of those, the ones behind the pass that stops their pixel
  double saturated_rays = 0.0;    // fraction of the rays meeting visible material that saturate
  int first_saturated_slice = -1; // earliest drawn slice at which a ray saturates (−1: none)
  int saturation_passes = 0;      // as the schedule records them
  double saving = 0.0, cost = 0.0;  // in shaded eye fragments (termination_estimate.cpp)
  bool pays() const;
  double saved_fraction() const { return eye_fragments > 0.0 ? saved_fragments / eye_fragments : 0.0; }
};

// `needed_depth` is −ln(1 − A) for termination opacity A; `lit` picks the half-angle cost constants.
TerminationEstimate estimate_termination(const CoarseVolume& coarse, const TransferTable& table,
                                         const EyeSlicing& slicing, double needed_depth, bool lit);

}  // namespace vkvol::plan
