// Sort-last rendering of a volume split into bricks on a regular grid: each brick is rendered
// alone and the images are composited in visibility order. One device renders the bricks in turn
// (render_bricked: a volume over the 3D image limit or the memory); many processes render one
// each (vkvol/distributed.h). Both follow the same rules:
//
//   - Every brick draws the whole volume's slice polygons and keeps the samples in its half-open
//     box (owned_box). All bricks interpolate the same polygons, so each sample of the
//     single-process render is taken by exactly one brick, on a shared face too.
//   - A brick stores its voxels and a ghost layer around them (ghost_voxels), so its trilinear
//     samples, its gradients where surfaces are shaded and its pre-integrated slabs equal the
//     whole volume's.
//   - The eye images are premultiplied RGBA over transparent black, composited front to back
//     with "over" (eye_order); the background goes under once, after compositing.
//   - Half-angle shadows: the light reaching a brick is the product of the transmittance maps of
//     the bricks before it in the light's order (light_order), per light-buffer texel; the brick's
//     light buffer starts from it instead of "fully lit". That is exact along every light ray,
//     but a sample within a light texel of an inner face filters rays that are, at its plane, in
//     the neighbouring brick. Exact at faces too: each brick records its light history (the
//     light before every slice at the texels it takes), the histories are added, and the eye
//     passes read the sum (docs/DISTRIBUTED.md).
//   - Translucency: its blur mixes neighbouring light texels on every slice, so a brick's light
//     depends on the other bricks' light everywhere, not only where it enters. But a light pass
//     reads the volume at one point per texel and nothing else of it: each brick writes the
//     transfer-table coordinates of the light-pass samples it owns (LightSamples), and every
//     brick's frame runs the whole volume's light passes from all of them, the arithmetic of the
//     single-process render.
#pragma once

#include <span>
#include <vector>

#include "vkvol/camera.h"
#include "vkvol/image.h"
#include "vkvol/light.h"
#include "vkvol/math.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"
#include "vkvol/volume_view.h"

