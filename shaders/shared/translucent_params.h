// Per-frame parameters of the translucency technique, shared by host and shaders (std140).
// The half-angle block comes first, so the half-angle eye vertex shader serves both techniques.
#ifndef VKVOL_TRANSLUCENT_PARAMS_H
#define VKVOL_TRANSLUCENT_PARAMS_H
#include "half_angle_params.h"

VKVOL_GPU_NAMESPACE_BEGIN

struct TranslucentParams {
  HalfAngleParams base;
  mat4 inv_light_view_proj;   // light clip → world, for the light pass's per-texel rays
  vec4 grown_box_min;         // xyz: the box grown by a light texel (see half_angle.cpp); w: unused
  vec4 grown_box_max;
  vec4 blur_taps;             // x: the blur's outer tap weight, y: their offset in texels (the physical
                              // model: its distance, fractional); z unused; w: the physical model's
                              // escape rate outside the medium
};

// The light pass's slice plane, per slice: dot(normal, p) = offset.
struct LightSlicePush {
  vec4 plane;  // xyz: unit slice axis h; w: offset
  vec4 layer;  // x: the slice's index, its layer of a brick frame's light samples; yzw unused
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::TranslucentParams) == sizeof(vkvol::gpu::HalfAngleParams) + 64 + 3 * 16);
static_assert(sizeof(vkvol::gpu::LightSlicePush) == 32);
#endif
#endif
