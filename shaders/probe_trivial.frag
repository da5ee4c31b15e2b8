#version 460
// Throughput probe: the slice draws with no texture fetch at all, so only rasterization, the
// fragment launch and blending are timed (the ceiling of `vkvol bench`).
layout(location = 0) in vec3 world;
layout(location = 0) out vec4 out_color;

void main() { out_color = vec4(1.0 / 4096.0); }
