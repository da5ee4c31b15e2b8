// Per-frame parameters of half-angle slicing, shared by host and shaders (std140: vec4s only).
#ifndef VKVOL_HALF_ANGLE_PARAMS_H
#define VKVOL_HALF_ANGLE_PARAMS_H
#include "clip_params.h"

VKVOL_GPU_NAMESPACE_BEGIN

struct HalfAngleParams {
  mat4 view_proj;              // world → eye clip
  mat4 light_view_proj;        // world → light clip
  vec4 eye_perspective;        // xyz: eye (world); w: 1 perspective, 0 orthographic
  vec4 view_axis;              // xyz: central view direction (orthographic rays); w unused
  vec4 half_axis_spacing;      // xyz: unit slice axis h; w: slice spacing d along h (world)
  vec4 light_vector;           // xyz: direction the light travels, or its position; w: 1 point light
  vec4 light_radiance_phase_g; // rgb: colour·intensity (irradiance, or intensity for a point light); w: HG g
  vec4 world_to_texel_scale;   // xyz: volume texture coordinate = world · scale + offset
  vec4 world_to_texel_offset;
  vec4 table_map;              // x, y: transfer-table coordinate = sample · x + y
  vec4 surface;                // x: surface weight, y: gradient low, z: gradient high, w: shininess
  vec4 surface_specular;       // x: specular coefficient
  vec4 light_path;             // x: a directional light's path between two slice planes, d/|h·l|
  vec4 history_map;            // a brick's light history: window coordinate = light uv · xy + zw
  vec4 history_slice;          // x: the history's first slice
  ClipParams clip;
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::HalfAngleParams) == 2 * 64 + 13 * 16 + sizeof(vkvol::gpu::ClipParams));
#endif
#endif
