// Bindings shared by the translucency eye and light passes.
#ifndef VKVOL_TRANSLUCENT_COMMON_GLSL
#define VKVOL_TRANSLUCENT_COMMON_GLSL
#include "translucent_params.h"
#include "frame_constants.glsl"
#include "optics.glsl"

layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 1) uniform sampler1D table_tex;      // (rgb, σ)
layout(set = 0, binding = 2, std140) uniform Params { TranslucentParams params; };
#define VKVOL_CLIP params.base.clip
#include "clip.glsl"
layout(set = 0, binding = 3) uniform sampler2D light_tex;      // current light buffer: 1 − (T_i rgb, T_d)
layout(set = 0, binding = 4) uniform sampler1D indirect_tex;   // (τ_i rgb, σ)
layout(set = 0, binding = 5) uniform sampler3D gradient_tex;   // (∇f, |∇f|); bound only with surfaces
// A brick's frame (vkvol/bricks.h): the transfer-table coordinate of every light-pass sample, each
// written by the brick that holds it; layer i for slice i. Its light passes read them
// (kLightSamples) instead of sampling a volume that holds only its own part.
layout(set = 0, binding = 6) uniform sampler2DArray light_samples;
layout(constant_id = 6) const bool kLightSamples = false;
// The physical indirect model (diffusion.glsl) instead of Kniss's hand-set one: a constant, not a
// uniform, since a CPU driver runs both sides of a branch for every fragment.
layout(constant_id = 7) const bool kPhysical = false;

// Whether light pass i samples the volume at p: where the texel's ray crosses the plane between
// the light's near and far planes, inside the grown box.
bool light_sample_inside(vec3 p, bool crosses) {
  return crosses && all(greaterThanEqual(p, params.grown_box_min.xyz)) && all(lessThanEqual(p, params.grown_box_max.xyz));
}

float table_coordinate(vec3 world) {
  vec3 tex = world * params.base.world_to_texel_scale.xyz + params.base.world_to_texel_offset.xyz;
  return texture(volume_tex, tex).r * params.base.table_map.x + params.base.table_map.y;
}

vec3 light_direction(vec3 world) {
  return kPointLight ? normalize(world - params.base.light_vector.xyz) : params.base.light_vector.xyz;
}

float slab_path(vec3 dir) {
  return params.base.half_axis_spacing.w / max(abs(dot(params.base.half_axis_spacing.xyz, dir)), 1e-4);
}

// The part of that path inside the clip half-spaces, as a length (clip.glsl).
float kept_path(vec3 world, vec3 dir) {
  float path = slab_path(dir);
  return path * kept_fraction(world, dir, path);
}

// The same along the light's direction l, whose slab path a directional light gives once.
float kept_light_path(vec3 world, vec3 l) {
  float path = kPointLight ? slab_path(l) : params.base.light_path.x;
  return path * kept_fraction(world, l, path);
}

// exp(−x) for each channel of an optical depth.
vec3 transmit(vec3 tau) { return exp(-max(tau, vec3(0.0))); }

#endif
