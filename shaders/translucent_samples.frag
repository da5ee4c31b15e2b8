#version 460
// A brick's share of translucency's light samples (vkvol/bricks.h): where the texel's light ray
// meets slice i's plane inside the grown box, at a point the brick owns, the transfer-table
// coordinate the light pass samples there; every other texel keeps what layer i of the samples
// holds. So each brick, in any order, writes exactly its own samples, and the light passes of
// every brick's frame read the whole volume's.
#extension GL_GOOGLE_include_directive : require
#include "translucent_common.glsl"

layout(push_constant) uniform Push { LightSlicePush slice; };

layout(location = 0) noperspective in vec4 in_plane_point;  // translucent_light.vert
layout(location = 1) noperspective in vec2 in_plane_sides;
layout(location = 0) out float out_coordinate;

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec3 p = in_plane_point.xyz / in_plane_point.w;
  bool crosses = in_plane_sides.x * in_plane_sides.y <= 0.0;
  out_coordinate = light_sample_inside(p, crosses) && !outside_brick(p)
                       ? table_coordinate(p)
                       : texelFetch(light_samples, ivec3(texel, int(slice.layer.x)), 0).r;
}
