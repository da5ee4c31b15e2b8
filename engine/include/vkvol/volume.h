// A scalar volume held on the CPU, as loaded from a file or generated.
//
// Sample convention (VTK image data): voxel (i,j,k) is a point sample at
//   origin + (i,j,k) * spacing,
// so the volume's box runs from `origin` to `origin + (dims - 1) * spacing`. Between samples the
// field is reconstructed trilinearly; outside the box it is empty. The GPU texture and the CPU
// reference use the same convention.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vkvol/histogram.h"
#include "vkvol/math.h"
#include "vkvol/result.h"

namespace vkvol {

// Storage type of the voxels. Other source types (int8, int32, double, ...) are converted to
// Float32 by the loaders.
enum class VoxelType { UInt8, UInt16, Int16, Float32 };

const char* to_string(VoxelType type);
std::size_t voxel_size_bytes(VoxelType type);

struct Box {
  glm::dvec3 min{0.0};
  glm::dvec3 max{1.0};
  glm::dvec3 size() const { return max - min; }
  glm::dvec3 center() const { return 0.5 * (min + max); }
  double diagonal() const { return glm::length(max - min); }
  // Corner i of 8: bit 0 picks max.x, bit 1 max.y, bit 2 max.z.
  glm::dvec3 corner(int i) const {
    return {(i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z};
  }
};

// The patient's anatomical directions in world space, for data whose format carries them: unit
// world vectors pointing to the patient's left, posterior and superior. The default is DICOM's
// LPS patient space; NIfTI's is RAS.
struct AnatomicalFrame {
  glm::dvec3 left{1.0, 0.0, 0.0}, posterior{0.0, 1.0, 0.0}, superior{0.0, 0.0, 1.0};

  static AnatomicalFrame lps() { return {}; }
  static AnatomicalFrame ras() { return {{-1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, 1.0}}; }
  bool operator==(const AnatomicalFrame&) const = default;
};

// Threading: const methods may be called from any number of threads at once; a non-const one
// (set_value, data(), update_range) must not run while any other method does. Copies are
// independent volumes (they share only the immutable histogram).
class Volume {
 public:
  Volume() = default;
  // Allocates a zeroed volume. Fails on empty or overflowing dims, non-finite or zero spacing.
  static Result<Volume> create(glm::ivec3 dims, VoxelType type, glm::dvec3 spacing = glm::dvec3(1.0),
                               glm::dvec3 origin = glm::dvec3(0.0));

  glm::ivec3 dims() const { return dims_; }
  glm::dvec3 spacing() const { return spacing_; }
  glm::dvec3 origin() const { return origin_; }
  VoxelType type() const { return type_; }
  std::size_t voxel_count() const;
  std::size_t size_bytes() const { return data_.size(); }

  // World-space box of the sample points (see the convention above). Negative spacing is not
  // allowed: loaders flip the data instead.
  Box bounds() const;

  const std::byte* data() const { return data_.data(); }
  std::byte* data() { return data_.data(); }

  // Raw value (no normalisation) at a voxel. An index outside dims() is a contract violation
  // (vkvol/result.h): the process aborts with a message instead of touching other memory.
  double value(int i, int j, int k) const;
  void set_value(int i, int j, int k, double v);

  // Trilinear reconstruction at a continuous voxel coordinate (0..dims-1 on each axis), clamped
  // to the box: the CPU twin of a clamp-to-edge 3D texture fetch.
  double sample_voxel(glm::dvec3 voxel_coord) const;
  glm::dvec3 world_to_voxel(glm::dvec3 p) const { return (p - origin_) / spacing_; }

  // Minimum and maximum over all voxels; computed on first use and cached. Like every const
  // method, safe to call from several threads at once (the caches are locked).
  double value_min() const;
  double value_max() const;
  // The distribution of the values; computed on first use and cached (copies share it).
  const Histogram& histogram() const;
  // Recomputes the cached range (and drops the histogram) after the data was modified through
  // data(); set_value() does both itself.
  void update_range();

  // Calls f(double) with every voxel's raw value, in memory order.
  template <class F>
  void for_each_value(F&& f) const {
    const std::size_t n = voxel_count();
    auto scan = [&](const auto* p) {
      for (std::size_t i = 0; i < n; ++i) f(double(p[i]));
    };
    switch (type_) {
      case VoxelType::UInt8: scan(reinterpret_cast<const std::uint8_t*>(data_.data())); break;
      case VoxelType::UInt16: scan(reinterpret_cast<const std::uint16_t*>(data_.data())); break;
      case VoxelType::Int16: scan(reinterpret_cast<const std::int16_t*>(data_.data())); break;
      case VoxelType::Float32: scan(reinterpret_cast<const float*>(data_.data())); break;
    }
  }

  std::string description;  // where it came from, for `vkvol info` and error messages
  // Set by the loaders of formats that say where the patient is (NIfTI with a qform or sform, NRRD
  // in an anatomical space, MetaImage with an anatomical orientation, DICOM); the default view
  // faces the patient's front with superior up.
  std::optional<AnatomicalFrame> anatomy;

 private:
  // The range and histogram computed on first use, behind a lock of their own so const methods
  // may run concurrently; a copy takes the values, not the lock.
  struct Cache {
    mutable std::mutex mutex;
    bool range_valid = false;
    double min = 0.0, max = 0.0;
    std::shared_ptr<const Histogram> histogram;
    Cache() = default;
    Cache(const Cache& other);
    Cache& operator=(const Cache& other);
    // Moving is a non-const operation on the source, so no other thread may be reading it.
    Cache(Cache&& other) noexcept;
    Cache& operator=(Cache&& other) noexcept;
    void invalidate();
  };
  void compute_range() const;

  glm::ivec3 dims_{0};
  glm::dvec3 spacing_{1.0};
  glm::dvec3 origin_{0.0};
  VoxelType type_ = VoxelType::Float32;
  std::vector<std::byte> data_;
  mutable Cache cache_;
};

}  // namespace vkvol
