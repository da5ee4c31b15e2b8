#include "reference/reference_renderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "reference/eye_ray.h"
#include "reference/light_transmittance.h"
#include "reference/majorant_grid.h"
#include "reference/phase_function.h"
#include "reference/pixel_rows.h"
#include "reference/sharp_steps.h"
#include "reference/translucent_light_field.h"
#include "scene/diffusion.h"
#include "scene/frame_validation.h"

namespace vkvol {
namespace reference {

namespace {

// A ray may take at most this many steps across the box's diagonal; smaller steps are refused
// as a caller error rather than left to run for hours.
constexpr double kMaxStepsPerRay = 1e7;
// Transmittance below which the rest of a ray cannot change any channel by more than this.
constexpr double kOpaqueTransmittance = 1e-14;

struct Setup {
  MediumRegion region;  // the box and the clip half-spaces
  CameraMatrices matrices;
  TransferTable table;
  double step_world = 0.0;
  int threads = 1;
  glm::dvec4 background{0.0};  // premultiplied
  // Single scattering (half-angle); empty for emission–absorption.
  struct Lighting {
    Light light;
    glm::dvec3 radiance;  // colour · intensity
    double phase_g;
    std::optional<TransmittanceGrid> transmittance;        // half-angle
    std::optional<TranslucentLightField> translucent;      // translucency
    bool physical = false;                                 // its physical indirect model
    SurfaceShading surface;
  };
  std::optional<Lighting> lighting;
};

constexpr double kPi = 3.14159265358979323846;

// World size of one image pixel at the box's centre: the finest detail the image can show there.
double pixel_world(const Camera& camera, const Box& box, int height) {
  const double view_height =
      camera.projection == Projection::Orthographic
          ? camera.ortho_height
          : 2.0 * glm::length(box.center() - camera.position) * std::tan(glm::radians(camera.fov_y_deg) * 0.5);
  return view_height / double(std::max(height, 1));
}

// Central-difference gradient of the data at voxel (i, j, k) in world units, one-sided at faces.
glm::dvec3 voxel_gradient(const Volume& volume, int i, int j, int k) {
  const glm::ivec3 d = volume.dims();
  const glm::ivec3 p(i, j, k);
  glm::dvec3 g(0.0);
  for (int a = 0; a < 3; ++a) {
    glm::ivec3 lo = p, hi = p;
    lo[a] = std::max(p[a] - 1, 0);
    hi[a] = std::min(p[a] + 1, d[a] - 1);
    if (hi[a] > lo[a])
      g[a] = (volume.value(hi.x, hi.y, hi.z) - volume.value(lo.x, lo.y, lo.z)) / ((hi[a] - lo[a]) * volume.spacing()[a]);
  }
  return g;
}

// Trilinear interpolation of the voxel gradients: what a filtered fetch of the gradient volume
// returns. `magnitude` interpolates |∇f| the same way (it is stored per voxel, not recomputed).
void sample_gradient(const Volume& volume, glm::dvec3 world, glm::dvec3& gradient, double& magnitude) {
  const glm::dvec3 v = volume.world_to_voxel(world);
  const glm::ivec3 d = volume.dims();
  int i0[3], i1[3];
  double c[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(v[a], 0.0, double(d[a] - 1));
    const double f = std::floor(x);
    i0[a] = int(f);
    i1[a] = std::min(i0[a] + 1, d[a] - 1);
    c[a] = x - f;
  }
  gradient = glm::dvec3(0.0);
  magnitude = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int i = (corner & 1) ? i1[0] : i0[0], j = (corner & 2) ? i1[1] : i0[1], k = (corner & 4) ? i1[2] : i0[2];
    const double w = ((corner & 1) ? c[0] : 1 - c[0]) * ((corner & 2) ? c[1] : 1 - c[1]) * ((corner & 4) ? c[2] : 1 - c[2]);
    const glm::dvec3 g = voxel_gradient(volume, i, j, k);
    gradient += w * g;
    magnitude += w * glm::length(g);
  }
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Kniss 2002 eq. 4 without g: (1 − S)·phase + S·f_s, with f_s normalised two-sided Blinn–Phong.
double surface_shading(const Volume& volume, const SurfaceShading& surface, glm::dvec3 p, glm::dvec3 l,
                       glm::dvec3 view_dir, double phase) {
  glm::dvec3 gradient;
  double magnitude;
  sample_gradient(volume, p, gradient, magnitude);
  const double ramp = surface.gradient_high > surface.gradient_low
                          ? smoothstep(surface.gradient_low, surface.gradient_high, magnitude)
                          : (magnitude >= surface.gradient_low ? 1.0 : 0.0);
  const double s = surface.weight * ramp;
  const glm::dvec3 n = magnitude > 0.0 ? gradient / magnitude : glm::dvec3(0.0);
  const glm::dvec3 to_light = -l, to_eye = -view_dir;
  const double diffuse = std::abs(glm::dot(n, to_light)) / kPi;
  const double specular = surface.specular * (surface.shininess + 8.0) / (8.0 * kPi) *
                          std::pow(std::abs(glm::dot(n, glm::normalize(to_light + to_eye))), surface.shininess);
  return (1.0 - s) * phase + s * (diffuse + specular);
}

Result<Setup> prepare(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                      std::span<const Light> lights, const RenderSettings& settings,
                      const ReferenceOptions& options) {
  const glm::ivec3 dims = volume.dims();
  if (dims.x < 1 || dims.y < 1 || dims.z < 1 || volume.voxel_count() == 0)
    return make_error(ErrorCode::InvalidArgument, "render_reference: the volume is empty");
  VKVOL_TRY(validate_frame(volume.bounds(), tf, camera, lights, settings));
  const glm::dvec4 bg = settings.background;

  if (options.refinement < 0 || options.refinement > 4)
    return make_error(ErrorCode::InvalidArgument, "render_reference: refinement must be in [0, 4]");
  const double finer = double(1 << options.refinement);
  const glm::dvec3 spacing = volume.spacing();
  const double step = (options.step_world == 0.0 ? 0.25 * std::min({spacing.x, spacing.y, spacing.z})
                                                  : options.step_world) / finer;
  if (!(step > 0.0) || !std::isfinite(step))
    return make_error(ErrorCode::InvalidArgument,
                      "render_reference: step_world must be finite and >= 0 (0: automatic)");
  Setup s;
  s.region = {volume.bounds(), settings.clip_half_spaces()};
  if (s.region.box.diagonal() / step > kMaxStepsPerRay)
    return make_error(ErrorCode::InvalidArgument,
                      "render_reference: step_world " + std::to_string(step) +
                          " needs more than 1e7 steps across the volume");
  if (options.threads < 0)
    return make_error(ErrorCode::InvalidArgument, "render_reference: threads must be >= 0");

  s.step_world = step;
  s.matrices = camera_matrices(camera, s.region.box, double(settings.width) / double(settings.height));
  s.table = tf.bake(volume.value_min(), volume.value_max());  // the call the GPU path makes
  if (s.table.entries.empty())
    return make_error(ErrorCode::Internal, "render_reference: the transfer table is empty");
  const unsigned hw =
      options.threads > 0 ? unsigned(options.threads) : std::thread::hardware_concurrency();
  s.threads = int(std::clamp(hw, 1u, unsigned(settings.height)));
  s.background = glm::dvec4(glm::dvec3(bg) * bg.a, bg.a);
  if (settings.technique == Technique::HalfAngle || settings.technique == Technique::Translucent) {
    if (lights.size() != 1)
      return make_error(ErrorCode::InvalidArgument, std::string("render_reference: ") + to_string(settings.technique) +
                                                        " needs exactly one light (got " + std::to_string(lights.size()) + ")");
    const Light& light = lights[0];
    const double light_step = options.light_step_world > 0.0 ? options.light_step_world / finer : step;
    s.lighting = Setup::Lighting{light, light.color * light.intensity, settings.phase_g, {}, {},
                                 tf.indirect.model == IndirectModel::Physical, tf.surface};
    if (settings.technique == Technique::HalfAngle) {
      const MajorantGrid majorants = MajorantGrid::build(volume, s.table);
      const int rays = options.light_rays > 0
                           ? std::min(int(options.light_rays * finer), TransmittanceGrid::kMaxRays)
                           : TransmittanceGrid::rays_for(volume, majorants, light,
                                                         pixel_world(camera, s.region.box, settings.height),
                                                         light_step, finer);
      s.lighting->transmittance =
          TransmittanceGrid::build(volume, s.table, s.region, majorants, light, rays, light_step, s.threads);
      if (options.on_light_grid) options.on_light_grid(rays, s.lighting->transmittance->stored_values());
    } else {
      if (light.type != LightType::Directional)
        return make_error(ErrorCode::Unsupported, "render_reference: translucency is implemented for directional lights only");
      const int rays = options.light_rays > 0 ? options.light_rays : TransmittanceGrid::kMinRays;
      s.lighting->translucent =
          TranslucentLightField::build(volume, s.table, s.region, tf.indirect, settings.phase_g, light, rays, light_step);
      if (options.on_light_grid) options.on_light_grid(rays, s.lighting->translucent->stored_values());
    }
  }
  return s;
}

// Premultiplied colour of pixel (x, y) over the background, along its eye segment
// (reference/eye_ray.h).
glm::dvec4 shade_pixel(const Volume& volume, const Setup& s, int x, int y, int width, int height) {
  const std::optional<EyeSegment> segment = eye_segment(s.matrices.inv_view_proj, s.region, x, y, width, height);
  if (!segment) return s.background;
  const glm::dvec3 p0 = segment->origin, dir = segment->direction;
  const double t0 = segment->t0, t1 = segment->t1;

  // Front to back: C += T·α·c, T *= 1 − α (emission–absorption, α = 1 − exp(−σh)), midpoint
  // samples, the last step shortened to end exactly at the exit point, and a step across which
  // the transfer function turns sharply split into substeps (reference/sharp_steps.h).
  const double h = s.step_world;
  glm::dvec3 color(0.0);
  double transmittance = 1.0;
  auto classify = [&](double t) { return s.table.lookup(volume.sample_voxel(volume.world_to_voxel(p0 + dir * t))); };
  auto middle_of = [&](double step_start) { return classify(0.5 * (step_start + std::min(step_start + h, t1))); };
  double before = 0.0;  // σ at the previous step's midpoint
  glm::dvec4 middle = middle_of(t0);
  for (long long i = 0;; ++i) {
    const double step_start = t0 + double(i) * h;
    if (step_start >= t1) break;
    const double step_end = std::min(step_start + h, t1);
    const glm::dvec4 next = step_end < t1 ? middle_of(step_end) : glm::dvec4(0.0);
    const int n = substeps(step_end - step_start, i > 0 ? before : middle.a, middle.a, step_end < t1 ? next.a : middle.a);
    for (int sub = 0; sub < n && transmittance >= kOpaqueTransmittance; ++sub) {
      const double sa = step_start + (step_end - step_start) * sub / n;
      const double sb = sub + 1 == n ? step_end : step_start + (step_end - step_start) * (sub + 1) / n;
      const glm::dvec3 p = p0 + dir * (0.5 * (sa + sb));
      const glm::dvec4 e = n == 1 ? middle : classify(0.5 * (sa + sb));
      const double alpha = alpha_from_extinction(e.a, sb - sa);
      glm::dvec3 emitted(e);
      if (s.lighting) {
        const Light& light = s.lighting->light;
        glm::dvec3 l, radiance = s.lighting->radiance;
        if (light.type == LightType::Directional) {
          l = glm::normalize(light.direction);
        } else {
          const glm::dvec3 d = p - light.position;
          const double r2 = glm::dot(d, d);
          l = r2 > 0.0 ? d / std::sqrt(r2) : glm::dvec3(0.0, -1.0, 0.0);
          radiance /= std::max(r2, 1e-12);
        }
        double shading = phase_hg(glm::dot(l, -dir), s.lighting->phase_g);
        const SurfaceShading& surface = s.lighting->surface;
        if (surface.weight > 0.0) shading = surface_shading(volume, surface, p, l, dir, shading);
        if (s.lighting->transmittance) {
          emitted *= shading * radiance * s.lighting->transmittance->at(p);
        } else if (s.lighting->physical) {
          // docs/MODEL.md: L = L0·(shading·T_d + (φ_m + K(B − 1)·T_d)/4π), the diffuse part isotropic.
          const glm::dvec4 field = s.lighting->translucent->at(p);
          const glm::dvec3 boundary = diffusion::boundary_gain(glm::dvec3(e), s.lighting->phase_g);
          emitted *= radiance * (shading * field.a + kInvFourPi * glm::max(glm::dvec3(field) + boundary * field.a, 0.0));
        } else {
          const glm::dvec4 field = s.lighting->translucent->at(p);
          emitted *= shading * radiance * glm::max(glm::dvec3(field.a), glm::dvec3(field));  // L = L0·max(T_d, T_i)
        }
      }
      color += transmittance * alpha * emitted;
      transmittance *= 1.0 - alpha;
    }
    before = middle.a;
    middle = next;
    if (transmittance < kOpaqueTransmittance) break;
  }
  return {color + transmittance * glm::dvec3(s.background),
          (1.0 - transmittance) + transmittance * s.background.a};
}

// Runs `store(x, y, rgba)` for every pixel.
template <class Store>
void for_each_pixel(const Volume& volume, const Setup& s, int width, int height,
                    const std::function<void(int, int)>& on_progress, Store store) {
  for_each_row(s.threads, height, on_progress, [&](int y) {
    for (int x = 0; x < width; ++x) store(x, y, shade_pixel(volume, s, x, y, width, height));
  });
}

}  // namespace

Result<DoubleImage> render_reference_double(const Volume& volume, const TransferFunction& tf,
                                            const Camera& camera, std::span<const Light> lights,
                                            const RenderSettings& settings, const ReferenceOptions& options) {
  try {
    VKVOL_ASSIGN(const Setup s, prepare(volume, tf, camera, lights_in_world(lights, camera), settings, options));
    const int n = std::max(settings.supersample, 1), w = settings.width * n, h = settings.height * n;
    std::vector<glm::dvec4> rendered(std::size_t(w) * std::size_t(h));
    for_each_pixel(volume, s, w, h, options.on_progress,
                   [&](int x, int y, glm::dvec4 v) { rendered[std::size_t(y) * std::size_t(w) + x] = v; });
    // Supersampled like the GPU: each output pixel the mean of its n×n centres.
    DoubleImage image;
    image.width = settings.width;
    image.height = settings.height;
    image.pixels.assign(std::size_t(settings.width) * std::size_t(settings.height), glm::dvec4(0.0));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        image.pixels[std::size_t(y / n) * std::size_t(settings.width) + std::size_t(x / n)] +=
            rendered[std::size_t(y) * std::size_t(w) + x] / double(n * n);
    return image;
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::DeviceLimit, "render_reference: out of host memory for the image");
  }
}

}  // namespace reference

Result<Image> render_reference(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                               std::span<const Light> lights, const RenderSettings& settings,
                               const ReferenceOptions& options) {
  try {
    VKVOL_ASSIGN(const reference::Setup s,
                 reference::prepare(volume, tf, camera, lights_in_world(lights, camera), settings, options));
    // Supersampled like the GPU: n×n pixel centres per output pixel, averaged.
    const int n = std::max(settings.supersample, 1);
    Image image(settings.width * n, settings.height * n);
    reference::for_each_pixel(volume, s, image.width, image.height, options.on_progress,
                              [&](int x, int y, glm::dvec4 v) { image.set_pixel(x, y, glm::vec4(v)); });
    return box_filtered(image, n);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::DeviceLimit, "render_reference: out of host memory for the image");
  }
}

}  // namespace vkvol
