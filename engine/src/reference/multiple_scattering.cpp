// The multiple-scattering reference (vkvol/reference.h): a volumetric path tracer traced from the
// eye. Each path samples its scattering vertices by delta tracking, adds the light's direct
// contribution at every vertex (next-event estimation, transmittance by ratio tracking), and
// continues in a direction drawn from the phase function. Absorption is carried as a weight (the
// albedo is chromatic, σ is grey, so one distance serves all channels), and Russian roulette ends
// paths whose weight has fallen.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "reference/eye_ray.h"
#include "reference/majorant_grid.h"
#include "reference/medium_region.h"
#include "reference/phase_function.h"
#include "reference/pixel_rows.h"
#include "scene/frame_validation.h"
#include "vkvol/reference.h"

namespace vkvol {
namespace reference {
namespace {

// A bound on one pixel's tracking work: past this many tentative collisions its paths stop and
// the render fails with a clear error rather than running for hours.
constexpr long long kMaxTrackingSteps = 100'000'000;
// Russian roulette starts after this many scattering events; a path survives with the
// probability of its largest weight, so a conservative medium (albedo 1) ends paths only by escape.
constexpr int kRouletteDepth = 3;
// Ratio tracking's estimate below which it plays roulette to this value.
constexpr double kTransmittanceRoulette = 0.05;

// SplitMix64 (Steele, Lea, Flood 2014): small, fast, and good enough to seed and to draw from.
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

struct Tracer {
  const Volume& volume;
  MediumRegion region;
  TransferTable table;
  MajorantGrid majorants;
  Light light;
  glm::dvec3 radiance{0.0};  // colour · intensity
  double phase_g = 0.0;
  int max_depth = 0;

  double sigma(glm::dvec3 p) const {
    if (!region.contains(p)) return 0.0;
    return table.lookup(volume.sample_voxel(volume.world_to_voxel(p))).a;
  }
  glm::dvec3 albedo(glm::dvec3 p) const {
    return glm::dvec3(table.lookup(volume.sample_voxel(volume.world_to_voxel(p))));
  }

  // Distance from p (inside the region) along unit d to where the region ends.
  double exit_distance(glm::dvec3 p, glm::dvec3 d) const {
    double t = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0.0) t = std::min(t, (region.box.max[a] - p[a]) / d[a]);
      if (d[a] < 0.0) t = std::min(t, (region.box.min[a] - p[a]) / d[a]);
    }
    for (const ClipPlane& c : region.clips) {
      const double slope = glm::dot(c.normal, d);
      if (slope < 0.0) t = std::min(t, -c.distance(p) / slope);
    }
    return std::max(t, 0.0);
  }

  // The tentative collisions along o + t·d over [t0, t1]: a Poisson process at each brick's
  // majorant rate. Calls visit(t, sigma_max) at each, in order, while it returns true.
  template <class Visit>
  void tentative_collisions(glm::dvec3 o, glm::dvec3 d, double t0, double t1, Random& random, long long& steps,
                            Visit visit) const {
    majorants.traverse(o, d, t0, t1, [&](double a, double b, double sigma_max) {
      if (!(sigma_max > 0.0)) return true;
      for (double t = a;;) {
        t -= std::log1p(-random.uniform()) / sigma_max;
        if (t >= b) return true;
        ++steps;
        if (!visit(t, sigma_max)) return false;
      }
    });
  }

  // Ratio tracking's roulette: below kTransmittanceRoulette an estimate survives with probability
  // estimate/kTransmittanceRoulette and is raised to it, else it ends at 0 (false).
  static bool roulette(double& estimate, Random& random) {
    if (estimate >= kTransmittanceRoulette) return true;
    if (random.uniform() * kTransmittanceRoulette >= estimate) {
      estimate = 0.0;
      return false;
    }
    estimate = kTransmittanceRoulette;
    return true;
  }

  // Delta tracking: the distance to the first real collision along o + t·d in [t0, t1], drawn with
  // density σ(t)·T(t0, t); empty when the ray leaves (probability T(t0, t1)).
  std::optional<double> collide(glm::dvec3 o, glm::dvec3 d, double t0, double t1, Random& random,
                                long long& steps) const {
    std::optional<double> hit;
    tentative_collisions(o, d, t0, t1, random, steps, [&](double t, double sigma_max) {
      if (random.uniform() * sigma_max >= sigma(o + t * d)) return true;
      hit = t;
      return false;
    });
    return hit;
  }

  // Ratio tracking (Novák et al. 2014): an unbiased estimate of exp(−∫σ) along o + t·d over
  // [t0, t1], with roulette once it is small.
  double transmittance(glm::dvec3 o, glm::dvec3 d, double t0, double t1, Random& random, long long& steps) const {
    double estimate = 1.0;
    tentative_collisions(o, d, t0, t1, random, steps, [&](double t, double sigma_max) {
      estimate *= std::max(0.0, 1.0 - sigma(o + t * d) / sigma_max);
      return roulette(estimate, random);
    });
    return estimate;
  }

