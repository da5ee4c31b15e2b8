// The public API with random values: a volume (any element type, layout and extent), a camera,
// lights, render settings and a transfer function decoded from the input bytes, through
// Engine::set_volume, plan() and render(). Every call must return a value or an Error naming the
// problem: no crash, no sanitizer report, no validation message, and no NaN in an image.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "vkvol/engine.h"
#include "vkvol/volume_view.h"

namespace {

using namespace vkvol;

// Reads the input as a stream of choices. Past its end every read is the same ordinary byte, one
// that picks the common case of every choice below (valid, in range), so a short input renders.
class Choices {
 public:
  Choices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : kOrdinary; }
  int in(int lo, int hi) { return lo + int(byte() % unsigned(hi - lo + 1)); }  // hi - lo < 256
  bool flag() { return byte() & 1; }
  // Mostly a value in [lo, hi] (ranges reach a little past what is valid); one time in 32 one of
  // the values that break arithmetic. Rare enough that most inputs render, so the renderer is
  // exercised and not only the checks in front of it.
  double number(double lo, double hi) {
    static constexpr double kSpecial[] = {0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300,
                                          std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::quiet_NaN(), 1e-9, 16384.0, -1.0};
    const std::uint8_t kind = byte();
    if (kind < 8) return kSpecial[(kind + byte()) % (sizeof kSpecial / sizeof kSpecial[0])];
    return lo + (hi - lo) * double(std::uint16_t(byte() | (byte() << 8))) / 65535.0;
  }
  glm::dvec3 vec(double lo, double hi) { return {number(lo, hi), number(lo, hi), number(lo, hi)}; }

