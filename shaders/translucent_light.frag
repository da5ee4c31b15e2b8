#version 460
// Light pass of translucency (Kniss et al. 2002, ping-pong blending): every texel of the next
// light buffer from the current one. Its light ray meets slice i at p; the indirect light is
// blurred (five taps whose per-axis variance is exactly this slice's share) and attenuated by τ_i,
// the direct light attenuated by σ and never blurred:
//   T_i' = Blur(T_i) · exp(−τ_i·Δ),   T_d' = T_d · exp(−σ·Δ),   Δ = d/|h·l|.
// The buffers hold A = 1 − T: faint attenuation near T = 1 is then a small number, which half
// floats keep (1 − 0.001 rounds to 1 in 16F, 0.001 does not). A' = A + (1 − A)·(1 − exp(−τΔ)).
//
// The physical model (kPhysical) keeps the marched diffuse fluence φ_m in rgb
// instead (0 before the medium, so the buffers clear alike): blurred, then
//   φ_m' = φ_m·exp(−σ_tr·Δ) + σ·S·T_d·∫_0^Δ e^{−σs}·e^{−σ_tr(Δ−s)} ds   (diffusion.glsl),
// and where σ = 0 decaying at the escape rate params.blur_taps.w: diffuse light leaving the medium.
#extension GL_GOOGLE_include_directive : require
#include "translucent_common.glsl"
#include "diffusion.glsl"

layout(push_constant) uniform Push { LightSlicePush slice; };
// Texels whose ray cannot meet the slice inside the grown box (around the plan's footprint of the
// slice): the same pass with no medium, blur and escape only. A constant, so no fragment pays for
// the sampling code it skips (a CPU driver runs both sides of a branch).
layout(constant_id = 0) const bool kBlurOnly = false;

layout(location = 0) noperspective in vec4 in_plane_point;  // translucent_light.vert
layout(location = 1) noperspective in vec2 in_plane_sides;
layout(location = 0) out vec4 out_light;

void main() {
  // Texels are read at their centres, so fetches need no filtering; borders clamp, as the
  // sampler's edge mode would.
  ivec2 texel = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(light_tex, 0) - 1;
  vec4 current = texelFetch(light_tex, texel, 0);  // (A_i rgb, A_d)

  // Five taps at ±a texels: weight w each, centre 1 − 4w, per-axis variance 2·w·a² (the
  // plan's per-slice variance).
  float w = params.blur_taps.x;
  vec3 indirect = current.rgb;
  if (w > 0.0 && kPhysical) {
    // Fractional offsets, filtered: the physical model's wide blurs (frame_plan.h).
    vec2 size = vec2(textureSize(light_tex, 0));
    vec2 centre = (vec2(texel) + 0.5) / size;
    float d = params.blur_taps.y;
    vec3 sum = texture(light_tex, centre + vec2(d, 0.0) / size).rgb + texture(light_tex, centre - vec2(d, 0.0) / size).rgb +
               texture(light_tex, centre + vec2(0.0, d) / size).rgb + texture(light_tex, centre - vec2(0.0, d) / size).rgb;
    indirect = (1.0 - 4.0 * w) * current.rgb + w * sum;
  } else if (w > 0.0) {
    int a = int(params.blur_taps.y);
    vec3 sum = texelFetch(light_tex, ivec2(min(texel.x + a, last.x), texel.y), 0).rgb +
               texelFetch(light_tex, ivec2(max(texel.x - a, 0), texel.y), 0).rgb +
               texelFetch(light_tex, ivec2(texel.x, min(texel.y + a, last.y)), 0).rgb +
               texelFetch(light_tex, ivec2(texel.x, max(texel.y - a, 0)), 0).rgb;
    indirect = (1.0 - 4.0 * w) * current.rgb + w * sum;
  }

  // Where this texel's light ray crosses the slice's plane, if it does between the light's near
  // and far planes. A ray parallel to the plane (w = 0) gives an infinite point, which the box
  // test rejects.
  vec3 p = in_plane_point.xyz / in_plane_point.w;
  float direct = current.a;
  bool crosses = in_plane_sides.x * in_plane_sides.y <= 0.0;
  if (!kBlurOnly && light_sample_inside(p, crosses)) {
    vec3 dir = light_direction(p);
    float u = kLightSamples ? texelFetch(light_samples, ivec3(texel, int(slice.layer.x)), 0).r : table_coordinate(p);
    // (τ_i rgb, σ), or for the physical model (albedo rgb, σ): one fetch either way.
    vec4 extinction = kPhysical ? texture(table_tex, u) : texture(indirect_tex, u);
    float sigma = extinction.a;
    vec3 tau_i = extinction.rgb;
    float path = kept_light_path(p, dir);  // the light pass is full-screen: clipping happens here
    if (kPhysical) {
      vec3 albedo = extinction.rgb;
      float g = params.base.light_radiance_phase_g.w;
      vec3 x = diffusion_ratio(albedo, g);
      indirect = sigma > 0.0 ? indirect * transmit(sigma * x * path) +
                                   sigma * diffusion_source(albedo, x, g) * (1.0 - direct) *
                                       diffusion_step_source(sigma, sigma * x, path)
                             : indirect * exp(-params.blur_taps.w * path);
    } else {
      indirect += (1.0 - indirect) * vec3(alpha_from_extinction(tau_i.r, path), alpha_from_extinction(tau_i.g, path),
                                          alpha_from_extinction(tau_i.b, path));
    }
    direct += (1.0 - direct) * alpha_from_extinction(sigma, path);
  } else if (kPhysical) {
    // Outside the (grown) data box σ = 0 too: the light leaving the medium decays there alike, over
    // the slab's path (a point light's ray may miss the plane: its slab spacing, the shortest path).
    indirect *= exp(-params.blur_taps.w * (kPointLight ? params.base.half_axis_spacing.w : params.base.light_path.x));
  }
  out_light = vec4(kPhysical ? max(indirect, 0.0) : clamp(indirect, 0.0, 1.0), clamp(direct, 0.0, 1.0));
}