  // The light's radiance reaching p and the direction it travels there (attenuated by the medium
  // between, estimated).
  glm::dvec3 light_at(glm::dvec3 p, glm::dvec3& travel, Random& random, long long& steps) const {
    if (light.type == LightType::Directional) {
      travel = glm::normalize(light.direction);
      return radiance * transmittance(p, -travel, 0.0, exit_distance(p, -travel), random, steps);
    }
    const glm::dvec3 offset = p - light.position;
    const double r2 = glm::dot(offset, offset);
    if (!(r2 > 0.0)) {
      travel = glm::dvec3(0.0, -1.0, 0.0);
      return radiance / 1e-12;  // the reference's own convention at the light's position
    }
    const double r = std::sqrt(r2);
    travel = offset / r;
    const double reach = std::min(r, exit_distance(p, -travel));
    return radiance / std::max(r2, 1e-12) * transmittance(p, -travel, 0.0, reach, random, steps);
  }

  // Single scattering along the eye segment, and its transmittance `seen`, from one ratio-tracking
  // walk: every tentative collision x_k (a Poisson process of rate σ_max) adds T_k·σ(x_k)/σ_max
  // times the light scattered there, T_k the walk's transmittance estimate before it, an unbiased
  // estimate of ∫ T σ c p L T_light ds. Every point of the medium the eye sees contributes, where
  // delta tracking would pick one (and most of the time none in thin media).
  glm::dvec3 first_order(const EyeSegment& eye, double& seen, Random& random, long long& steps) const {
    glm::dvec3 result(0.0);
    double estimate = 1.0;
    tentative_collisions(eye.origin, eye.direction, eye.t0, eye.t1, random, steps, [&](double t, double sigma_max) {
      const glm::dvec3 p = eye.origin + t * eye.direction;
      const double sigma = this->sigma(p);
      if (sigma > 0.0) {
        glm::dvec3 travel;
        const glm::dvec3 arriving = light_at(p, travel, random, steps);
        result += estimate * (sigma / sigma_max) * albedo(p) * arriving *
                  phase_hg(glm::dot(travel, -eye.direction), phase_g);
      }
      estimate *= std::max(0.0, 1.0 - sigma / sigma_max);
      return roulette(estimate, random);
    });
    seen = estimate;
    return result;
  }

  // One path's estimate of the light scattered twice or more towards the eye along `eye`: its
  // first vertex by delta tracking, the light's direct contribution from the second on.
  glm::dvec3 higher_orders(const EyeSegment& eye, Random& random, long long& steps) const {
    glm::dvec3 result(0.0), weight(1.0);
    glm::dvec3 origin = eye.origin, dir = eye.direction;
    double t0 = eye.t0, t1 = eye.t1;
    for (int depth = 1; max_depth == 0 || depth < max_depth; ++depth) {
      const std::optional<double> t = collide(origin, dir, t0, t1, random, steps);
      if (!t) break;
      const glm::dvec3 p = origin + *t * dir;
      weight *= albedo(p);
      if (weight.x <= 0.0 && weight.y <= 0.0 && weight.z <= 0.0) break;
      if (depth > 1) {  // first_order has the first vertex's
        glm::dvec3 travel;
        const glm::dvec3 arriving = light_at(p, travel, random, steps);
        result += weight * arriving * phase_hg(glm::dot(travel, -dir), phase_g);
      }
      if (depth >= kRouletteDepth) {
        const double survive = std::min(1.0, std::max({weight.x, weight.y, weight.z}));
        if (random.uniform() >= survive) break;
        weight /= survive;
      }
      // Traced backwards, the path continues along a direction at θ from its own, θ ~ HG(g).
      dir = direction_about(dir, sample_hg_cos(phase_g, random.uniform()), random.uniform());
      origin = p;
      t0 = 0.0;
      t1 = exit_distance(p, dir);
      if (steps > kMaxTrackingSteps) break;
    }
    return result;
  }
};

std::uint64_t pixel_seed(std::uint64_t seed, int x, int y) {
  Random mix{seed ^ (std::uint64_t(std::uint32_t(y)) << 32 | std::uint32_t(x))};
  mix.next();
  return mix.next();
}

}  // namespace
}  // namespace reference

