// Tight proxy geometry: the box around the part of the volume the transfer function makes visible.
// Slices clipped to it draw only fragments that can contribute, so empty space costs nothing.
//
// Exactness: a sample's σ comes from a trilinear blend of 8 voxels and a linear blend of two table
// entries. If every table entry a brick's value range can reach (with its neighbours) has σ = 0,
// every sample inside the brick's cells has σ = 0, emits nothing and attenuates nothing, so the
// image is unchanged when those cells are not drawn.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

#include "scene/voxel_rows.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"

namespace vkvol::slicing {

// Per brick of `kBrick`³ cells: the range of the data values of its (kBrick + 1)³ corner voxels
// (bricks share their boundary voxels, so each cell belongs to one brick).
struct BrickRanges {
  static constexpr int kBrick = 16;
  glm::ivec3 dims{0};        // bricks per axis
  glm::ivec3 voxels{0};      // the volume's dims
  Box bounds;                // the volume's box
  std::vector<float> min, max;  // data values, x fastest
  bool empty() const { return min.empty(); }
};

BrickRanges compute_brick_ranges(const VoxelRows& volume);

// The box (inside `ranges.bounds`) around every brick whose value range meets a table entry with
// σ > 0, grown by half a voxel to cover the GPU's coordinate rounding. `has_data` is false (and
// the box degenerate) when nothing is visible.
//
// `hull_bricks` are the world boxes (grown and clamped like `box`) of the visible bricks with an
// invisible or missing neighbour among their 26: the convex hull of a plane's cut through them
// contains the plane's cut through every visible brick (slicing/slice_region.h), because an
// extreme point of that cut lies on the visible set's surface, and interior bricks touch none of it.
struct DataBounds {
  Box box;
  bool has_data = false;
  std::uint64_t visible_bricks = 0, total_bricks = 0;
  std::vector<Box> hull_bricks;
  double brick_size_world = 0.0;  // the smallest extent of a brick's box before clamping
};
DataBounds tight_data_bounds(const BrickRanges& ranges, const TransferTable& table);

}  // namespace vkvol::slicing
