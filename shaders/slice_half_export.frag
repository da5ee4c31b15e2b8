#version 460
// A brick's light history (vkvol/bricks.h): before slice i's light pass, the light buffer's value
// at every texel whose slice-i sample this brick takes, written into the history's layer i; the
// texels other bricks take stay 0 there, so the bricks' histories add up to the whole light.
#extension GL_GOOGLE_include_directive : require
#include "half_angle_common.glsl"

layout(location = 0) in vec3 world;
layout(location = 1) in vec3 texel;  // slice_light.vert
layout(location = 0) out vec4 out_light;

void main() {
  if (outside_brick(world)) discard;
  out_light = vec4(texelFetch(light_tex, ivec2(gl_FragCoord.xy), 0).r);
}
