#include "volume_object.h"

#include <array>
#include <atomic>
#include <limits>

#include "errors.h"

namespace nb = nanobind;

namespace vkvol::python {
namespace {

std::atomic<std::uint64_t> g_next_id{1};

// Resolutions kept per volume: enough for a few alternating scenes, small enough never to matter.
constexpr std::size_t kResolvedKept = 8;

std::optional<ElementType> element_type(const nb::dlpack::dtype& t) {
  using Code = nb::dlpack::dtype_code;
  if (t.lanes != 1) return std::nullopt;
  if (t.code == std::uint8_t(Code::Int)) {
    if (t.bits == 8) return ElementType::Int8;
    if (t.bits == 16) return ElementType::Int16;
    if (t.bits == 32) return ElementType::Int32;
  } else if (t.code == std::uint8_t(Code::UInt)) {
    if (t.bits == 8) return ElementType::UInt8;
    if (t.bits == 16) return ElementType::UInt16;
    if (t.bits == 32) return ElementType::UInt32;
  } else if (t.code == std::uint8_t(Code::Float)) {
    if (t.bits == 16) return ElementType::Float16;
    if (t.bits == 32) return ElementType::Float32;
    if (t.bits == 64) return ElementType::Float64;
  }
  return std::nullopt;
}

std::string shape_text(const AnyArray& a) {
  std::string s = "(";
  for (std::size_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

const char* dtype_name(ElementType type) {
  return type == ElementType::Float16 ? "float16" : to_string(type);  // numpy's name for half
}

VolumeObject::VolumeObject(nb::object owner, const AnyArray& array, glm::dvec3 spacing, glm::dvec3 origin,
                           std::optional<AnatomicalFrame> anatomy, std::string description)
    : description_(std::move(description)), id_(g_next_id++) {
  if (array.ndim() != 3)
    raise(ErrorCode::InvalidArgument, "the volume must be a 3-D array indexed [z, y, x]; got shape " + shape_text(array));
  const auto type = element_type(array.dtype());
  if (!type) raise(ErrorCode::InvalidArgument, "the volume's dtype cannot be read without a conversion");
  const std::int64_t size = std::int64_t(element_size_bytes(*type));
  view_.data = array.data();
  view_.type = *type;
  // numpy's axes are (z, y, x); the view's are (x, y, z). Strides come in elements.
  view_.dims = {int(array.shape(2)), int(array.shape(1)), int(array.shape(0))};
  for (int axis = 0; axis < 3; ++axis) {
    if (array.shape(std::size_t(2 - axis)) > std::size_t(std::numeric_limits<int>::max()))
      raise(ErrorCode::InvalidArgument, "the volume's shape " + shape_text(array) + " is too large");
    view_.strides[std::size_t(axis)] = array.stride(std::size_t(2 - axis)) * size;
  }
  // A packed array says so (strides of 0), so the engine takes its fast path.
  const std::array<std::int64_t, 3> packed{size, size * view_.dims.x, size * view_.dims.x * view_.dims.y};
  if (view_.strides == packed) view_.strides = {0, 0, 0};
  if (array.size() == 0) raise(ErrorCode::InvalidArgument, "the volume is empty: shape " + shape_text(array));
  view_.spacing = spacing;
  view_.origin = origin;
  view_.anatomy = anatomy;
  unwrap(view_.validate());
  array_ = std::move(owner);
  held_ = array;
}

VolumeObject::VolumeObject(Volume loaded) : description_(loaded.description), id_(g_next_id++) {
  auto shared = std::make_shared<const Volume>(std::move(loaded));
  const Volume& v = *shared;
  view_ = VolumeView(v);
  const glm::ivec3 d = v.dims();
  const std::size_t shape[3] = {std::size_t(d.z), std::size_t(d.y), std::size_t(d.x)};
  // The array's owner holds the volume; the capsule runs with the GIL held.
  auto* holder = new std::shared_ptr<const Volume>(shared);
  nb::capsule owner(holder, [](void* p) noexcept { delete static_cast<std::shared_ptr<const Volume>*>(p); });
  nb::dlpack::dtype dtype{};
  switch (v.type()) {
    case VoxelType::UInt8: dtype = nb::dtype<std::uint8_t>(); break;
    case VoxelType::UInt16: dtype = nb::dtype<std::uint16_t>(); break;
    case VoxelType::Int16: dtype = nb::dtype<std::int16_t>(); break;
    case VoxelType::Float32: dtype = nb::dtype<float>(); break;
  }
  nb::ndarray<nb::numpy, nb::ro> array(v.data(), 3, shape, owner, nullptr, dtype);
  array_ = nb::cast(array);
  loaded_ = std::move(shared);
}

const Histogram& VolumeObject::histogram() {
  std::lock_guard lock(mutex_);
  if (!histogram_) histogram_ = loaded_ ? loaded_->histogram() : Histogram::of(view_);
  return *histogram_;
}

Result<ResolvedScene> VolumeObject::resolve(const Scene& scene, const std::string& key) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = resolved_.find(key); it != resolved_.end()) return it->second;
  }
  // A loaded volume resolves as the CLI resolves it; a view with the histogram kept here.
  VKVOL_ASSIGN(ResolvedScene resolved, loaded_ ? resolve_scene(scene, *loaded_) : resolve_scene(scene, view_, histogram()));
  std::lock_guard lock(mutex_);
  if (resolved_.size() >= kResolvedKept) resolved_.clear();
  resolved_.emplace(key, resolved);
  return resolved;
}

const Volume& VolumeObject::reference_volume() {
  if (loaded_) return *loaded_;
  std::lock_guard lock(mutex_);
  if (!copy_) {
    copy_ = unwrap(to_float_volume(view_));
    copy_->description = description_;
  }
  return *copy_;
}

}  // namespace vkvol::python
