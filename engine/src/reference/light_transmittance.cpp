#include "reference/light_transmittance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "reference/sharp_steps.h"

namespace vkvol::reference {
namespace {

// Distance along `dir` from `p` to where the ray leaves the box (0 if it starts outside going out).
double exit_distance(const Box& box, glm::dvec3 p, glm::dvec3 dir) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) t = std::min(t, (box.max[a] - p[a]) / dir[a]);
    if (dir[a] < 0.0) t = std::min(t, (box.min[a] - p[a]) / dir[a]);
  }
  return std::isfinite(t) ? std::max(t, 0.0) : 0.0;
}

// σ at a world point; nothing outside the medium's region.
double extinction(const Volume& volume, const TransferTable& table, const MediumRegion& region, glm::dvec3 p) {
  return region.contains(p) ? table.lookup(volume.sample_voxel(volume.world_to_voxel(p))).a : 0.0;
}

void perpendicular_basis(glm::dvec3 n, glm::dvec3& e1, glm::dvec3& e2) {
  const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  e1 = glm::normalize(glm::cross(n, helper));
  e2 = glm::cross(n, e1);
}

// The bundle's frame: where its rays start, their axis and half-width, how far they go.
struct Bundle {
  glm::dvec3 origin, axis, e1, e2;
  double half_width;  // directional: world units; point: tan units
  double length;
  double width_at_volume;  // the bundle's width where it meets the volume's centre, world units
};

Bundle bundle_for(const Volume& volume, const Light& light) {
  const Box box = volume.bounds();
  const glm::dvec3 c = box.center();
  const double r = std::max(0.5 * box.diagonal(), 1e-12);
  Bundle b{};
  if (light.type == LightType::Directional) {
    b.axis = glm::normalize(light.direction);
    perpendicular_basis(b.axis, b.e1, b.e2);
    b.half_width = r;
    b.origin = c - b.axis * r;
    b.length = 2.0 * r;
    b.width_at_volume = 2.0 * r;
  } else {
    const glm::dvec3 to_c = c - light.position;
    const double dist = glm::length(to_c);
    b.axis = dist > 0.0 ? to_c / dist : glm::dvec3(0, -1, 0);
    perpendicular_basis(b.axis, b.e1, b.e2);
    // Rays through the sphere's silhouette; from inside the sphere, a 160° bundle (the rest
    // falls back to direct marching).
    b.half_width = dist > r * 1.0001 ? 1.02 * r / std::sqrt(dist * dist - r * r) : std::tan(glm::radians(80.0));
    b.origin = light.position;
    b.length = dist + r;
    b.width_at_volume = 2.0 * b.half_width * std::max(dist, r);
  }
  return b;
}

// [t_in, t_out] of origin + t·d inside the box; empty (t_in >= t_out) if it misses.
void box_interval(const Box& box, glm::dvec3 o, glm::dvec3 d, double& t_in, double& t_out) {
  t_in = 0.0;
  t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) t_out = -1.0;
      continue;
    }
    double t0 = (box.min[a] - o[a]) / d[a], t1 = (box.max[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
}

}  // namespace

double optical_depth_to_light(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                              const Light& light, glm::dvec3 p, double h) {
  glm::dvec3 towards;
  double length;
  const Box& box = region.box;
  if (light.type == LightType::Directional) {
    towards = -glm::normalize(light.direction);
    length = exit_distance(box, p, towards);
  } else {
    const glm::dvec3 d = light.position - p;
    const double dist = glm::length(d);
    if (!(dist > 0.0)) return 0.0;
    towards = d / dist;
    length = std::min(dist, exit_distance(box, p, towards));
  }
  auto sigma = [&](double t) { return extinction(volume, table, region, p + towards * t); };
  auto middle = [&](double s) { return 0.5 * (s + std::min(s + h, length)); };
  double current = sigma(middle(0.0)), before = current, tau = 0.0;
  for (double s = 0.0; s < length; s += h) {
    const double e = std::min(s + h, length), after = e < length ? sigma(middle(e)) : 0.0;
    tau += step_depth(sigma, s, e, current, substeps(e - s, before, current, after));
    before = current;
    current = after;
  }
  return tau;
}

