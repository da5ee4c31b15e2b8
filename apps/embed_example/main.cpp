// Embedding vkvol: render a volume held in memory through the public API, no files in.
//
//   find_package(vkvol REQUIRED)
//   target_link_libraries(app PRIVATE vkvol::engine)
#include <vkvol/vkvol.h>

#include <cmath>
#include <cstdio>

// Including vkvol configures nothing for the application (its own glm::perspective keeps GLM's
// default depth range), and the headers say which version they are.
#if defined(GLM_FORCE_DEPTH_ZERO_TO_ONE) || defined(GLM_FORCE_RADIANS)
#error "vkvol's package must not define GLM configuration macros for its users"
#endif
static_assert(VKVOL_VERSION_NUMBER >= 100, "vkvol/version.h gives the version at compile time");

int main(int argc, char** argv) {
  const char* output = argc > 1 ? argv[1] : "embedded.png";
  const vkvol::Version loaded = vkvol::version();
  if (loaded.major != VKVOL_VERSION_MAJOR || loaded.minor < VKVOL_VERSION_MINOR)
    return std::fprintf(stderr, "built against vkvol %s, loaded %s\n", VKVOL_VERSION_STRING, vkvol::version_string()), 1;

  // A 48³ torus, filled in place.
  const int n = 48;
  auto volume = vkvol::Volume::create({n, n, n}, vkvol::VoxelType::UInt8, glm::dvec3(1.0 / (n - 1)));
  if (!volume.ok()) return std::fprintf(stderr, "volume: %s\n", volume.error().message.c_str()), 1;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) / double(n - 1) - 0.5;
        const double ring = std::hypot(std::hypot(p.x, p.y) - 0.3, p.z);
        volume->set_value(i, j, k, 255.0 * std::exp(-ring * ring / 0.004));
      }
  volume->update_range();

  vkvol::TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.02;
  tf.points = {{0.0, {0, 0, 0}, 0.0}, {0.3, {0.2, 0.5, 1.0}, 0.05}, {1.0, {1.0, 0.9, 0.6}, 0.6}};

  vkvol::RenderSettings settings;
  settings.width = settings.height = 256;
  settings.slices = 128;
  const vkvol::Camera camera =
      vkvol::Camera::fit(volume->bounds(), {0.3, -0.6, -1.0}, vkvol::Projection::Perspective, 1.0);

  auto engine = vkvol::Engine::create({});
  if (!engine.ok()) return std::fprintf(stderr, "engine: %s\n", engine.error().message.c_str()), 1;
  if (auto r = engine->set_volume(*volume); !r.ok()) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
  auto image = engine->render(tf, camera, settings);
  if (!image.ok()) return std::fprintf(stderr, "render: %s\n", image.error().message.c_str()), 1;

  // A broken pipeline tends to render nothing: the ring must be clearly visible.
  float ring_alpha = 0.0f;
  for (int x = 0; x < 256; ++x) ring_alpha = std::max(ring_alpha, image->pixel(x, 128).a);
  if (ring_alpha < 0.5f) return std::fprintf(stderr, "ring not visible (alpha %.3f)\n", ring_alpha), 1;

  if (auto w = vkvol::write_image(output, *image); !w.ok())
    return std::fprintf(stderr, "write: %s\n", w.error().message.c_str()), 1;
  std::printf("vkvol %s on %s: wrote %s\n", vkvol::version_string(), engine->device().name.c_str(), output);
  return 0;
}
