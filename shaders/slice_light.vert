#version 460
// Slice polygons seen from the light, for the light-buffer pass of half-angle slicing (the texture
// coordinate interpolated, as in slice_half_eye.vert).
#extension GL_GOOGLE_include_directive : require
#include "half_angle_params.h"

layout(set = 0, binding = 2, std140) uniform Params { HalfAngleParams params; };

layout(location = 0) in vec3 in_world;
layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_texel;

void main() {
  out_world = in_world;
  out_texel = in_world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz;
  gl_Position = params.light_view_proj * vec4(in_world, 1.0);
}