Result<MultipleScatteringImage> render_multiple_scattering(const Volume& volume, const TransferFunction& tf,
                                                          const Camera& camera, std::span<const Light> lights,
                                                          const RenderSettings& settings,
                                                          const MultipleScatteringOptions& options) {
  using namespace reference;
  const char* who = "render_multiple_scattering: ";
  const glm::ivec3 dims = volume.dims();
  if (dims.x < 1 || dims.y < 1 || dims.z < 1 || volume.voxel_count() == 0)
    return make_error(ErrorCode::InvalidArgument, std::string(who) + "the volume is empty");
  const std::vector<Light> world_lights = lights_in_world(lights, camera);
  VKVOL_TRY(validate_frame(volume.bounds(), tf, camera, world_lights, settings));
  if (world_lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument,
                      std::string(who) + "needs exactly one light (got " + std::to_string(world_lights.size()) + ")");
  if (options.samples_per_pixel < 2)
    return make_error(ErrorCode::InvalidArgument, std::string(who) + "samples_per_pixel must be >= 2 (two halves)");
  if (options.max_depth < 0) return make_error(ErrorCode::InvalidArgument, std::string(who) + "max_depth must be >= 0");
  if (options.threads < 0) return make_error(ErrorCode::InvalidArgument, std::string(who) + "threads must be >= 0");
  if (tf.surface.weight > 0.0)
    return make_error(ErrorCode::Unsupported,
                      std::string(who) + "the surface shading mix is not a phase function; set the transfer "
                                         "function's surface weight to 0 to compare with multiple scattering");
  TransferTable table = tf.bake(volume.value_min(), volume.value_max());  // the call the GPU path makes
  if (table.entries.empty()) return make_error(ErrorCode::Internal, std::string(who) + "the transfer table is empty");
  try {
    const Light& light = world_lights[0];
    const MediumRegion region{volume.bounds(), settings.clip_half_spaces()};
    MajorantGrid majorants = MajorantGrid::build(volume, table);
    const Tracer tracer{volume, region, std::move(table), std::move(majorants),
                        light,  light.color * light.intensity, settings.phase_g, options.max_depth};
    const int n = std::max(settings.supersample, 1), width = settings.width * n, height = settings.height * n;
    const CameraMatrices matrices =
        camera_matrices(camera, region.box, double(settings.width) / double(settings.height));
    const glm::dvec4 bg = settings.background;
    const glm::dvec4 background(glm::dvec3(bg) * bg.a, bg.a);  // premultiplied
    const unsigned hw = options.threads > 0 ? unsigned(options.threads) : std::thread::hardware_concurrency();
    const int threads = int(std::clamp(hw, 1u, unsigned(height)));

    std::vector<glm::dvec4> sums[2];
    for (auto& s : sums) s.assign(std::size_t(width) * std::size_t(height), glm::dvec4(0.0));
    std::atomic<bool> runaway{false};
    for_each_row(threads, height, options.on_progress, [&](int y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t index = std::size_t(y) * std::size_t(width) + std::size_t(x);
        const std::optional<EyeSegment> eye = eye_segment(matrices.inv_view_proj, region, x, y, width, height);
        if (!eye) {
          sums[0][index] = background * double((options.samples_per_pixel + 1) / 2);
          sums[1][index] = background * double(options.samples_per_pixel / 2);
          continue;
        }
        Random random{pixel_seed(options.seed, x, y)};
        long long steps = 0;
        for (int sample = 0; sample < options.samples_per_pixel; ++sample) {
          // `seen` carries the background through the medium and gives the pixel's coverage.
          double seen = 1.0;
          glm::dvec3 color = tracer.first_order(*eye, seen, random, steps);
          color += seen * glm::dvec3(background);
          if (options.max_depth != 1) color += tracer.higher_orders(*eye, random, steps);
          sums[sample % 2][index] += glm::dvec4(color, 1.0 - seen + seen * background.a);
        }
        if (steps > kMaxTrackingSteps) runaway = true;
      }
    });
    if (runaway)
      return make_error(ErrorCode::DeviceLimit, std::string(who) +
                                                    "a pixel needed more than 1e8 tracking steps; lower the "
                                                    "samples per pixel or the medium's optical depth");

    MultipleScatteringImage out;
    const double counts[2] = {double((options.samples_per_pixel + 1) / 2), double(options.samples_per_pixel / 2)};
    double noise = 0.0, signal = 0.0;
    for (Image& half : out.halves) half = Image(settings.width, settings.height);
    out.image = Image(settings.width, settings.height);
    for (int y = 0; y < settings.height; ++y)
      for (int x = 0; x < settings.width; ++x) {
        glm::dvec4 half[2] = {glm::dvec4(0.0), glm::dvec4(0.0)};
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const std::size_t index = std::size_t(y * n + sy) * std::size_t(width) + std::size_t(x * n + sx);
            for (int h = 0; h < 2; ++h) half[h] += sums[h][index] / (counts[h] * double(n * n));
          }
        const glm::dvec4 mean = (half[0] * counts[0] + half[1] * counts[1]) / (counts[0] + counts[1]);
        out.halves[0].set_pixel(x, y, glm::vec4(half[0]));
        out.halves[1].set_pixel(x, y, glm::vec4(half[1]));
        out.image.set_pixel(x, y, glm::vec4(mean));
        const glm::dvec3 d = glm::dvec3(half[0] - half[1]);
        // Var(mean) = (A − B)²·n_a·n_b/(n_a + n_b)² for independent halves of n_a and n_b samples.
        noise += glm::dot(d, d) * counts[0] * counts[1] / ((counts[0] + counts[1]) * (counts[0] + counts[1]));
        signal += glm::dot(glm::dvec3(mean), glm::dvec3(mean));
      }
    out.relative_noise = signal > 0.0 ? std::sqrt(noise / signal) : 0.0;
    return out;
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::DeviceLimit, std::string(who) + "out of host memory for the image");
  }
}

}  // namespace vkvol
