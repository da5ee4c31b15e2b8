// Per-frame parameters of the translucency technique, shared by host and shaders (std140).
// The half-angle block comes first, so the half-angle eye vertex shader serves both techniques.
#ifndef VKVOL_TRANSLUCENT_PARAMS_H
#define VKVOL_TRANSLUCENT_PARAMS_H
#include "half_angle_params.h"

// Six crop box faces and RenderSettings::kMaxClipPlanes planes.
#define VKVOL_MAX_CLIP_HALF_SPACES 12

VKVOL_GPU_NAMESPACE_BEGIN

struct TranslucentParams {
  HalfAngleParams base;
  mat4 inv_light_view_proj;   // light clip → world, for the light pass's per-texel rays
  vec4 grown_box_min;         // xyz: the box grown by a light texel (see half_angle.cpp); w: unused
  vec4 grown_box_max;
  vec4 light_texel;           // xy: 1/light buffer size; z: per-slice blur variance (light texels², per axis)
  vec4 surface;               // x: weight, y: gradient low, z: gradient high, w: shininess
  vec4 surface_specular;      // x: specular coefficient
  // The half-spaces clipping keeps (crop box faces, then clip planes): dot(xyz, p) + w >= 0. The
  // light pass is full-screen, so it tests each texel's point; the eye polygons are cut already.
  vec4 clip_planes[VKVOL_MAX_CLIP_HALF_SPACES];
  vec4 clip_count;            // x: how many of clip_planes apply
};

// The light pass's slice plane, per slice: dot(normal, p) = offset.
struct LightSlicePush {
  vec4 plane;  // xyz: unit slice axis h; w: offset
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::TranslucentParams) ==
              sizeof(vkvol::gpu::HalfAngleParams) + 64 + (6 + VKVOL_MAX_CLIP_HALF_SPACES) * 16);
static_assert(sizeof(vkvol::gpu::LightSlicePush) == 16);
#endif
#endif
