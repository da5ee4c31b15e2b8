#version 460
// Throughput probe: one trilinear volume fetch per fragment, no transfer table, no light lookup.
#extension GL_GOOGLE_include_directive : require
#include "slice_params.h"

layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 2, std140) uniform Params { SliceParams params; };

layout(location = 0) in vec3 world;
layout(location = 0) out vec4 out_color;

void main() {
  float s = texture(volume_tex, world * params.world_to_texel_scale.xyz + params.world_to_texel_offset.xyz).r;
  out_color = vec4(s * (1.0 / 4096.0));  // small: the blend stays far from saturation
}
