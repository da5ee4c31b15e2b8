// Per-frame parameters of axis-aligned slicing, shared by host and shaders (std140: vec4s only).
// Coordinates along the stack axis and in its layers are dot products with per-axis vectors, so
// one shader serves all three stacks.
#ifndef VKVOL_AXIS_SLICE_PARAMS_H
#define VKVOL_AXIS_SLICE_PARAMS_H
#include "clip_params.h"

VKVOL_GPU_NAMESPACE_BEGIN

struct AxisSliceParams {
  mat4 view_proj;          // world → clip
  vec4 eye_perspective;    // xyz: eye (world); w: 1 perspective, 0 orthographic
  vec4 view_dir;           // xyz: unit view direction (the ray of every pixel when orthographic)
  vec4 axis_half_slab;     // xyz: unit stack axis e_a; w: half the slab width, stride·spacing/2
  vec4 layer_map;          // layer = dot(world, e_a)·x + y; z, w: the box's range along e_a
  vec4 u_map;              // texture u = dot(world, xyz) + w
  vec4 v_map;              // texture v = dot(world, xyz) + w
  vec4 table_map;          // x, y: transfer-table coordinate = sample · x + y
  ClipParams clip;
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::AxisSliceParams) == 64 + 7 * 16 + sizeof(vkvol::gpu::ClipParams));
#endif
#endif
