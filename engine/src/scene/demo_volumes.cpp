// Built-in procedural volumes. Each is a pure function of the world position over [-1,1]^3,
// so any resolution samples the same field.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "vkvol/volume_io.h"

namespace vkvol {
namespace {

constexpr std::string_view kPrefix = "demo:";

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// A 32-bit integer hash (lowbias32); deterministic on every platform, unlike std::rand.
std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
double hash_unit(std::uint32_t a, std::uint32_t b = 0, std::uint32_t c = 0) {
  return double(hash32(a ^ hash32(b ^ hash32(c + 0x9e3779b9U)))) / 4294967295.0;
}

// Value noise on an integer lattice with smooth (C1) interpolation.
double value_noise(glm::dvec3 p) {
  const glm::dvec3 f = glm::floor(p);
  const glm::dvec3 t = p - f;
  const glm::dvec3 w = t * t * (3.0 - 2.0 * t);
  auto lattice = [&](int dx, int dy, int dz) {
    return hash_unit(std::uint32_t(int(f.x) + dx + 1000), std::uint32_t(int(f.y) + dy + 1000),
                     std::uint32_t(int(f.z) + dz + 1000));
  };
  double x[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) x[dz][dy] = lattice(0, dy, dz) + w.x * (lattice(1, dy, dz) - lattice(0, dy, dz));
  const double y0 = x[0][0] + w.y * (x[0][1] - x[0][0]);
  const double y1 = x[1][0] + w.y * (x[1][1] - x[1][0]);
  return y0 + w.z * (y1 - y0);
}

struct Blob {
  glm::dvec3 center;
  double radius, density;
};

// A cumulus-like heap: blobs spread wide and flattened towards the base (y = −0.45).
const std::array<Blob, 36>& cloud_blobs() {
  static const std::array<Blob, 36> blobs = [] {
    std::array<Blob, 36> b{};
    for (std::uint32_t i = 0; i < b.size(); ++i) {
      const double h = hash_unit(i, 2);
      b[i].center = glm::dvec3(hash_unit(i, 1) * 1.2 - 0.6, -0.4 + 0.75 * h * h, hash_unit(i, 3) * 1.0 - 0.5);
      b[i].radius = 0.08 + 0.14 * hash_unit(i, 4) * (1.0 - 0.5 * h);
      b[i].density = 0.5 + 0.5 * hash_unit(i, 5);
    }
    return b;
  }();
  return blobs;
}

double cloud(glm::dvec3 p) {
  double sum = 0.0;
  for (const Blob& b : cloud_blobs()) {
    const glm::dvec3 d = p - b.center;
    // Past 7.5 radii a blob adds < 1e-12 of its density, far below a float voxel's precision.
    const double x = glm::dot(d, d) / (2.0 * b.radius * b.radius);
    if (x < 28.0) sum += b.density * std::exp(-x);
  }
  // Three octaves of value noise erode the blobs' edges into wisps.
  const double noise = 0.5 * value_noise(p * 3.0 + 17.0) + 0.3 * value_noise(p * 7.0 + 5.0) +
                       0.2 * value_noise(p * 15.0 + 11.0);
  sum *= 0.35 + 1.3 * noise;
  // 1 - exp(-x) clamps to [0,1) smoothly instead of cutting the densest cores flat; the
  // smoothstep leaves clear air between the blobs.
  const double density = smoothstep(0.1, 1.0, 1.0 - std::exp(-1.5 * sum));
  double fade = 1.0;
  for (int a = 0; a < 3; ++a) fade *= smoothstep(0.0, 0.2, 1.0 - std::fabs(p[a]));
  return density * fade;
}

// Marschner & Lobb 1994, eq. 1 with fM = 6, alpha = 0.25.
double marschner_lobb(glm::dvec3 p) {
  constexpr double kFm = 6.0, kAlpha = 0.25, kPi = std::numbers::pi;
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  const double rho_r = std::cos(2.0 * kPi * kFm * std::cos(kPi * r / 2.0));
  return (1.0 - std::sin(kPi * p.z / 2.0) + kAlpha * (1.0 + rho_r)) / (2.0 * (1.0 + kAlpha));
}

// The wax block of Kniss et al. 2002: a slab with rounded edges (a rounded box's signed distance),
// 1 inside, 0 outside, a smooth 0.04 edge.
double wax(glm::dvec3 p) {
  const glm::dvec3 half(0.55, 0.35, 0.45);
  constexpr double kRound = 0.08;
  const glm::dvec3 q = glm::abs(p) - (half - kRound);
  const double distance = glm::length(glm::max(q, 0.0)) + std::min(std::max({q.x, q.y, q.z}), 0.0) - kRound;
  return 1.0 - smoothstep(-0.02, 0.02, distance);
}

double shell(glm::dvec3 p) {
  constexpr double kRadius = 0.6, kHalfThickness = 0.075, kEdge = 0.05;
  const double r = glm::length(p);
  const double inner = kRadius - kHalfThickness, outer = kRadius + kHalfThickness;
  return smoothstep(inner - kEdge / 2, inner + kEdge / 2, r) *
         (1.0 - smoothstep(outer - kEdge / 2, outer + kEdge / 2, r));
}

struct Demo {
  std::string_view name;
  double (*field)(glm::dvec3);
};
constexpr Demo kDemos[] = {{"cloud", cloud}, {"marschner-lobb", marschner_lobb}, {"shell", shell}, {"wax", wax}};

}  // namespace

bool is_demo_source(std::string_view s) { return s.substr(0, kPrefix.size()) == kPrefix; }

std::vector<std::string_view> demo_volume_names() {
  std::vector<std::string_view> names;
  for (const Demo& d : kDemos) names.push_back(d.name);
  return names;
}

Result<Volume> make_demo_volume(std::string_view spec) {
  const std::string spec_s(spec);
  if (!is_demo_source(spec))
    return make_error(ErrorCode::InvalidArgument, "'" + spec_s + "' is not a demo volume (demo:NAME)");
  std::string_view rest = spec.substr(kPrefix.size());
  std::string_view name = rest, query;
  if (const std::size_t q = rest.find('?'); q != std::string_view::npos) {
    name = rest.substr(0, q);
    query = rest.substr(q + 1);
  }
  int n = 64;
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view param = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    if (param.substr(0, 2) != "n=")
      return make_error(ErrorCode::InvalidArgument,
                        spec_s + ": unknown parameter '" + std::string(param) + "'; the only parameter is n");
    const std::string_view value = param.substr(2);
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec != std::errc() || end != value.data() + value.size() || value.empty() || n < 2 || n > 1024)
      return make_error(ErrorCode::InvalidArgument,
                        spec_s + ": n must be an integer from 2 to 1024, got '" + std::string(value) + "'");
  }
  double (*field)(glm::dvec3) = nullptr;
  std::string names;
  for (const Demo& d : kDemos) {
    if (d.name == name) field = d.field;
    names += (names.empty() ? "" : ", ") + std::string(d.name);
  }
  if (!field)
    return make_error(ErrorCode::InvalidArgument,
                      spec_s + ": unknown demo volume '" + std::string(name) + "'; available: " + names);

  const double step = 2.0 / double(n - 1);
  VKVOL_ASSIGN(Volume volume, Volume::create(glm::ivec3(n), VoxelType::Float32, glm::dvec3(step), glm::dvec3(-1.0)));
  float* out = reinterpret_cast<float*>(volume.data());
  // -1 + 2i/(n-1) rather than -1 + i*step: grids whose sizes share points hit them exactly.
  auto coord = [n](int i) { return -1.0 + 2.0 * double(i) / double(n - 1); };
  // Slabs of z on every core: each voxel is a pure function of its position, so the result does
  // not depend on the split.
  auto fill = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          out[(std::size_t(k) * std::size_t(n) + std::size_t(j)) * std::size_t(n) + std::size_t(i)] =
              static_cast<float>(std::clamp(field({coord(i), coord(j), coord(k)}), 0.0, 1.0));
  };
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, std::max(1, n / 8));
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(fill, n * t / threads, n * (t + 1) / threads);
  fill(0, n / threads);
  for (std::thread& w : workers) w.join();
  volume.update_range();
  volume.description = "demo:" + std::string(name) + " (n=" + std::to_string(n) + ")";
  return volume;
}

}  // namespace vkvol
