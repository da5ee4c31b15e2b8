#version 460
// Emission–absorption slice: classify the trilinear sample through the transfer table and emit
// premultiplied colour with the opacity of this slice's path length; pre-integrated, classify the
// slab between the samples half a path before and after it.
#extension GL_GOOGLE_include_directive : require
#include "slice_params.h"
#include "frame_constants.glsl"
#include "optics.glsl"
#include "preintegration.glsl"

layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 1) uniform sampler1D table_tex;
layout(set = 0, binding = 2, std140) uniform Params { SliceParams params; };
layout(set = 0, binding = 3) uniform sampler2D preint_tex;  // bound when kPreintegrated
#define VKVOL_CLIP params.clip
#include "clip.glsl"

layout(location = 0) in vec3 world;
layout(location = 0) out vec4 out_color;

void main() {
  if (outside_brick(world)) discard;
  vec3 tex = world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz;
  // Under perspective the ray crosses the gap between two planes at an angle: d / cos θ.
  vec3 ray = kPerspectiveEye ? normalize(world - params.eye_perspective.xyz) : params.axis_spacing.xyz;
  float path = params.axis_spacing.w / max(dot(ray, params.axis_spacing.xyz), 1e-4);
  float len = path * kept_fraction(world, ray, path);

  if (kPreintegrated) {
    vec3 half_step = ray * (0.5 * path) * params.world_to_texel_scale.xyz;
    float front = texture(volume_tex, tex - half_step).r;
    float back = texture(volume_tex, tex + half_step).r;
    out_color = preintegrated_slab(texture(preint_tex, vec2(front, back) * params.table_map.x + params.table_map.y), len);
    return;
  }
  float s = texture(volume_tex, tex).r;
  vec4 entry = texture(table_tex, s * params.table_map.x + params.table_map.y);  // (rgb, σ)
  float a = alpha_from_extinction(entry.a, len);
  out_color = vec4(entry.rgb * a, a);
}
