// Embedding vkvol: a volume the application holds rendered through the public API, no files in.
// It shows the three forms an application picks from: a VolumeView of its own memory, a render
// into its own pixel buffer, and an asynchronous render with progress.
//
//   find_package(vkvol REQUIRED)
//   target_link_libraries(app PRIVATE vkvol::engine)
#include <vkvol/vkvol.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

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

  // The application's own data: a 48³ torus as 16-bit samples, x fastest.
  const int n = 48;
  std::vector<std::uint16_t> samples(std::size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = double(i) / (n - 1) - 0.5, y = double(j) / (n - 1) - 0.5, z = double(k) / (n - 1) - 0.5;
        const double ring = std::hypot(std::hypot(x, y) - 0.3, z);
        samples[(std::size_t(k) * n + j) * n + i] = std::uint16_t(65535.0 * std::exp(-ring * ring / 0.004));
      }
  // Described, not copied: the engine reads it during set_volume only.
  vkvol::VolumeView view;
  view.data = samples.data();
  view.type = vkvol::ElementType::UInt16;
  view.dims = {n, n, n};
  view.spacing = glm::dvec3(1.0 / (n - 1));

  vkvol::TransferFunction tf;
  tf.normalized = true;
  tf.reference_length = 0.02;
  tf.points = {{0.0, {0, 0, 0}, 0.0}, {0.3, {0.2, 0.5, 1.0}, 0.05}, {1.0, {1.0, 0.9, 0.6}, 0.6}};

  vkvol::RenderSettings settings;
  settings.width = settings.height = 256;
  settings.slices = 128;
  settings.technique = vkvol::Technique::HalfAngle;
  const vkvol::Camera camera =
      vkvol::Camera::fit(view.bounds(), {0.3, -0.6, -1.0}, vkvol::Projection::Perspective, 1.0);
  const vkvol::Light light = vkvol::camera_key_light();

  auto engine = vkvol::Engine::create({});
  if (!engine.ok()) return std::fprintf(stderr, "engine: %s\n", engine.error().message.c_str()), 1;
  if (auto r = engine->set_volume(view); !r.ok()) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;

  // 1. Into the application's memory: 8-bit sRGB, as a texture upload or a window would take it.
  std::vector<std::uint8_t> pixels(std::size_t(settings.width) * settings.height * 4);
  const vkvol::PixelBuffer buffer{pixels.data(), vkvol::PixelFormat::Rgba8Srgb, settings.width, settings.height, 0};
  if (auto r = engine->render(tf, camera, {&light, 1}, settings, buffer); !r.ok())
    return std::fprintf(stderr, "render: %s\n", r.error().message.c_str()), 1;
  // A broken pipeline tends to render nothing: the ring must be clearly visible.
  int ring_alpha = 0;
  for (int x = 0; x < settings.width; ++x) ring_alpha = std::max<int>(ring_alpha, pixels[(128u * 256u + unsigned(x)) * 4 + 3]);
  if (ring_alpha < 128) return std::fprintf(stderr, "ring not visible (alpha %d/255)\n", ring_alpha), 1;

  // 2. Asynchronously, with progress (a GUI would poll progress() from its event loop instead).
  vkvol::AsyncRenderOptions async;
  async.on_progress = [](double done) { std::printf("\rrendering %3.0f%%", 100.0 * done); };
  auto task = engine->render_async(tf, camera, {&light, 1}, settings, async);
  if (!task.ok()) return std::fprintf(stderr, "render_async: %s\n", task.error().message.c_str()), 1;
  auto image = task->wait();
  std::printf("\n");
  if (!image.ok()) return std::fprintf(stderr, "render: %s\n", image.error().message.c_str()), 1;

  // The two forms are one render: the buffer holds the image's sRGB encoding exactly.
  std::vector<std::uint8_t> encoded(pixels.size());
  if (auto r = vkvol::copy_pixels(*image, {encoded.data(), vkvol::PixelFormat::Rgba8Srgb, 256, 256, 0}); !r.ok() ||
      encoded != pixels)
    return std::fprintf(stderr, "the buffer render and the async render differ\n"), 1;

  if (auto w = vkvol::write_image(output, *image); !w.ok())
    return std::fprintf(stderr, "write: %s\n", w.error().message.c_str()), 1;
  std::printf("vkvol %s on %s: wrote %s\n", vkvol::version_string(), engine->device().name.c_str(), output);
  return 0;
}
