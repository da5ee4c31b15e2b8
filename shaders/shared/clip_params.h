// The half-spaces clipping keeps (crop box faces, then clip planes), shared by host and shaders
// (std140): dot(plane.xyz, p) + plane.w >= 0, unit normals so the value is a world distance.
#ifndef VKVOL_CLIP_PARAMS_H
#define VKVOL_CLIP_PARAMS_H
#include "host_device.h"

// Six crop box faces and RenderSettings::kMaxClipPlanes planes.
#define VKVOL_MAX_CLIP_HALF_SPACES 12

VKVOL_GPU_NAMESPACE_BEGIN

// How many apply is the fragment shaders' specialization constant 1 (shaders/include/clip.glsl).
struct ClipParams {
  vec4 planes[VKVOL_MAX_CLIP_HALF_SPACES];
  // A brick of a larger volume (specialization constant 5): the samples it takes, min <= p < max.
  vec4 brick_min;
  vec4 brick_max;
};

VKVOL_GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(vkvol::gpu::ClipParams) == (VKVOL_MAX_CLIP_HALF_SPACES + 2) * 16);
#endif
#endif
