#include "bench/reference_cache.h"

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace vkvol::cli {
namespace {

// 64-bit FNV-1a: the cache key of a reference image.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void num(double v) { bytes(&v, sizeof v); }
  void vec(glm::dvec3 v) { num(v.x), num(v.y), num(v.z); }
  void text(std::string_view s) { bytes(s.data(), s.size()), num(double(s.size())); }
};

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::string reference_key(const SceneCase& c, const Camera& camera, const RenderSettings& s, const ReferenceOptions& ro) {
  Hasher h;
  h.text("vkvol-reference-v3");  // v3: clipping, and surfaces in half-angle
  h.bytes(c.volume.data(), c.volume.size_bytes());
  const glm::ivec3 d = c.volume.dims();
  h.num(d.x), h.num(d.y), h.num(d.z), h.vec(c.volume.spacing()), h.vec(c.volume.origin());
  h.num(double(int(c.volume.type())));
  const TransferTable table = c.tf.bake(c.volume.value_min(), c.volume.value_max());
  h.bytes(table.entries.data(), table.entries.size() * sizeof(table.entries[0]));
  h.num(table.domain_min), h.num(table.domain_max);
  h.vec(camera.position), h.vec(camera.target), h.vec(camera.up);
  h.num(double(int(camera.projection))), h.num(camera.fov_y_deg), h.num(camera.ortho_height);
  h.num(camera.near_plane), h.num(camera.far_plane);
  h.num(s.width), h.num(s.height), h.num(s.background.r), h.num(s.background.g), h.num(s.background.b);
  h.num(s.background.a);
  h.num(double(reference_model(s.technique)));
  for (const ClipPlane& p : s.clip_half_spaces()) h.vec(p.normal), h.num(p.offset);
  if (reference_model(s.technique) == 2) {
    h.bytes(table.indirect.data(), table.indirect.size() * sizeof(glm::vec4));
    h.num(c.tf.indirect.blur_angle_deg), h.num(c.tf.indirect.blur_reference_distance);
    h.num(double(int(c.tf.indirect.rule)));
  }
  if (lit(s.technique)) {
    // Both lit models shade surfaces.
    h.num(c.tf.surface.weight), h.num(c.tf.surface.gradient_low), h.num(c.tf.surface.gradient_high);
    h.num(c.tf.surface.specular), h.num(c.tf.surface.shininess);
    h.num(s.phase_g);
    for (const Light& l : lights_in_world(c.lights, camera))  // camera-space lights as this view places them
      h.num(double(int(l.type))), h.vec(l.direction), h.vec(l.position), h.vec(l.color), h.num(l.intensity);
  }
  h.num(ro.step_world), h.num(ro.light_step_world), h.num(ro.light_rays), h.num(ro.refinement);
  return hex(h.h);
}

namespace {

std::string multiple_scattering_key(const SceneCase& c, const Camera& camera, const RenderSettings& s,
                                    const MultipleScatteringOptions& mo) {
  // The half-angle key holds the medium, the view and the light; the path tracer's own settings
  // and a tag of its own are added.
  RenderSettings lit = s;
  lit.technique = Technique::HalfAngle;
  Hasher h;
  h.text("vkvol-multiple-scattering-v1");
  h.text(reference_key(c, camera, lit, ReferenceOptions{}));
  h.num(mo.samples_per_pixel), h.num(mo.max_depth), h.num(double(mo.seed)), h.num(s.supersample);
  return hex(h.h);
}

}  // namespace

Result<ReferenceCache::Traced> ReferenceCache::get_multiple_scattering(const SceneCase& c, const Camera& camera,
                                                                      const RenderSettings& settings,
                                                                      const MultipleScatteringOptions& options,
                                                                      const std::function<void()>& rendering) const {
  namespace fs = std::filesystem;
  const std::string key = multiple_scattering_key(c, camera, settings, options);
  const fs::path file = fs::path(dir_) / ("ms-" + key + ".exr"), noise_file = fs::path(dir_) / ("ms-" + key + ".noise");
  std::error_code ec;
  if (fs::exists(file, ec) && fs::exists(noise_file, ec)) {
    auto img = read_exr(file.string());
    double noise = -1.0;
    if (std::FILE* f = std::fopen(noise_file.string().c_str(), "r")) {
      if (std::fscanf(f, "%lf", &noise) != 1) noise = -1.0;
      std::fclose(f);
    }
    if (img.ok() && img->width == settings.width && img->height == settings.height && noise >= 0.0)
      return Traced{std::move(img).value(), noise};
  }
  if (rendering) rendering();
  VKVOL_ASSIGN(MultipleScatteringImage traced,
               render_multiple_scattering(c.volume, c.tf, camera, c.lights, settings, options));
  VKVOL_TRY(write_image(file.string(), traced.image, ExrPixelType::Float));
  if (std::FILE* f = std::fopen(noise_file.string().c_str(), "w")) {
    std::fprintf(f, "%.17g\n", traced.relative_noise);
    std::fclose(f);
  }
  return Traced{std::move(traced.image), traced.relative_noise};
}

Result<Image> ReferenceCache::get(const SceneCase& c, const Camera& camera, const RenderSettings& settings,
                                  const ReferenceOptions& options, const std::function<void()>& rendering) const {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(dir_) / ("ref-" + reference_key(c, camera, settings, options) + ".exr");
  std::error_code ec;
  if (fs::exists(file, ec)) {
    auto img = read_exr(file.string());
    if (img.ok() && img->width == settings.width && img->height == settings.height) return img;
  }
  if (rendering) rendering();
  VKVOL_ASSIGN(Image img, render_reference(c.volume, c.tf, camera, c.lights, settings, options));
  VKVOL_TRY(write_image(file.string(), img, ExrPixelType::Float));
  return img;
}

}  // namespace vkvol::cli
