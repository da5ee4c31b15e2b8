#version 460
// Light pass: the slice's opacity along the light's path, accumulated into the light buffer
// (blend: dst += (1 − dst)·src per channel, i.e. the light buffer holds 1 − T_light).
#extension GL_GOOGLE_include_directive : require
#include "half_angle_common.glsl"

layout(location = 0) in vec3 world;
layout(location = 1) in vec3 texel;  // slice_light.vert
layout(location = 0) out vec4 out_opacity;

void main() {
  if (outside_brick(world)) discard;
  vec3 l = light_direction(world);
  // Pre-integrated: the slab's mean σ along the light's own path through it.
  float sigma = kPreintegrated ? classify_slab(world, l, light_slab_path(l)).a : classify_texel(texel).a;
  out_opacity = vec4(alpha_from_extinction(sigma, kept_light_path(world, l)));
}
