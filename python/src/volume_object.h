// The binding's volume: a 3-D numpy array seen through a VolumeView without a copy, its geometry,
// and what resolving a scene needs of its values (the histogram), computed once.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include "vkvol/histogram.h"
#include "vkvol/scene.h"
#include "vkvol/volume.h"
#include "vkvol/volume_view.h"

namespace vkvol::python {

using AnyArray = nanobind::ndarray<nanobind::ro, nanobind::device::cpu>;

class VolumeObject {
 public:
  // `array` is indexed [z, y, x], any strides; `owner` is the Python object it came from, kept alive. The element types of vkvol/volume_view.h only (the
  // Python layer converts others first). Fails for a shape that is not 3-D or has an empty axis.
  VolumeObject(nanobind::object owner, const AnyArray& array, glm::dvec3 spacing, glm::dvec3 origin, std::optional<AnatomicalFrame> anatomy,
               std::string description);
  // A volume loaded by the engine, its memory shared with Python as a read-only array.
  explicit VolumeObject(Volume loaded);

  VolumeObject(const VolumeObject&) = delete;
  VolumeObject& operator=(const VolumeObject&) = delete;

  const VolumeView& view() const { return view_; }
  nanobind::object array() const { return array_; }
  const std::string& description() const { return description_; }
  // Distinguishes volumes for an engine that keeps the last one it uploaded.
  std::uint64_t id() const { return id_; }

  // Both are computed on first use and kept; callable without the GIL.
  const Histogram& histogram();
  Result<ResolvedScene> resolve(const Scene& scene, const std::string& key);
  // The volume as the CPU reference takes it: the loaded one, else a float copy made once
  // (to_float_volume).
  const Volume& reference_volume();

 private:
  nanobind::object array_;  // what `array` returns: the caller's object
  AnyArray held_;           // the import itself, which keeps the memory it points at alive
  VolumeView view_;
  std::string description_;
  std::uint64_t id_;
  std::shared_ptr<const Volume> loaded_;

  std::mutex mutex_;
  std::optional<Histogram> histogram_;
  std::map<std::string, ResolvedScene> resolved_;  // by the scene's JSON text
  std::optional<Volume> copy_;
};

// numpy's dtype name for an element type, and back (nullopt for a dtype a view cannot take).
const char* dtype_name(ElementType type);

}  // namespace vkvol::python
