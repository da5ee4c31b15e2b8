// One device, many bricks (vkvol/bricks.h): the sort-last pipeline of the distributed renderer
// run in one process, brick after brick.
#include <string>

#include "vkvol/bricks.h"
#include "vkvol/engine.h"
#include "vkvol/render_plan.h"

namespace vkvol {

void composite_over(Image& front, const Image& back) {
  for (std::size_t i = 0; i < front.rgba.size(); i += 4) {
    const float t = 1.0f - front.rgba[i + 3];
    for (std::size_t c = 0; c < 4; ++c) front.rgba[i + c] += t * back.rgba[i + c];
  }
}

void add_background(Image& image, glm::dvec4 background) {
  // As the eye target adds it: premultiplied, under the image, in float.
  const glm::vec4 bg(glm::dvec3(background) * background.a, background.a);
  if (bg == glm::vec4(0.0f)) return;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    const float t = 1.0f - image.rgba[i + 3];
    for (int c = 0; c < 4; ++c) image.rgba[i + std::size_t(c)] += t * bg[c];
  }
}

void add_history(LightHistory& into, const LightHistory& from) {
  const int x0 = std::max(into.x0, from.x0), x1 = std::min(into.x0 + into.width, from.x0 + from.width);
  const int y0 = std::max(into.y0, from.y0), y1 = std::min(into.y0 + into.height, from.y0 + from.height);
  const int s0 = std::max(into.first_slice, from.first_slice);
  const int s1 = std::min(into.first_slice + into.layers, from.first_slice + from.layers);
  // Each texel of a slice is one brick's, the others hold 0: the sum is exact.
  for (int s = s0; s < s1; ++s)
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) into.attenuation[into.index(x, y, s)] += from.attenuation[from.index(x, y, s)];
}

Result<Image> render_bricked(Engine& engine, const VolumeView& volume, glm::ivec3 counts, const TransferFunction& tf,
                             const Camera& camera, std::span<const Light> lights, const RenderSettings& settings,
                             RenderStats* stats) {
  VKVOL_TRY(volume.validate());
  if (settings.technique == Technique::AxisAligned)
    return make_error(ErrorCode::InvalidArgument, "bricked rendering draws view-aligned, half-angle or translucent "
                                                  "slicing, not axis-aligned");
  VKVOL_ASSIGN(const BrickGrid grid, split_volume(volume.dims, counts, ghost_voxels(tf, settings, volume.dims, volume.spacing)));
  const WholeVolume whole = describe_whole(volume);
  const std::vector<Box> owned = owned_boxes(grid, whole);
  const bool lit = settings.technique != Technique::ViewAligned;
  RenderSettings s32 = settings;
  if (lit && s32.precision == Precision::Auto) s32.precision = Precision::Float32;  // the history is 32f
  const std::vector<Light> world_lights = lights_in_world(lights, camera);
  if (lit && world_lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, std::string(to_string(settings.technique)) +
                                                      " slicing needs exactly one light");
  // Translucency without its indirect terms is drawn as half-angle slicing (the plan says).
  Technique drawn = settings.technique;
  if (drawn == Technique::Translucent) {
    VKVOL_TRY(engine.set_volume(brick_view(volume, grid.bricks[0])));
    VKVOL_ASSIGN(const RenderPlan plan, engine.plan(tf, camera, lights, s32));
    drawn = plan.technique;
  }

  std::vector<Image> images(grid.bricks.size());
  RenderStats total;
  const auto count = [&](const RenderStats& s) {
    total.slices = s.slices;
    total.sample_distance_world = s.sample_distance_world;
    total.gpu_ms += s.gpu_ms;
    total.host_ms += s.host_ms;
    total.device_bytes = std::max(total.device_bytes, s.device_bytes);
    total.fragments += s.fragments;
    total.technique = s.technique;
    total.light_passes += s.light_passes;
  };
  std::vector<LightHistory> histories(drawn == Technique::HalfAngle ? grid.bricks.size() : 0);
  if (drawn == Technique::HalfAngle) {
    // Half-angle, in the light's order: each brick's light history, starting from the light the
    // bricks before it let through; then every brick's eye passes, lit from the histories' sum.
    LightMap light;
    for (int i : light_order(grid, owned, world_lights[0])) {
      const auto k = std::size_t(i);
      VKVOL_TRY(engine.set_volume(brick_view(volume, grid.bricks[k])));
      RenderStats s;
      VKVOL_ASSIGN(light, engine.brick_light(tf, camera, lights, s32, {whole, owned[k], light.transmittance},
                                             &histories[k], &s));
      count(s);
    }
  } else if (drawn == Technique::Translucent) {
    // Translucency: every brick's light samples, in any order, into the engine's; then every
    // brick's frame draws the whole light passes from them.
    engine.clear_light_samples();
    for (std::size_t k = 0; k < grid.bricks.size(); ++k) {
      VKVOL_TRY(engine.set_volume(brick_view(volume, grid.bricks[k])));
      RenderStats s;
      VKVOL_TRY(engine.brick_light_samples(tf, camera, lights, s32, {whole, owned[k], {}}, nullptr, &s));
      count(s);
    }
  }
  for (std::size_t k = 0; k < grid.bricks.size(); ++k) {
    VKVOL_TRY(engine.set_volume(brick_view(volume, grid.bricks[k])));
    BrickFrame frame{whole, owned[k], {}};
    if (drawn == Technique::HalfAngle) {
      LightHistory sum = histories[k];  // its own window, the neighbours' light added
      for (std::size_t j = 0; j < histories.size(); ++j)
        if (j != k) add_history(sum, histories[j]);
      VKVOL_TRY(engine.set_light_history(sum));
      frame.light_from_history = true;
    }
    RenderStats s;
    VKVOL_ASSIGN(images[k], engine.render_brick(tf, camera, lights, s32, frame, &s));
    count(s);
  }
  const std::vector<int> front_to_back = eye_order(grid, owned, camera);
  Image image = std::move(images[std::size_t(front_to_back[0])]);
  for (std::size_t j = 1; j < front_to_back.size(); ++j) composite_over(image, images[std::size_t(front_to_back[j])]);
  add_background(image, settings.background);
  if (stats) *stats = total;
  return image;
}

}  // namespace vkvol
