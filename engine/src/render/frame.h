// What every technique needs to record one frame besides its plan: the device, the frame's command
// buffer, the shared GPU resources (prepared from the plan before recording) and the view.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "clip_params.h"
#include "plan/frame_plan.h"
#include "render/eye_target.h"
#include "render/gpu_timer.h"
#include "render/gradient_volume.h"
#include "render/pipeline_cache.h"
#include "render/slice_stacks.h"
#include "render/transfer_texture.h"
#include "render/volume_texture.h"
#include "vk/commands.h"
#include "vkvol/camera.h"
#include "vkvol/light.h"
#include "vkvol/render_settings.h"
#include "vkvol/transfer_function.h"

namespace vkvol::render {

struct Frame {
  vk::Context& ctx;
  VkCommandBuffer cmd;  // the buffer being recorded; slice_done() may move it to the next chunk
  PipelineCache& pipelines;
  EyeTarget& eye;            // cleared by the technique; background added on read
  VolumeTexture& volume;
  TransferTexture& table;
  const TransferTable& table_data;
  const TransferFunction* tf = nullptr;  // the material's translucency parameters
  const Camera& camera;
  const CameraMatrices& matrices;
  const RenderSettings& settings;  // with the technique the plan records
  std::span<const Light> lights;
  // Derived resources the plan asked for (Engine prepare): translucency's indirect extinction
  // table and gradient volume, axis-aligned slicing's stacks.
  TransferTexture* indirect_table = nullptr;
  // The pre-integrated table when the plan pre-integrates, else a stand-in to bind.
  PreintegratedTexture* preintegrated = nullptr;
  GradientVolume* gradient = nullptr;
  SliceStacks* stacks = nullptr;
  PassTimer* timer = nullptr;  // when set, brackets every eye and light pass with timestamps
  // When set, the frame is recorded as up to `chunks` command buffers split between slices, so
  // it can be submitted chunk by chunk (progress, cancel); null: one buffer.
  vk::Commands* chunked = nullptr;
  std::size_t chunks = 1;

  int light_passes_drawn = 0;  // filled in by the technique, for RenderStats

  // Called by a technique between slices, after `done` of `total` (no pass scope open): at a
  // chunk boundary, ends `cmd` and begins the next chunk in it.
  Result<void> slice_done(std::size_t done, std::size_t total);
  std::size_t chunk_mark = 0;  // slice_done's own: `done` at its previous call
};

// Texture-coordinate map shared by the slice shaders: sampled value → transfer-table coordinate
// (texel value → data value → table, folded in double).
glm::vec4 table_map(const Frame& frame);

// A brick's scissor rectangle (FramePlan::brick_eye_rect, brick_light_rect); null for a frame
// of the whole volume. Points into `storage`.
const VkRect2D* brick_scissor(const plan::FramePlan& plan, const slicing::PixelRect& rect, VkRect2D& storage);

// The plan's clip half-spaces as the slice shaders read them (shaders/include/clip.glsl).
Result<gpu::ClipParams> clip_params(const plan::FramePlan& plan);

// The slice fragment shaders' specialization constants: 0, a technique's own switch
// (translucency's surface shading in its eye pass, blurring only in its light pass); 1, how many
// clip half-spaces apply, so a frame without clipping compiles none of it; 2, pre-integrated
// classification; 3, a perspective eye; 4, a point light (lit techniques;
// shaders/include/frame_constants.glsl); 5, a brick of a larger volume (shaders/include/clip.glsl);
// 6, a brick's eye passes lit from its light history (half-angle) or its light passes reading the
// bricks' light samples (translucency); 7, translucency's physical indirect model
// (shaders/include/diffusion.glsl). info() points into this object, which must outlive its use.
class FragmentConstants {
 public:
  explicit FragmentConstants(const Frame& frame, const plan::FramePlan& plan, bool own_switch = false);
  FragmentConstants(const FragmentConstants&) = delete;
  FragmentConstants& operator=(const FragmentConstants&) = delete;
  VkSpecializationInfo info() const;

 private:
  struct Data {
    VkBool32 own;
    std::int32_t clip_half_spaces;
    VkBool32 preintegrated;
    VkBool32 perspective_eye;
    VkBool32 point_light;
    VkBool32 brick;
    VkBool32 light_history;
    VkBool32 physical_indirect;
  } data_;
  std::array<VkSpecializationMapEntry, 8> entries_{{{0, offsetof(Data, own), sizeof(VkBool32)},
                                                    {1, offsetof(Data, clip_half_spaces), sizeof(std::int32_t)},
                                                    {2, offsetof(Data, preintegrated), sizeof(VkBool32)},
                                                    {3, offsetof(Data, perspective_eye), sizeof(VkBool32)},
                                                    {4, offsetof(Data, point_light), sizeof(VkBool32)},
                                                    {5, offsetof(Data, brick), sizeof(VkBool32)},
                                                    {6, offsetof(Data, light_history), sizeof(VkBool32)},
                                                    {7, offsetof(Data, physical_indirect), sizeof(VkBool32)}}};
};

}  // namespace vkvol::render
