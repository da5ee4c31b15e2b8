// The native half of the vkvol Python package (vkvol/_vkvol): volumes over numpy arrays, the
// engine, the CPU reference and the file readers and writers. Scenes cross as the scene file's
// JSON, so a Python render and `vkvol render` of the same keys follow one code path; the Python
// layer (vkvol/__init__.py) builds that JSON from keyword arguments.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "errors.h"
#include "volume_object.h"
#include "vkvol/engine.h"
#include "vkvol/image.h"
#include "vkvol/presets.h"
#include "vkvol/reference.h"
#include "vkvol/scene.h"
#include "vkvol/version.h"
#include "vkvol/volume_io.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace vkvol::python {
namespace {

using ImageArray = nb::ndarray<nb::numpy, float, nb::shape<-1, -1, 4>>;

// The image's pixels handed to numpy without a copy; the array owns them.
ImageArray to_array(Image image) {
  auto* pixels = new std::vector<float>(std::move(image.rgba));
  nb::capsule owner(pixels, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
  const std::size_t shape[3] = {std::size_t(image.height), std::size_t(image.width), 4};
  return ImageArray(pixels->data(), 3, shape, owner);
}

Image from_array(const nb::ndarray<const float, nb::shape<-1, -1, 4>, nb::c_contig, nb::device::cpu>& a) {
  if (a.shape(0) == 0 || a.shape(1) == 0) raise(ErrorCode::InvalidArgument, "the image is empty");
  Image image(int(a.shape(1)), int(a.shape(0)));
  std::copy(a.data(), a.data() + a.size(), image.rgba.begin());
  return image;
}

Scene parse_scene(const std::string& json, const std::string& source, const std::string& base_dir) {
  return unwrap(parse_scene_json(json, source, base_dir));
}

nb::dict device_dict(const DeviceInfo& d) {
  nb::dict out;
  out["index"] = d.index;
  out["name"] = d.name;
  out["type"] = d.type;
  out["api_version"] = d.api_version;
  out["driver"] = d.driver;
  out["device_local_bytes"] = d.device_local_bytes;
  out["max_image_dimension_3d"] = d.max_image_dimension_3d;
  return out;
}

nb::dict stats_dict(const RenderStats& s) {
  nb::dict out;
  out["technique"] = to_string(s.technique);
  out["slices"] = s.slices;
  out["light_passes"] = s.light_passes;
  out["gpu_ms"] = s.gpu_ms;
  out["host_ms"] = s.host_ms;
  out["device_bytes"] = s.device_bytes;
  out["sample_distance"] = s.sample_distance_world;
  return out;
}

nb::dict plan_dict(const RenderPlan& p, const ResolvedScene& r) {
  nb::dict out;
  out["requested"] = to_string(p.requested);
  out["technique"] = to_string(p.technique);
  out["transfer_function"] = r.tf_source;
  out["precision"] = to_string(p.precision);
  out["size"] = nb::make_tuple(r.settings.height, r.settings.width);
  out["pruned"] = p.pruned;
  out["surface_shading"] = p.surface_shading;
  out["indirect_light"] = p.indirect_light;
  out["light_passes"] = p.light_passes;
  out["early_termination"] = p.early_termination;
  out["preintegrated"] = p.preintegrated;
  out["eye_passes_per_slice"] = p.eye_passes_per_slice;
  out["light_passes_per_slice"] = p.light_passes_per_slice;
  out["slices"] = p.slices;
  out["slices_drawn"] = p.slices_drawn;
  out["drawn_box_fraction"] = p.drawn_box_fraction;
  out["eye_draws"] = p.eye_draws;
  out["light_draws"] = p.light_draws;
  nb::list terms;
  for (const PlanTerm& t : p.terms) {
    nb::dict d;
    d["name"] = t.name;
    d["on"] = t.on;
    d["reason"] = t.reason;
    terms.append(d);
  }
  out["terms"] = terms;
  nb::list buffers;
  for (const PlanBuffer& b : p.buffers) {
    nb::dict d;
    d["name"] = b.name;
    d["format"] = b.format;
    d["size"] = nb::make_tuple(b.width, b.height, b.depth);
    d["count"] = b.count;
    d["bytes"] = b.bytes;
    buffers.append(d);
  }
  out["buffers"] = buffers;
  out["device_bytes"] = p.device_bytes;
  return out;
}

// One engine and the volume it holds. Every call releases the GIL first and then takes the lock,
// so Python threads on separate engines render concurrently and threads sharing one take turns.
class EngineObject {
 public:
  EngineObject(const std::string& device, bool validate) {
    EngineOptions options;
    options.device = device;
    options.validate = validate;
    nb::gil_scoped_release released;
    engine_.emplace(unwrap(Engine::create(options)));
  }

  nb::dict device() {
    std::lock_guard lock(mutex_);
    return device_dict(engine().device());
  }
  std::uint64_t validation_messages() {
    std::lock_guard lock(mutex_);
    return engine().validation_message_count();
  }
  nb::dict last_stats() {
    std::lock_guard lock(mutex_);
    return stats_dict(stats_);
  }

  void upload(VolumeObject& volume) {
    nb::gil_scoped_release released;
    std::lock_guard lock(mutex_);
    ensure_uploaded(volume);
  }

  ImageArray render(VolumeObject& volume, const std::string& scene_json, const std::string& base_dir) {
    const Scene scene = parse_scene(scene_json, "vkvol.render", base_dir);
    Image image;
    {
      nb::gil_scoped_release released;
      const ResolvedScene r = unwrap(volume.resolve(scene, scene_json));
      std::lock_guard lock(mutex_);
      ensure_uploaded(volume);
      RenderStats stats;
      image = unwrap(engine().render(r.tf, r.camera, r.lights, r.settings, &stats));
      stats_ = stats;
    }
    return to_array(std::move(image));
  }

  nb::dict plan(VolumeObject& volume, const std::string& scene_json, const std::string& base_dir) {
    const Scene scene = parse_scene(scene_json, "vkvol.plan", base_dir);
    std::optional<ResolvedScene> r;
    RenderPlan plan;
    {
      nb::gil_scoped_release released;
      r = unwrap(volume.resolve(scene, scene_json));
      std::lock_guard lock(mutex_);
      ensure_uploaded(volume);
      plan = unwrap(engine().plan(r->tf, r->camera, r->lights, r->settings));
    }
    return plan_dict(plan, *r);
  }

  void close() {
    nb::gil_scoped_release released;
    std::lock_guard lock(mutex_);
    engine_.reset();
  }

 private:
  Engine& engine() {
    if (!engine_) raise(ErrorCode::InvalidArgument, "the renderer is closed");
    return *engine_;
  }
  void ensure_uploaded(VolumeObject& volume) {
    if (uploaded_ == volume.id()) return;
    unwrap(engine().set_volume(volume.view()));
    uploaded_ = volume.id();
  }

  std::mutex mutex_;
  std::optional<Engine> engine_;
  std::uint64_t uploaded_ = 0;
  RenderStats stats_;
};

std::optional<AnatomicalFrame> parse_anatomy(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  if (*name == "ras") return AnatomicalFrame::ras();
  if (*name == "lps") return AnatomicalFrame::lps();
  raise(ErrorCode::InvalidArgument, "anatomy must be 'ras', 'lps' or None, not '" + printable(*name) + "'");
}

glm::dvec3 vec3(const std::tuple<double, double, double>& t) { return {std::get<0>(t), std::get<1>(t), std::get<2>(t)}; }
std::tuple<double, double, double> tuple3(glm::dvec3 v) { return {v.x, v.y, v.z}; }

}  // namespace
}  // namespace vkvol::python

