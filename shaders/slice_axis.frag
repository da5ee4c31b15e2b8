#version 460
// Emission–absorption on one voxel plane of an axis-aligned stack: bilinear sample within the
// plane's own layer (never between layers), classified through the transfer table, with the
// opacity of the ray's path through the plane's slab.
#extension GL_GOOGLE_include_directive : require
#include "axis_slice_params.h"
#include "frame_constants.glsl"
#include "optics.glsl"

layout(set = 0, binding = 0) uniform sampler2DArray stack_tex;
layout(set = 0, binding = 1) uniform sampler1D table_tex;
layout(set = 0, binding = 2, std140) uniform Params { AxisSliceParams params; };
#define VKVOL_CLIP params.clip
#include "clip.glsl"

layout(location = 0) in vec3 world;
layout(location = 0) out vec4 out_color;

void main() {
  vec3 axis = params.axis_half_slab.xyz;
  float along = dot(world, axis);
  // The rectangle lies on the plane, so this is the plane's index up to rounding.
  float layer = round(along * params.layer_map.x + params.layer_map.y);
  vec2 uv = vec2(dot(world, params.u_map.xyz) + params.u_map.w, dot(world, params.v_map.xyz) + params.v_map.w);
  float s = texture(stack_tex, vec3(uv, layer)).r;
  vec4 entry = texture(table_tex, s * params.table_map.x + params.table_map.y);  // (rgb, σ)

  // Slab around the plane, clipped to the box: the end planes stand for half a slab.
  float h = params.axis_half_slab.w;
  float slab = min(along + h, params.layer_map.w) - max(along - h, params.layer_map.z);
  // The ray crosses the slab at angle φ to the stack axis: path = slab / |cos φ|, per fragment
  // under perspective. |cos φ| ≥ 1/√3 on the central ray; the clamp only guards grazing rays.
  vec3 ray = kPerspectiveEye ? normalize(world - params.eye_perspective.xyz) : params.view_dir.xyz;
  float path = max(slab, 0.0) / max(abs(dot(ray, axis)), 1e-4);

  float a = alpha_from_extinction(entry.a, path * kept_fraction(world, ray, path));
  out_color = vec4(entry.rgb * a, a);
}
