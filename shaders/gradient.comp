#version 460
// Gradient of the data value by central differences in world units (one-sided at the faces),
// respecting anisotropic spacing: (∂f/∂x, ∂f/∂y, ∂f/∂z, |∇f|) per voxel.
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(set = 0, binding = 0) uniform sampler3D volume_tex;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image3D gradient_img;

layout(push_constant) uniform Push {
  vec4 inv_spacing;   // xyz: 1 / voxel spacing (world)
  vec4 value_map;     // x, y: data value = sample · x + y
} push;

float value_at(ivec3 p) {
  ivec3 dims = textureSize(volume_tex, 0);
  return texelFetch(volume_tex, clamp(p, ivec3(0), dims - 1), 0).r * push.value_map.x + push.value_map.y;
}

void main() {
  ivec3 dims = textureSize(volume_tex, 0);
  ivec3 p = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(p, dims))) return;
  vec3 g;
  for (int a = 0; a < 3; ++a) {
    ivec3 e = ivec3(0);
    e[a] = 1;
    ivec3 lo = p - e, hi = p + e;
    // Central difference inside, one-sided at the faces; a flat axis (one voxel) has none.
    float span = float(min(hi[a], dims[a] - 1) - max(lo[a], 0));
    g[a] = span > 0.0 ? (value_at(hi) - value_at(lo)) / span * push.inv_spacing[a] : 0.0;
  }
  imageStore(gradient_img, p, vec4(g, length(g)));
}
