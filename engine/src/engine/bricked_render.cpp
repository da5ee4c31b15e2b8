// One device, many bricks (vkvol/bricks.h): the sort-last pipeline of the distributed renderer
// run in one process, brick after brick.
#include <string>

#include "vkvol/bricks.h"
#include "vkvol/engine.h"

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

Result<Image> render_bricked(Engine& engine, const VolumeView& volume, glm::ivec3 counts, const TransferFunction& tf,
                             const Camera& camera, std::span<const Light> lights, const RenderSettings& settings,
                             RenderStats* stats) {
  VKVOL_TRY(volume.validate());
  if (settings.technique != Technique::ViewAligned && settings.technique != Technique::HalfAngle)
    return make_error(ErrorCode::InvalidArgument, std::string("bricked rendering draws view-aligned or half-angle "
                                                              "slicing, not ") + to_string(settings.technique));
  VKVOL_ASSIGN(const BrickGrid grid, split_volume(volume.dims, counts, ghost_voxels(tf, settings)));
  const WholeVolume whole = describe_whole(volume);
  const std::vector<Box> owned = owned_boxes(grid, whole);
  const bool lit = settings.technique == Technique::HalfAngle;
  const std::vector<Light> world_lights = lights_in_world(lights, camera);
  if (lit && world_lights.size() != 1)
    return make_error(ErrorCode::InvalidArgument, "half-angle slicing needs exactly one light");

  // In the light's order each brick starts from the light the bricks before it let through and
  // hands on what it lets through: one upload and one frame per brick.
  const std::vector<int> order = lit ? light_order(grid, owned, world_lights[0]) : eye_order(grid, owned, camera);
  std::vector<Image> images(grid.bricks.size());
  LightMap light;
  RenderStats total;
  for (int i : order) {
    const auto k = std::size_t(i);
    VKVOL_TRY(engine.set_volume(brick_view(volume, grid.bricks[k])));
    const BrickFrame frame{whole, owned[k], light.transmittance};
    LightMap leaving;
    RenderStats brick_stats;
    VKVOL_ASSIGN(images[k], engine.render_brick(tf, camera, lights, settings, frame, lit ? &leaving : nullptr,
                                                &brick_stats));
    if (lit) light = std::move(leaving);
    total.slices = brick_stats.slices;
    total.sample_distance_world = brick_stats.sample_distance_world;
    total.gpu_ms += brick_stats.gpu_ms;
    total.host_ms += brick_stats.host_ms;
    total.device_bytes = std::max(total.device_bytes, brick_stats.device_bytes);
    total.fragments += brick_stats.fragments;
    total.technique = brick_stats.technique;
    total.light_passes += brick_stats.light_passes;
  }
  const std::vector<int> front_to_back = eye_order(grid, owned, camera);
  Image image = std::move(images[std::size_t(front_to_back[0])]);
  for (std::size_t j = 1; j < front_to_back.size(); ++j) composite_over(image, images[std::size_t(front_to_back[j])]);
  add_background(image, settings.background);
  if (stats) *stats = total;
  return image;
}

}  // namespace vkvol
