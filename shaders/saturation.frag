#version 460
// Saturation pass of early ray termination: pixels whose accumulated alpha reached the threshold
// survive and the pipeline's stencil op marks them; the others are discarded (mask unchanged).
layout(set = 0, binding = 0) uniform sampler2D eye_tex;
layout(push_constant) uniform Push { float threshold; };

void main() {
  if (texelFetch(eye_tex, ivec2(gl_FragCoord.xy), 0).a < threshold) discard;
}
