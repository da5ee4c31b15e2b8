// Prints "NAME HASH" for every frame of a fixed set: each scene of scenes/ and each of the GPU
// tests' volumes, in every technique, with the render plan's pruning on and off. Only the public
// API is used (the tuning through whichever header has it), so the same source builds against any vkvol
// installed since the render plan landed.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_volumes.h"
#include "vkvol/engine.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"
// The frame-plan redesign moved the tuning out of Engine into a free function.
#if __has_include("vkvol/diagnostics.h")
#include "vkvol/diagnostics.h"
#define VKVOL_SET_TUNING(engine, tuning) vkvol::set_tuning(engine, tuning)
#else
#define VKVOL_SET_TUNING(engine, tuning) (engine).set_tuning(tuning)
#endif

namespace {

std::uint64_t fnv1a(const std::vector<float>& values) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size() * sizeof(float); ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

struct Case {
  std::string name;
  vkvol::Volume volume;
  vkvol::TransferFunction tf;
  vkvol::CameraSpec camera;
  std::vector<vkvol::Light> lights;
  vkvol::RenderSettings settings;
};

vkvol::Light default_light() {
  vkvol::Light light;
  light.direction = glm::normalize(glm::dvec3(0.4, -1.0, -0.3));
  light.intensity = 4.0 * 3.14159265358979323846;
  return light;
}

// CameraSpec::resolve returns a Camera before the first-use work and a Result<Camera> after it.
vkvol::Camera camera_of(const vkvol::Camera& camera) { return camera; }
template <class R>
vkvol::Camera camera_of(const R& resolved) {
  return resolved.value();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vkvol_image_hashes SOURCE_DIR\n");
    return 2;
  }
  const std::filesystem::path source = argv[1];
  std::vector<Case> cases;
  for (const char* scene : {"demo", "shell", "marschner-lobb", "wax", "mni152", "mni152_translucent"}) {
    auto s = vkvol::load_scene_file((source / "scenes" / (std::string(scene) + ".json")).string());
    if (!s.ok()) return std::fprintf(stderr, "%s\n", s.error().message.c_str()), 1;
    auto v = vkvol::load_volume(s->volume, s->load);
    if (!v.ok()) {
      std::printf("%s skipped (%s)\n", scene, v.error().message.c_str());
      continue;
    }
    Case c{scene, std::move(v).value(), {}, s->camera, s->lights, s->render};
    // A fixed ramp where the scene has none: the default itself changed after the redesign.
    c.tf = s->transfer_function ? *s->transfer_function : vkvol::test::ramp_tf();
    cases.push_back(std::move(c));
  }
  // The GPU tests' volumes, with their ramp and a light from above.
  vkvol::CameraSpec camera;
  vkvol::Light light = default_light();
  cases.push_back({"blobs-float", vkvol::test::smooth_blobs(32), vkvol::test::ramp_tf(), camera, {light}, {}});
  cases.push_back({"blobs-uint8", vkvol::test::smooth_blobs(32, vkvol::VoxelType::UInt8), vkvol::test::ramp_tf(),
                   camera, {light}, {}});
  cases.push_back({"blobs-uint16", vkvol::test::smooth_blobs(24, vkvol::VoxelType::UInt16),
                   vkvol::test::ramp_tf(0.8, 0.02), camera, {light}, {}});
  cases.push_back({"constant", vkvol::test::constant_volume({12, 9, 7}, 0.5), vkvol::test::ramp_tf(), camera, {light}, {}});
  // Where pruning changes the path that records: translucency without indirect terms at 32f runs
  // as half-angle, and a dark light drops the light passes.
  vkvol::RenderSettings float32;
  float32.precision = vkvol::Precision::Float32;
  cases.push_back({"blobs-float-32f", vkvol::test::smooth_blobs(32), vkvol::test::ramp_tf(), camera, {light}, float32});
  vkvol::Light dark = light;
  dark.intensity = 0.0;
  cases.push_back({"blobs-float-dark", vkvol::test::smooth_blobs(32), vkvol::test::ramp_tf(), camera, {dark}, {}});

  vkvol::EngineOptions options;
  auto engine = vkvol::Engine::create(options);
  if (!engine.ok()) return std::fprintf(stderr, "%s\n", engine.error().message.c_str()), 1;
  for (Case& c : cases) {
    if (auto r = engine->set_volume(c.volume); !r.ok()) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
    if (c.lights.empty()) c.lights.push_back(default_light());
    for (vkvol::Technique t : {vkvol::Technique::ViewAligned, vkvol::Technique::AxisAligned,
                               vkvol::Technique::HalfAngle, vkvol::Technique::Translucent})
      for (bool prune : {true, false}) {
        vkvol::RenderSettings s = c.settings;
        s.technique = t;
        s.width = 96;
        s.height = 80;
        s.slices = std::min(s.slices, 128);
        vkvol::EngineTuning tuning;
        tuning.prune = prune;
        VKVOL_SET_TUNING(*engine, tuning);
        const vkvol::Camera cam = camera_of(c.camera.resolve(c.volume.bounds(), double(s.width) / s.height));
        auto image = engine->render(c.tf, cam, c.lights, s);
        if (!image.ok()) return std::fprintf(stderr, "%s: %s\n", c.name.c_str(), image.error().message.c_str()), 1;
        std::printf("%s %s %s %016llx\n", c.name.c_str(), vkvol::to_string(t), prune ? "pruned" : "full",
                    static_cast<unsigned long long>(fnv1a(image->rgba)));
      }
  }
  return 0;
}
