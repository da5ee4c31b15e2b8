#version 460
// Eye pass of translucency: C = g·((1 − S)·p(θ) + S·f_s) (Kniss et al. 2002 eq. 4), lit by
//   L = L0 · max(T_d, T_i)   per channel
// where T_d is the direct and T_i the blurred, chromatic indirect transmittance that reached this
// slice, each times half of this slice's own attenuation (the slab is lit at its midpoint).
// max() keeps L ≤ L0 (no energy from nowhere) and reduces to the shadow term when τ_i = τ.
// The physical model instead adds the diffuse fluence, scattered isotropically:
//   L = L0 · (shading·T_d + (φ_m + K(B − 1)·T_d)/4π)   (diffusion.glsl; the buffer holds φ_m).
#extension GL_GOOGLE_include_directive : require
#include "translucent_common.glsl"
#include "diffusion.glsl"
#include "surface.glsl"

layout(constant_id = 0) const bool kSurface = false;  // off: no gradient fetch, S = 0

layout(location = 0) in vec3 world;
layout(location = 1) in vec4 light_clip;  // slice_half_eye.vert
layout(location = 2) in vec3 texel;
layout(location = 0) out vec4 out_color;

const float kInvFourPi = 0.07957747154594767;

float phase(float cos_theta, float g) {
  float denom = 1.0 + g * g - 2.0 * g * cos_theta;
  return kInvFourPi * (1.0 - g * g) / (denom * sqrt(denom));
}

void main() {
  if (outside_brick(world)) discard;
  float u = texture(volume_tex, texel).r * params.base.table_map.x + params.base.table_map.y;
  vec4 entry = texture(table_tex, u);
  float sigma = entry.a;
  vec3 eye_dir = kPerspectiveEye ? normalize(world - params.base.eye_perspective.xyz)
                                                     : params.base.view_axis.xyz;
  float a = alpha_from_extinction(sigma, kept_path(world, eye_dir));

  vec3 l = light_direction(world);
  vec4 attenuation = texture(light_tex, light_clip.xy / light_clip.w * 0.5 + 0.5);  // 1 − T
  float half_path = 0.5 * kept_light_path(world, l);
  float arriving = clamp(1.0 - attenuation.a, 0.0, 1.0);  // T_d at the slab's front
  float direct = arriving * exp(-sigma * half_path);
  float g = params.base.light_radiance_phase_g.w;
  float shading = phase(dot(l, -eye_dir), g);
  if (kSurface) {
    shading = surface_shading(shading, texture(gradient_tex, texel), l, eye_dir, params.base.surface,
                              params.base.surface_specular.x);
  }
  vec3 lit;  // L / L0, times the shading
  if (kPhysical) {
    vec3 x = diffusion_ratio(entry.rgb, g);
    vec3 fluence = max(attenuation.rgb, 0.0) * transmit(sigma * x * half_path) +
                   sigma * diffusion_source(entry.rgb, x, g) * arriving * diffusion_step_source(sigma, sigma * x, half_path);
    lit = shading * direct + kInvFourPi * max(fluence + diffusion_boundary(entry.rgb, x, g) * direct, 0.0);
  } else {
    vec3 tau_i = texture(indirect_tex, u).rgb;
    vec3 indirect = clamp(1.0 - attenuation.rgb, 0.0, 1.0) * transmit(tau_i * half_path);
    lit = shading * max(vec3(direct), indirect);
  }
  vec3 radiance = params.base.light_radiance_phase_g.rgb * lit;
  if (kPointLight) {
    vec3 to_light = params.base.light_vector.xyz - world;
    radiance /= max(dot(to_light, to_light), 1e-12);
  }
  out_color = vec4(a * entry.rgb * radiance, a);
}
