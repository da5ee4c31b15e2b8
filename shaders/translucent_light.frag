#version 460
// Light pass of translucency (Kniss et al. 2002, ping-pong blending): every texel of the next
// light buffer from the current one. Its light ray meets slice i at p; the indirect light is
// blurred (five taps whose per-axis variance is exactly this slice's share) and attenuated by τ_i,
// the direct light attenuated by σ and never blurred:
//   T_i' = Blur(T_i) · exp(−τ_i·Δ),   T_d' = T_d · exp(−σ·Δ),   Δ = d/|h·l|.
// The buffers hold A = 1 − T: faint attenuation near T = 1 is then a small number, which half
// floats keep (1 − 0.001 rounds to 1 in 16F, 0.001 does not). A' = A + (1 − A)·(1 − exp(−τΔ)).
#extension GL_GOOGLE_include_directive : require
#include "translucent_common.glsl"

layout(push_constant) uniform Push { LightSlicePush slice; };

layout(location = 0) out vec4 out_light;

void main() {
  vec2 texel = params.light_texel.xy;
  vec2 uv = gl_FragCoord.xy * texel;
  vec4 current = texture(light_tex, uv);  // (A_i rgb, A_d)

  // Five taps at ±a texels: weight w each, centre 1 − 4w, per-axis variance 2·w·a² = v.
  float v = params.light_texel.z;
  vec3 indirect = current.rgb;
  if (v > 0.0) {
    float a = max(1.0, ceil(sqrt(2.0 * v)));
    float w = v / (2.0 * a * a);
    vec3 sum = texture(light_tex, uv + vec2(a, 0.0) * texel).rgb + texture(light_tex, uv - vec2(a, 0.0) * texel).rgb +
               texture(light_tex, uv + vec2(0.0, a) * texel).rgb + texture(light_tex, uv - vec2(0.0, a) * texel).rgb;
    indirect = (1.0 - 4.0 * w) * current.rgb + w * sum;
  }

  // The texel's light ray and where it crosses this slice's plane.
  vec2 ndc = uv * 2.0 - 1.0;
  vec4 near_h = params.inv_light_view_proj * vec4(ndc, 0.0, 1.0);
  vec4 far_h = params.inv_light_view_proj * vec4(ndc, 1.0, 1.0);
  vec3 origin = near_h.xyz / near_h.w;
  vec3 dir = normalize(far_h.xyz / far_h.w - origin);
  float denom = dot(slice.plane.xyz, dir);
  float t = (slice.plane.w - dot(slice.plane.xyz, origin)) / (abs(denom) > 1e-8 ? denom : 1e-8);
  vec3 p = origin + t * dir;

  float direct = current.a;
  if (all(greaterThanEqual(p, params.grown_box_min.xyz)) && all(lessThanEqual(p, params.grown_box_max.xyz))) {
    float u = table_coordinate(p);
    float sigma = texture(table_tex, u).a;
    vec3 tau_i = texture(indirect_tex, u).rgb;
    float path = kept_path(p, dir);  // the light pass is full-screen: clipping happens here
    direct += (1.0 - direct) * alpha_from_extinction(sigma, path);
    indirect += (1.0 - indirect) * vec3(alpha_from_extinction(tau_i.r, path), alpha_from_extinction(tau_i.g, path),
                                        alpha_from_extinction(tau_i.b, path));
  }
  out_light = vec4(clamp(indirect, 0.0, 1.0), clamp(direct, 0.0, 1.0));
}
