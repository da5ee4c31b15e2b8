// VolumeView: a volume in memory the application owns, described so the engine can upload it
// without a copy of its own.
//
//   vkvol::VolumeView view;
//   view.data = samples;                    // voxel (0, 0, 0)
//   view.type = vkvol::ElementType::Int16;
//   view.dims = {nx, ny, nz};               // x fastest unless strides say otherwise
//   view.spacing = {0.5, 0.5, 1.2};
//   engine.set_volume(view);                // reads the memory during this call only
//
// Layout: voxel (i, j, k) is the element at byte offset i·strides[0] + j·strides[1] + k·strides[2]
// from `data`. Strides of 0 (the default) mean tightly packed with x fastest: element size, then
// dims.x times that, then dims.y times that; a C-ordered numpy array a[z, y, x] is exactly this.
// Strides may be negative (a flipped array) and need not be multiples of the element size.
// Positions follow Volume's convention (vkvol/volume.h): voxel (i, j, k) is a point sample at
// origin + (i, j, k)·spacing.
//
// Lifetime: the engine reads the memory only inside the call it is given to (Engine::set_volume)
// and keeps no pointer into it; `owner`, when set, is held by every copy of the view, so a view
// can keep its memory's owner (a numpy array, a mapped file) alive for as long as it is passed
// around.
// Threading: a view is a plain value; reading one from several threads at once is safe as long as
// nothing writes the memory meanwhile.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "vkvol/math.h"
#include "vkvol/result.h"
#include "vkvol/volume.h"

namespace vkvol {

// The element types a view may point at. How each becomes the volume texture (the rule is the
// same on every device, except where a device cannot filter a format, when it falls back to 32-bit
// float):
//   uint8, int8 → R8_UNORM (int8 offset by 128), uint16, int16 → R16_UNORM (int16 offset by
//   32768): every value exact;
//   half → R16_SFLOAT; float32 → R32_SFLOAT: exact;
//   int32, uint32, float64 → R32_SFLOAT, rounded to the nearest float (integers are exact up to
//   2^24 in magnitude; doubles beyond the float range become ±FLT_MAX).
// Floating-point NaN and −Inf become the smallest finite value, +Inf the largest (0 when none is
// finite), as the loaders do, so no sample can turn an image NaN.
enum class ElementType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float16, Float32, Float64 };

const char* to_string(ElementType type);
std::size_t element_size_bytes(ElementType type);

struct VolumeView {
  const void* data = nullptr;
  ElementType type = ElementType::Float32;
  glm::ivec3 dims{0};
  std::array<std::int64_t, 3> strides{0, 0, 0};  // bytes between neighbours along x, y, z; 0: packed
  glm::dvec3 spacing{1.0};
  glm::dvec3 origin{0.0};
  std::optional<AnatomicalFrame> anatomy;  // as Volume::anatomy
  std::shared_ptr<const void> owner;       // kept alive by the view (see the lifetime note above)

  VolumeView() = default;
  // A view of a Volume's own memory (implicit: anything that takes a view takes a Volume).
  VolumeView(const Volume& volume);  // NOLINT(google-explicit-constructor)

  // Non-null data, positive dims, finite positive spacing and finite origin, a known type; the
  // error names the field.
  Result<void> validate() const;
  std::size_t voxel_count() const;
  Box bounds() const;
  // The strides in effect (the packed ones when `strides` is all zero).
  std::array<std::int64_t, 3> effective_strides() const;
};

// A float32 Volume of the view's values as the texture holds them (the element rule above:
// non-finite values as the finite extremes, doubles within the float range), with its geometry:
// for what takes a Volume only, such as the CPU reference. One copy of the voxels.
Result<Volume> to_float_volume(const VolumeView& view);

}  // namespace vkvol