int TransmittanceGrid::rays_for(const Volume& volume, const MajorantGrid& majorants, const Light& light,
                                double pixel_world, double step_world, double finer) {
  const glm::dvec3 spacing = volume.spacing();
  double finest = std::min({spacing.x, spacing.y, spacing.z});
  if (pixel_world > 0.0) finest = std::min(finest, pixel_world);
  finest /= finer;
  const Bundle bundle = bundle_for(volume, light);
  const double wanted = std::ceil(kRaysPerFinest * bundle.width_at_volume / finest) + 1.0;
  // Stored values ≈ the medium's volume over each ray's cross-section times the step.
  const double occupied = majorants.occupied_volume();
  const double affordable =
      occupied > 0.0 ? bundle.width_at_volume * std::sqrt(kMaxStoredValues * step_world / occupied) + 1.0 : wanted;
  const double rays = std::min(wanted, affordable);
  return int(std::clamp(rays, std::min(kMinRays * finer, double(kMaxRays)), double(kMaxRays)));
}

TransmittanceGrid TransmittanceGrid::build(const Volume& volume, const TransferTable& table, const MediumRegion& region,
                                           const MajorantGrid& majorants, const Light& light, int rays_per_side,
                                           double step_world, int threads) {
  TransmittanceGrid g;
  g.volume_ = &volume;
  g.table_ = table;
  g.region_ = region;
  g.majorants_ = majorants;
  g.light_ = light;
  g.step_ = step_world;
  g.rays_ = std::max(rays_per_side, 2);
  const Bundle bundle = bundle_for(volume, light);
  g.origin_ = bundle.origin;
  g.axis_ = bundle.axis;
  g.e1_ = bundle.e1;
  g.e2_ = bundle.e2;
  g.half_width_ = bundle.half_width;
  g.steps_ = int(std::ceil(bundle.length / step_world)) + 1;
  g.rows_.resize(std::size_t(g.rays_));
  const Box box = volume.bounds();
  const double h = step_world;
  // A run of unchanged steps shorter than this joins the spans either side: fewer spans to
  // search, at a few repeated values.
  constexpr int kJoinGap = 8;

  std::atomic<int> next{0};
  auto work = [&] {
    for (int j = next++; j < g.rays_; j = next++) {
      Row& row = g.rows_[std::size_t(j)];
      row.ray_spans.reserve(std::size_t(g.rays_) + 1);
      for (int i = 0; i < g.rays_; ++i) {
        row.ray_spans.push_back(std::uint32_t(row.spans.size()));
        const double a = -g.half_width_ + 2.0 * g.half_width_ * i / (g.rays_ - 1);
        const double b = -g.half_width_ + 2.0 * g.half_width_ * j / (g.rays_ - 1);
        glm::dvec3 o, d;
        if (light.type == LightType::Directional) {
          o = g.origin_ + g.e1_ * a + g.e2_ * b;
          d = g.axis_;
        } else {
          o = g.origin_;
          d = glm::normalize(g.axis_ + g.e1_ * a + g.e2_ * b);
        }
        double t_in, t_out;
        box_interval(box, o, d, t_in, t_out);
        t_out = std::min(t_out, (g.steps_ - 1) * h);
        if (!(t_in < t_out)) continue;
        const std::size_t first_span = row.spans.size();
        auto sigma = [&](double t) { return extinction(volume, table, region, o + d * t); };
        auto middle = [&](int k) { return sigma((k - 0.5) * h); };
        double tau = 0.0, before = 0.0, current = 0.0;  // σ at steps k − 1 and k's midpoints
        int next_k = 1;
        // Step k's value integrates over ((k − 1)h, kh); only steps that overlap bricks with a
        // positive majorant can change it, each taken once.
        majorants.traverse(o, d, t_in, t_out, [&](double ta, double tb, double sigma_max) {
          if (!(sigma_max > 0.0)) return true;
          const int k_begin = std::max(next_k, int(std::floor(ta / h)) + 1);
          const int k_end = std::min(g.steps_, int(std::ceil(tb / h)) + 1);
          for (int k = k_begin; k < k_end; ++k) {
            // Following the previous step, its samples are at hand.
            if (k != next_k || k == 1) {
              before = middle(k - 1);
              current = middle(k);
            }
            const double after = middle(k + 1);
            const double depth = step_depth(sigma, (k - 1) * h, k * h, current, substeps(h, before, current, after));
            before = current;
            current = after;
            next_k = k + 1;
            if (!(depth > 0.0)) continue;
            tau += depth;
            const float value = float(std::exp(-tau));
            Span* last = row.spans.size() > first_span ? &row.spans.back() : nullptr;
            if (last && k - (last->first + last->count) <= kJoinGap) {
              const float held = row.values.back();
              while (last->first + last->count < k) {
                row.values.push_back(held);
                ++last->count;
              }
            } else {
              row.spans.push_back({k, 0, std::uint32_t(row.values.size())});
              last = &row.spans.back();
            }
            row.values.push_back(value);
            ++last->count;
          }
          return true;
        });
      }
      row.ray_spans.push_back(std::uint32_t(row.spans.size()));
      row.spans.shrink_to_fit();
      row.values.shrink_to_fit();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return g;
}

std::size_t TransmittanceGrid::stored_values() const {
  std::size_t n = 0;
  for (const Row& row : rows_) n += row.values.size();
  return n;
}

void TransmittanceGrid::values(int u, int v, int k0, int k1, double& t0, double& t1) const {
  const Row& row = rows_[std::size_t(v)];
  const auto begin = row.spans.begin() + row.ray_spans[std::size_t(u)];
  const auto end = row.spans.begin() + row.ray_spans[std::size_t(u) + 1];
  // The last span starting at or before k0; k1 = k0 or k0 + 1 lies in it or starts the next.
  auto it = std::upper_bound(begin, end, k0, [](int step, const Span& span) { return step < span.first; });
  // T at step k, given the first span starting after k (none before it: unattenuated).
  auto at = [&](decltype(it) after, int k) {
    if (after == begin) return 1.0;
    const Span& span = *std::prev(after);
    return double(row.values[span.offset + std::uint32_t(std::min(k - span.first, span.count - 1))]);
  };
  t0 = at(it, k0);
  t1 = it != end && it->first <= k1 ? at(it + 1, k1) : at(it, k1);
}

bool TransmittanceGrid::grid_coordinates(glm::dvec3 p, glm::dvec3& uvt) const {
  double a, b, t;
  if (light_.type == LightType::Directional) {
    const glm::dvec3 q = p - origin_;
    a = glm::dot(q, e1_);
    b = glm::dot(q, e2_);
    t = glm::dot(q, axis_);
  } else {
    const glm::dvec3 q = p - origin_;
    const double z = glm::dot(q, axis_);
    if (!(z > 0.0)) return false;
    a = glm::dot(q, e1_) / z;
    b = glm::dot(q, e2_) / z;
    t = glm::length(q);
  }
  const double scale = (rays_ - 1) / (2.0 * half_width_);
  uvt = {(a + half_width_) * scale, (b + half_width_) * scale, t / step_};
  return uvt.x >= 0.0 && uvt.y >= 0.0 && uvt.x <= rays_ - 1 && uvt.y <= rays_ - 1 && uvt.z >= 0.0 &&
         uvt.z <= steps_ - 1;
}

double TransmittanceGrid::march(glm::dvec3 p) const {
  glm::dvec3 towards;
  double length = std::numeric_limits<double>::infinity();
  if (light_.type == LightType::Directional) {
    towards = -glm::normalize(light_.direction);
  } else {
    const glm::dvec3 d = light_.position - p;
    length = glm::length(d);
    if (!(length > 0.0)) return 1.0;
    towards = d / length;
  }
  double t_in, t_out;
  box_interval(volume_->bounds(), p, towards, t_in, t_out);
  t_out = std::min(t_out, length);
  if (!(t_in < t_out)) return 1.0;
  // Steps from p as optical_depth_to_light takes them (sharp ones split), over the bricks that can
  // hold medium; stops once nothing of the light is left to resolve.
  constexpr double kOpaqueDepth = 40.0;
  const double h = step_;
  double tau = 0.0;
  auto sigma = [&](double t) { return extinction(*volume_, table_, region_, p + towards * t); };
  // Step k covers (kh, (k + 1)h), cut at t_out; each is taken once.
  auto middle = [&](double k) { return sigma(0.5 * (k * h + std::min((k + 1) * h, t_out))); };
  double next_k = 0.0, before = 0.0, current = 0.0;  // σ at steps k − 1 and k's midpoints
  majorants_.traverse(p, towards, t_in, t_out, [&](double ta, double tb, double sigma_max) {
    if (!(sigma_max > 0.0)) return true;
    const double k_end = std::ceil(tb / h);
    for (double k = std::max(next_k, std::floor(ta / h)); k < k_end; ++k) {
      const double a = k * h, b = std::min((k + 1) * h, t_out);
      if (!(b > a)) break;
      if (k != next_k || k == 0) {
        current = middle(k);
        before = k > 0 ? middle(k - 1) : current;
      }
      const double after = b < t_out ? middle(k + 1) : 0.0;
      tau += step_depth(sigma, a, b, current, substeps(b - a, before, current, after));
      before = current;
      current = after;
      next_k = k + 1;
    }
    return tau < kOpaqueDepth;
  });
  return std::exp(-tau);
}

double TransmittanceGrid::at(glm::dvec3 p) const {
  glm::dvec3 uvt;
  if (!grid_coordinates(p, uvt)) return march(p);
  const double t = interpolate(uvt, true);
  return std::isnan(t) ? march(p) : t;
}

double TransmittanceGrid::table_at(glm::dvec3 p) const {
  glm::dvec3 uvt;
  return grid_coordinates(p, uvt) ? interpolate(uvt, false) : march(p);
}

double TransmittanceGrid::interpolate(glm::dvec3 uvt, bool refuse_edges) const {
  int i0[3], i1[3];
  double c[3];
  const int last[3] = {rays_ - 1, rays_ - 1, steps_ - 1};
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(uvt[a]);
    i0[a] = std::min(int(f), last[a]);
    i1[a] = std::min(i0[a] + 1, last[a]);
    c[a] = uvt[a] - f;
  }
  // corner[k][j][i]: the four rays around the point at the steps before and after it.
  double corner[2][2][2];
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      values(i ? i1[0] : i0[0], j ? i1[1] : i0[1], i0[2], i1[2], corner[0][j][i], corner[1][j][i]);
  if (refuse_edges)
    for (const auto& level : corner) {
      const double lo = std::min({level[0][0], level[0][1], level[1][0], level[1][1]});
      const double hi = std::max({level[0][0], level[0][1], level[1][0], level[1][1]});
      if (hi - lo > kEdgeSpread) return std::numeric_limits<double>::quiet_NaN();
    }
  double y[2];
  for (int k = 0; k < 2; ++k) {
    const double x0 = corner[k][0][0] + c[0] * (corner[k][0][1] - corner[k][0][0]);
    const double x1 = corner[k][1][0] + c[0] * (corner[k][1][1] - corner[k][1][0]);
    y[k] = x0 + c[1] * (x1 - x0);
  }
  return y[0] + c[2] * (y[1] - y[0]);
}

}  // namespace vkvol::reference