 private:
  static constexpr std::uint8_t kOrdinary = 149;
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

Engine& engine() {
  static Engine* e = [] {
    EngineOptions options;
    options.validate = std::getenv("VKVOL_FUZZ_NO_VALIDATION") == nullptr;
    options.on_validation_message = [](const std::string& message) {
      std::fprintf(stderr, "validation message: %s\n", message.c_str());
      std::abort();
    };
    auto created = Engine::create(options);
    if (!created.ok()) {
      std::fprintf(stderr, "cannot create an engine: %s\n", created.error().message.c_str());
      std::abort();
    }
    return new Engine(std::move(created).value());
  }();
  return *e;
}

// A volume in memory this harness owns, with strides of either sign and padding.
struct OwnedVolume {
  std::vector<std::uint8_t> bytes;
  VolumeView view;
};

OwnedVolume volume(Choices& c) {
  OwnedVolume v;
  v.view.type = ElementType(c.in(0, 63) == 0 ? 9 : c.in(0, 8));  // 9 is out of range
  const std::size_t element = std::max<std::size_t>(element_size_bytes(v.view.type), 1);
  v.view.dims = {c.in(1, 12), c.in(1, 12), c.in(1, 12)};
  if (c.in(0, 31) == 0) v.view.dims.x = -c.in(0, 3);
  const glm::ivec3 d = glm::max(v.view.dims, glm::ivec3(1));
  const int pad = c.in(0, 2);  // extra elements between neighbours along x
  const std::int64_t sx = std::int64_t(element) * (1 + pad), sy = sx * d.x, sz = sy * d.y;
  v.bytes.resize(std::size_t(sz) * std::size_t(d.z));
  // The voxels come from a generator the input seeds, not from the input itself (it would take
  // kilobytes): values spread over the type's range, or raw bit patterns, which for the float
  // types include NaN and infinities that the upload's rule must absorb.
  std::uint64_t state = 0x9E3779B97F4A7C15ull ^ (std::uint64_t(c.byte()) << 8 | c.byte());
  auto next = [&] {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return state;
  };
  const bool raw = c.in(0, 7) == 0;
  for (std::size_t at = 0; at + element <= v.bytes.size(); at += std::size_t(sx)) {
    std::uint64_t bits = next();
    if (!raw) {
      const double u = double(bits >> 11) / double(1ull << 53);  // [0, 1)
      switch (v.view.type) {
        case ElementType::Int8: { const auto x = std::int8_t(u * 255.0 - 128.0); std::memcpy(&bits, &x, 1); break; }
        case ElementType::UInt8: bits = std::uint8_t(u * 256.0); break;
        case ElementType::Int16: { const auto x = std::int16_t(u * 65535.0 - 32768.0); std::memcpy(&bits, &x, 2); break; }
        case ElementType::UInt16: bits = std::uint16_t(u * 65536.0); break;
        case ElementType::Int32: { const auto x = std::int32_t(u * 4.0e9 - 2.0e9); std::memcpy(&bits, &x, 4); break; }
        case ElementType::UInt32: bits = std::uint32_t(u * 4.0e9); break;
        case ElementType::Float16: bits = glm::packHalf1x16(float(u * 1000.0)); break;
        case ElementType::Float32: { const auto x = float(u); std::memcpy(&bits, &x, 4); break; }
        default: { const double x = u * 1e6; std::memcpy(&bits, &x, 8); break; }
      }
    }
    std::memcpy(&v.bytes[at], &bits, element);
  }
  v.view.data = c.in(0, 63) == 0 ? nullptr : v.bytes.data();
  const bool flip_y = c.flag();
  v.view.strides = {sx, flip_y ? -sy : sy, sz};
  if (flip_y && v.view.data) v.view.data = v.bytes.data() + std::size_t(sy) * std::size_t(d.y - 1);
  v.view.spacing = c.flag() ? glm::dvec3(1.0 / 8.0) : c.vec(-0.05, 2.0);
  v.view.origin = c.flag() ? glm::dvec3(-0.5) : c.vec(-10.0, 10.0);
  return v;
}

Camera camera(Choices& c, const Box& box) {
  Camera cam;
  if (c.in(0, 3) != 0) {
    const glm::dvec3 dir = c.vec(-1.0, 1.0);
    cam = Camera::fit(box, dir, c.flag() ? Projection::Perspective : Projection::Orthographic, c.number(0.25, 4.0));
  } else {
    cam.projection = Projection(c.in(0, 31) == 0 ? 2 : c.in(0, 1));
    cam.position = c.vec(-5.0, 5.0);
    cam.target = c.vec(-1.0, 1.0);
  }
  if (c.in(0, 7) == 0) cam.up = c.vec(-1.0, 1.0);
  if (c.in(0, 7) == 0) cam.fov_y_deg = c.number(-10.0, 200.0);
  if (c.in(0, 7) == 0) cam.ortho_height = c.number(-1.0, 5.0);
  if (c.in(0, 7) == 0) cam.near_plane = c.number(-1.0, 10.0);
  if (c.in(0, 7) == 0) cam.far_plane = c.number(-1.0, 10.0);
  return cam;
}

std::vector<Light> lights(Choices& c) {
  std::vector<Light> out(std::size_t(c.in(0, 15) == 0 ? c.in(0, 2) : 1));  // the lit techniques take one
  for (Light& l : out) {
    l.type = LightType(c.in(0, 31) == 0 ? 2 : c.in(0, 1));
    l.space = LightSpace(c.in(0, 31) == 0 ? 2 : c.in(0, 1));
    if (c.flag()) l.direction = c.vec(-1.0, 1.0);
    if (c.flag()) l.position = c.vec(-5.0, 5.0);
    if (c.flag()) l.color = c.vec(-0.05, 2.0);
    if (c.flag()) l.intensity = c.number(-0.1, 100.0);
  }
  return out;
}

RenderSettings settings(Choices& c) {
  RenderSettings s;
  s.technique = Technique(c.in(0, 31) == 0 ? 4 : c.in(0, 3));
  s.width = c.in(0, 63) == 0 ? 0 : c.in(1, 40);
  s.height = c.in(0, 63) == 0 ? 0 : c.in(1, 40);
  s.slices = c.in(-1, 96);
  if (c.in(0, 7) == 0) s.sample_distance_world = c.number(-0.1, 0.5);
  if (c.flag()) s.background = {c.number(-0.02, 2.0), c.number(0.0, 1.0), c.number(0.0, 1.0), c.number(-0.02, 1.02)};
  s.precision = Precision(c.in(0, 31) == 0 ? 3 : c.in(0, 2));
  if (c.in(0, 3) == 0) s.light_buffer_width = c.in(-1, 40), s.light_buffer_height = c.in(-1, 40);
  if (c.in(0, 3) == 0) s.phase_g = c.number(-1.05, 1.05);
  if (c.in(0, 3) == 0) s.termination_opacity = c.number(-0.05, 1.05);
  if (c.in(0, 3) == 0) {
    const glm::dvec3 min = c.vec(-1.0, 1.0);
    s.crop = CropBox{min, min + c.vec(-0.05, 2.0)};
  }
  const int planes = c.in(0, 3) == 0 ? (c.in(0, 15) == 0 ? c.in(7, 8) : c.in(0, 6)) : 0;
  for (int i = 0; i < planes; ++i) s.clip_planes.push_back({c.vec(-1.0, 1.0), c.number(-1.0, 1.0)});
  return s;
}

TransferFunction transfer_function(Choices& c) {
  TransferFunction tf;
  tf.normalized = c.flag();
  tf.reference_length = c.number(-0.01, 1.0);
  const int n = c.in(0, 5);
  double value = c.number(-1.0, 100.0);
  for (int i = 0; i < n; ++i) {
    ControlPoint p;
    p.value = value;
    value += c.number(-0.5, 100.0);  // ascending, now and then not
    p.color = c.vec(-0.02, 1.02);
    p.alpha = c.number(-0.02, 1.02);
    if (c.in(0, 3) == 0) p.transport = c.vec(-0.5, 2.0);
    tf.points.push_back(p);
  }
  if (c.in(0, 3) == 0) tf.surface = {c.number(-0.5, 1.5), c.number(-1.0, 10.0), c.number(-1.0, 10.0), c.number(-1.0, 2.0),
                                     c.number(-1.0, 200.0)};
  if (c.in(0, 3) == 0)
    tf.indirect = {IndirectModel(c.in(0, 2)), c.number(-10.0, 120.0), c.number(-1.0, 2.0), BlurRule(c.in(0, 2))};
  return tf;
}

// With VKVOL_FUZZ_REPORT set, how far inputs got, printed at exit: a harness whose inputs all
// fail validation would exercise nothing behind it.
struct Outcomes {
  long long inputs = 0, volumes = 0, plans = 0, renders = 0;
  ~Outcomes() {
    if (std::getenv("VKVOL_FUZZ_REPORT"))
      std::printf("inputs %lld: volume accepted %lld, plan %lld, image %lld\n", inputs, volumes, plans, renders);
  }
} outcomes;

void check(const Error& e) {
  if (e.message.empty()) {
    std::fprintf(stderr, "an error without a message (code %s)\n", to_string(e.code));
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Choices c(data, size);
  Engine& e = engine();
  const OwnedVolume v = volume(c);
  ++outcomes.inputs;
  if (auto r = e.set_volume(v.view); !r.ok()) check(r.error());
  else ++outcomes.volumes;
  const bool valid_volume = v.view.validate().ok();
  const Box box = valid_volume ? v.view.bounds() : Box{};
  const TransferFunction tf = transfer_function(c);
  const Camera cam = camera(c, box);
  const std::vector<Light> ls = lights(c);
  const RenderSettings s = settings(c);
  if (auto plan = e.plan(tf, cam, ls, s); !plan.ok()) check(plan.error());
  else ++outcomes.plans;
  auto image = e.render(tf, cam, ls, s);
  if (!image.ok()) {
    check(image.error());
  } else if (++outcomes.renders; !image->all_finite()) {
    std::fprintf(stderr, "render returned a non-finite pixel\n");
    std::abort();
  } else if (image->width != s.width || image->height != s.height) {
    std::fprintf(stderr, "render returned %dx%d for %dx%d\n", image->width, image->height, s.width, s.height);
    std::abort();
  }
  return 0;
}
