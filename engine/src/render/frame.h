// What every technique needs to record one frame: the device, the shared GPU resources and the
// CPU-side description of the view. Built once per render by the engine.
#pragma once

#include <span>

#include "render/eye_target.h"
#include "render/gpu_timer.h"
#include "render/transfer_texture.h"
#include "render/volume_texture.h"
#include "slicing/slice_region.h"
#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/transfer_function.h"

namespace vkvol::render {

struct Frame {
  vk::Context& ctx;
  VkCommandBuffer cmd;
  EyeTarget& eye;            // cleared to transparent by the technique; background added on read
  VolumeTexture& volume;
  TransferTexture& table;
  const TransferTable& table_data;
  const TransferFunction* tf = nullptr;  // the material's translucency parameters
  const Camera& camera;
  const CameraMatrices& matrices;
  const RenderSettings& settings;
  std::span<const Light> lights;
  // Set by the engine. Slice planes are placed in volume.bounds() but their polygons are clipped
  // to `draw_box` (tight proxy geometry: only σ > 0 lies inside it); `timer`, when set, brackets
  // every eye and light pass with timestamps.
  Box draw_box{};
  // Brick-level empty-space skipping: the visible set's hull bricks, each slice narrowed to the
  // hull of its cuts through them (slicing/slice_region.h); empty: slices fill draw_box.
  std::span<const Box> draw_bricks;
  double brick_size_world = 0.0;
  slicing::SliceRegion draw_region() const { return {draw_box, draw_bricks, brick_size_world}; }
  PassTimer* timer = nullptr;
  // Lit techniques: false when the light delivers nothing (render plan); only the eye passes run.
  bool light_passes = true;
  // Render plan: eye passes composite front to back and stop saturated pixels (early_termination.h).
  bool early_termination = false;

  // Filled in by the technique, for RenderStats.
  int slices_drawn = 0;
  double slice_spacing_world = 0.0;
  double fragments = 0.0;  // estimated (render/fragment_count.h)
  int light_passes_drawn = 0;
};

// Texture-coordinate maps shared by the slice shaders: world → volume texel, and sampled
// value → transfer-table coordinate (texel value → data value → table, folded in double).
glm::vec4 table_map(const Frame& frame);

}  // namespace vkvol::render
