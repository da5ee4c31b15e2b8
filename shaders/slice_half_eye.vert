#version 460
// Slice polygons seen from the eye, for the eye passes of half-angle slicing and translucency.
// The light-clip position and the volume texture coordinate are affine in the world position, so
// the rasteriser's perspective-correct interpolation gives them exactly, and fragments (many per
// vertex) skip a matrix product and the texel mapping.
#extension GL_GOOGLE_include_directive : require
#include "half_angle_params.h"

layout(set = 0, binding = 2, std140) uniform Params { HalfAngleParams params; };

layout(location = 0) in vec3 in_world;
layout(location = 0) out vec3 out_world;
layout(location = 1) out vec4 out_light_clip;  // the light buffer's projection of the position
layout(location = 2) out vec3 out_texel;       // volume texture coordinate
layout(location = 3) flat out int out_slice;   // the slice (the draw's first instance), for a light history

void main() {
  out_world = in_world;
  out_light_clip = params.light_view_proj * vec4(in_world, 1.0);
  out_texel = in_world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz;
  out_slice = gl_InstanceIndex;
  gl_Position = params.view_proj * vec4(in_world, 1.0);
}