NB_MODULE(_vkvol, m) {
  using namespace vkvol;
  using namespace vkvol::python;
  m.doc() = "vkvol's native module; use the vkvol package, which wraps it.";
  register_errors(m);
  m.attr("__version__") = VKVOL_VERSION_STRING;

  nb::class_<VolumeObject>(m, "Volume",
                           "A scalar volume: a 3-D array indexed [z, y, x] with its spacing and origin in world "
                           "(x, y, z) order. The array is read where it lies; keep it unchanged while the volume is in use.")
      .def_prop_ro("array", &VolumeObject::array, "The voxels, indexed [z, y, x] (read-only for a loaded volume).")
      .def_prop_ro("shape", [](const VolumeObject& v) {
        const glm::ivec3 d = v.view().dims;
        return std::make_tuple(d.z, d.y, d.x);
      }, "(nz, ny, nx)")
      .def_prop_ro("dims", [](const VolumeObject& v) {
        const glm::ivec3 d = v.view().dims;
        return std::make_tuple(d.x, d.y, d.z);
      }, "(nx, ny, nz): voxels along world x, y, z")
      .def_prop_ro("spacing", [](const VolumeObject& v) { return tuple3(v.view().spacing); }, "(sx, sy, sz)")
      .def_prop_ro("origin", [](const VolumeObject& v) { return tuple3(v.view().origin); }, "(x, y, z) of voxel [0, 0, 0]")
      .def_prop_ro("dtype", [](const VolumeObject& v) { return std::string(dtype_name(v.view().type)); })
      .def_prop_ro("anatomy", [](const VolumeObject& v) -> std::optional<std::string> {
        if (!v.view().anatomy) return std::nullopt;
        if (*v.view().anatomy == AnatomicalFrame::ras()) return "ras";
        if (*v.view().anatomy == AnatomicalFrame::lps()) return "lps";
        return "oblique";
      }, "'ras' or 'lps' when the volume says where the patient is; None otherwise")
      .def_prop_ro("description", &VolumeObject::description)
      .def_prop_ro("bounds", [](const VolumeObject& v) {
        const Box b = v.view().bounds();
        return std::make_tuple(tuple3(b.min), tuple3(b.max));
      }, "((x0, y0, z0), (x1, y1, z1)): the box of the voxel centres")
      .def("value_range", [](VolumeObject& v) {
        nb::gil_scoped_release released;
        const Histogram& h = v.histogram();
        return std::make_tuple(h.value_min(), h.value_max());
      }, "The smallest and largest finite value.");

  // Volumes are made here rather than by a constructor: the Python layer converts what a view
  // cannot take first and passes the anatomy by name.
  m.def("make_volume", [](nb::object array, std::tuple<double, double, double> spacing,
                          std::tuple<double, double, double> origin, std::optional<std::string> anatomy,
                          std::string description) {
    // No implicit conversion: a copy made here would be a copy the caller did not ask for (the
    // Python layer converts what needs it, and says so).
    AnyArray view;
    if (!nb::try_cast(array, view, /*convert=*/false))
      raise(ErrorCode::InvalidArgument, "the volume must be an array on the CPU (numpy, or any with the buffer protocol or DLPack)");
    return new VolumeObject(array, view, vec3(spacing), vec3(origin), parse_anatomy(anatomy), std::move(description));
  }, "array"_a, "spacing"_a, "origin"_a, "anatomy"_a, "description"_a, nb::rv_policy::take_ownership);

  m.def("load", [](const std::string& source, int component) {
    LoadOptions options;
    options.component = component;
    std::optional<Volume> v;
    {
      nb::gil_scoped_release released;
      v = unwrap(load_volume(source, options));
    }
    return new VolumeObject(std::move(*v));
  }, "source"_a, "component"_a = -1, nb::rv_policy::take_ownership);

  m.def("load_scene_volume", [](const std::string& scene_json, const std::string& base_dir) {
    const Scene scene = parse_scene(scene_json, "the scene", base_dir);
    std::optional<Volume> v;
    {
      nb::gil_scoped_release released;
      v = unwrap(load_volume(scene.volume, scene.load));
    }
    return new VolumeObject(std::move(*v));
  }, "scene_json"_a, "base_dir"_a, nb::rv_policy::take_ownership);

  m.def("check_scene_file", [](const std::string& path) {
    const Scene scene = unwrap(load_scene_file(path));
    return scene.warnings;
  }, "path"_a, "Reads and checks a scene file as `vkvol render` would; returns its warnings.");
  m.def("check_scene", [](const std::string& json, const std::string& source, const std::string& base_dir) {
    parse_scene(json, source, base_dir);
  }, "json"_a, "source"_a, "base_dir"_a);
  m.def("check_transfer_function", [](const std::string& json, const std::string& source) {
    unwrap(TransferFunction::from_json(json, source));
  }, "json"_a, "source"_a);

  nb::class_<EngineObject>(m, "Engine")
      .def(nb::init<const std::string&, bool>(), "device"_a = "", "validate"_a = false)
      .def_prop_ro("device", &EngineObject::device)
      .def_prop_ro("validation_message_count", &EngineObject::validation_messages)
      .def_prop_ro("last_stats", &EngineObject::last_stats)
      .def("upload", &EngineObject::upload, "volume"_a)
      .def("render", &EngineObject::render, "volume"_a, "scene_json"_a, "base_dir"_a)
      .def("plan", &EngineObject::plan, "volume"_a, "scene_json"_a, "base_dir"_a)
      .def("close", &EngineObject::close);

  m.def("reference", [](VolumeObject& volume, const std::string& scene_json, const std::string& base_dir,
                        double step, int threads) {
    const Scene scene = parse_scene(scene_json, "vkvol.reference", base_dir);
    Image image;
    {
      nb::gil_scoped_release released;
      const ResolvedScene r = unwrap(volume.resolve(scene, scene_json));
      ReferenceOptions options;
      options.step_world = step;
      options.threads = threads;
      image = unwrap(render_reference(volume.reference_volume(), r.tf, r.camera, r.lights, r.settings, options));
    }
    return to_array(std::move(image));
  }, "volume"_a, "scene_json"_a, "base_dir"_a, "step"_a = 0.0, "threads"_a = 0);

  m.def("devices", [] {
    std::vector<DeviceInfo> list;
    {
      nb::gil_scoped_release released;
      list = unwrap(Engine::list_devices());
    }
    nb::list out;
    for (const DeviceInfo& d : list) out.append(device_dict(d));
    return out;
  });

  m.def("presets", [] {
    nb::list out;
    for (const Preset& p : presets()) out.append(nb::make_tuple(std::string(p.name), std::string(p.summary)));
    return out;
  });

  m.def("write_image", [](const std::string& path, const nb::ndarray<const float, nb::shape<-1, -1, 4>, nb::c_contig, nb::device::cpu>& image,
                          bool exr_float) {
    const Image copy = from_array(image);
    nb::gil_scoped_release released;
    unwrap(write_image(path, copy, exr_float ? ExrPixelType::Float : ExrPixelType::Half));
  }, "path"_a, "image"_a, "exr_float"_a = true);

  m.def("read_exr", [](const std::string& path) {
    std::optional<Image> image;
    {
      nb::gil_scoped_release released;
      image = unwrap(read_exr(path));
    }
    return to_array(std::move(*image));
  }, "path"_a);
}
