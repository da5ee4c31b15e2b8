// Per-frame parameters of the slice techniques, shared by host and shaders (std140: vec4s only).
#ifndef VKVOL_SLICE_PARAMS_H
#define VKVOL_SLICE_PARAMS_H
#include "clip_params.h"

VKVOL_GPU_NAMESPACE_BEGIN

struct SliceParams {
  mat4 view_proj;            // world → clip
  vec4 eye_perspective;      // xyz: eye (world); w: 1 perspective, 0 orthographic
  vec4 axis_spacing;         // xyz: unit slice axis (view direction); w: slice spacing (world)
  vec4 world_to_texel_scale; // xyz: texture coordinate = world · scale + offset
  vec4 world_to_texel_offset;
  vec4 table_map;            // x, y: transfer-table coordinate = sample · x + y
  ClipParams clip;
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::SliceParams) == 64 + 5 * 16 + sizeof(vkvol::gpu::ClipParams));
#endif
#endif