namespace vkvol {

class Engine;
struct RenderStats;

// One brick, in the whole volume's voxel indices.
struct Brick {
  glm::ivec3 index{0};  // its place in the grid
  // The voxel coordinates it owns, first <= x < end per axis (the cells between the voxels; the
  // last brick of an axis owns the volume's far face too).
  glm::ivec3 first{0}, end{0};
  // The voxels it stores: first − ghost ..< end + 1 + ghost, within the volume.
  glm::ivec3 stored_first{0}, stored_end{0};
  std::uint64_t stored_voxels() const;
};

struct BrickGrid {
  glm::ivec3 counts{1};
  glm::ivec3 dims{0};
  std::vector<Brick> bricks;  // x fastest, then y, then z
};

// Splits `dims` voxels into counts.x × counts.y × counts.z bricks of equal cell counts (±1).
// Fails where an axis has fewer cells than bricks.
Result<BrickGrid> split_volume(glm::ivec3 dims, glm::ivec3 counts, int ghost);
// `n` bricks as a grid, its factors given to the axes with the most voxels per brick.
glm::ivec3 brick_counts_for(int n, glm::ivec3 dims);
// The ghost layer a frame of a volume of `dims` voxels `spacing` apart needs: one voxel for
// trilinear samples at the faces, one more where the gradient volume (surface shading) is
// sampled, whose central differences reach one further, and, unless pre-integration is off, the
// reach of a slab's two samples (half a path between slices, at most a slice spacing).
int ghost_voxels(const TransferFunction& tf, const RenderSettings& settings, glm::ivec3 dims, glm::dvec3 spacing);

// The part of `whole` a brick stores, as a view into the same memory (no copy).
VolumeView brick_view(const VolumeView& whole, const Brick& brick);

// What a brick's frame needs to know of the whole volume: where it is, its grid and the value
// range the transfer function is baked over.
struct WholeVolume {
  Box bounds;
  glm::ivec3 dims{0};
  glm::dvec3 origin{0.0}, spacing{1.0};
  double value_min = 0.0, value_max = 0.0;
};
// Scans `whole` once for its finite value range.
WholeVolume describe_whole(const VolumeView& whole);

// The world box whose samples a brick takes: min <= p < max per axis, infinite on the sides
// where the brick lies on the volume's faces (the light passes' margin samples beyond the box).
Box owned_box(const Brick& brick, const BrickGrid& grid, glm::dvec3 origin, glm::dvec3 spacing);
// Every brick's owned box, in the grid's order.
std::vector<Box> owned_boxes(const BrickGrid& grid, const WholeVolume& whole);
// Bricks per axis so that none stores more than `limit` voxels along an axis (the device's 3D
// image limit), at least `counts`.
glm::ivec3 bricks_within(glm::ivec3 dims, int limit, int ghost, glm::ivec3 counts = glm::ivec3(1));

// A frame of one brick (Engine::render_brick).
struct BrickFrame {
  WholeVolume whole;
  Box owned;
  // Half-angle: the light's transmittance reaching the brick, one value per light-buffer texel
  // (row-major; light_map_size); empty: fully lit.
  std::span<const float> light_in;
  // Half-angle: the eye passes read their light from the engine's light history
  // (Engine::set_light_history) and no light passes are drawn; light_in is then unused.
  // (Translucent brick frames always take their light from the bricks' light samples.)
  bool light_from_history = false;
};

// A brick's light history (half-angle, exact at inner faces): before each slice, the light
// buffer's 1 − T at the texels whose sample of that slice the brick takes, and 0 elsewhere. It
// covers a window: the light-buffer texels [x0, x0 + width) × [y0, y0 + height) that the brick's
// box projects to (two texels more, the reach of a bilinear lookup) and the slices
// [first_slice, first_slice + layers) that meet the box; row-major, slice after slice. The
// bricks' histories add up (add_history) to the whole volume's light buffer before every slice,
// so eye passes lit from the sum over their window (BrickFrame::light_from_history) read, at
// inner faces too, the light the single-process render reads.
struct LightHistory {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  int first_slice = 0, layers = 0;
  std::vector<float> attenuation;
  std::size_t index(int x, int y, int slice) const {
    return (std::size_t(slice - first_slice) * std::size_t(height) + std::size_t(y - y0)) * std::size_t(width) +
           std::size_t(x - x0);
  }
};
// into += from where their windows overlap.
void add_history(LightHistory& into, const LightHistory& from);

// Translucency's light samples: for every slice i and light-buffer texel, the transfer-table
// coordinate of the volume where the texel's light ray meets slice i's plane (inside the grown
// box; 0 where the light pass does not sample), written by the brick that owns that point.
// Every point has one owner and the others leave it 0, so the bricks' samples add up exactly
// (in any order, over MPI ranks too). Row-major, slice after slice; a float per light texel and
// slice, so they cost what the light buffer costs times the slices.
struct LightSamples {
  int width = 0, height = 0, layers = 0;
  std::vector<float> coordinates;
};

// Transmittance per light-buffer texel.
struct LightMap {
  int width = 0, height = 0;
  std::vector<float> transmittance;
};

// The bricks front to back as the eye sees them: for every eye ray, a brick it meets comes after
// every brick it met before. From the grid and the eye position (perspective) or view direction
// (orthographic), the distance in brick layers from the eye's layer on each axis.
std::vector<int> eye_order(const BrickGrid& grid, std::span<const Box> owned, const Camera& camera);
// The bricks in the order the light crosses them (the same rule for the light's direction or
// position). `light` in world space (lights_in_world).
std::vector<int> light_order(const BrickGrid& grid, std::span<const Box> owned, const Light& light);

// front = front over back (premultiplied RGBA, the same size).
void composite_over(Image& front, const Image& back);
// The background (straight RGBA, RenderSettings::background) under a composited image, as
// Engine::render adds it.
void add_background(Image& image, glm::dvec4 background);

// One device, many bricks: renders `volume` split into `counts` bricks, uploading one brick at a
// time, and composites them; Engine::render's image of the whole volume up to float
// reassociation. Half-angle: two frames per brick, its light history in the light's order, then
// its eye passes lit from the histories' sum (32f precision; a history holds the light buffer
// over the brick's window for every slice that meets it). Translucency: two frames per brick,
// its light samples, then its eye passes with the whole light passes from every brick's samples
// (32f). Leaves the engine's volume holding the last brick (set_volume before the next render).
// View-aligned, half-angle and translucent slicing.
Result<Image> render_bricked(Engine& engine, const VolumeView& volume, glm::ivec3 counts, const TransferFunction& tf,
                             const Camera& camera, std::span<const Light> lights, const RenderSettings& settings,
                             RenderStats* stats = nullptr);

}  // namespace vkvol
