// Bindings and helpers shared by the half-angle eye and light passes.
#ifndef VKVOL_HALF_ANGLE_COMMON_GLSL
#define VKVOL_HALF_ANGLE_COMMON_GLSL
#include "half_angle_params.h"
#include "frame_constants.glsl"
#include "optics.glsl"
#include "preintegration.glsl"

layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 1) uniform sampler1D table_tex;
layout(set = 0, binding = 2, std140) uniform Params { HalfAngleParams params; };
#define VKVOL_CLIP params.clip
#include "clip.glsl"
layout(set = 0, binding = 3) uniform sampler2D light_tex;  // eye pass only
layout(set = 0, binding = 4) uniform sampler3D gradient_tex;  // (∇f, |∇f|); eye pass, bound only with surfaces
layout(set = 0, binding = 5) uniform sampler2D preint_tex;     // bound when kPreintegrated
// A brick's eye passes with the light history (vkvol/bricks.h): layer i is the light buffer every
// brick's light passes left before slice i, so lookups at inner faces read the neighbours' light.
layout(set = 0, binding = 6) uniform sampler2DArray light_history;
layout(constant_id = 6) const bool kLightHistory = false;

// (rgb reflective colour, σ extinction per world unit) at a volume texture coordinate, or at a
// world position.
vec4 classify_texel(vec3 texel) {
  return texture(table_tex, texture(volume_tex, texel).r * params.table_map.x + params.table_map.y);
}
vec4 classify(vec3 world) {
  return classify_texel(world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz);
}

// ((σc)‾, σ̄) of the slab of length `path` along `dir` centred at `world` (preintegration.glsl).
vec4 classify_slab(vec3 world, vec3 dir, float path) {
  vec3 tex = world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz;
  vec3 half_step = dir * (0.5 * path) * params.world_to_texel_scale.xyz;
  float front = texture(volume_tex, tex - half_step).r;
  float back = texture(volume_tex, tex + half_step).r;
  return texture(preint_tex, vec2(front, back) * params.table_map.x + params.table_map.y);
}

// Unit direction light travels at `world`.
vec3 light_direction(vec3 world) {
  return kPointLight ? normalize(world - params.light_vector.xyz) : params.light_vector.xyz;
}

// Path length of a ray along `dir` between two slice planes d apart: d / |h·dir|.
float slab_path(vec3 dir) {
  return params.half_axis_spacing.w / max(abs(dot(params.half_axis_spacing.xyz, dir)), 1e-4);
}

// The part of that path inside the clip half-spaces, as a length (clip.glsl).
float kept_path(vec3 world, vec3 dir) {
  float path = slab_path(dir);
  return path * kept_fraction(world, dir, path);
}

// The same along the light's direction l, whose slab path a directional light gives once.
float light_slab_path(vec3 l) { return kPointLight ? slab_path(l) : params.light_path.x; }
float kept_light_path(vec3 world, vec3 l) {
  float path = light_slab_path(l);
  return path * kept_fraction(world, l, path);
}

#endif
