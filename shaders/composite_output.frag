#version 460
// Writes the eye buffer into an image the application owns: the frame composited over the
// background (premultiplied), the arithmetic EyeTarget::read does on the host.
layout(set = 0, binding = 0) uniform sampler2D eye_tex;
layout(push_constant) uniform Push { vec4 background; };
layout(location = 0) out vec4 out_color;

void main() {
  vec4 c = texelFetch(eye_tex, ivec2(gl_FragCoord.xy), 0);
  out_color = c + (1.0 - c.a) * background;
}
