#include "slicing/slice_region.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "slicing/clip.h"
#include "slicing/plane_box.h"

namespace vkvol::slicing {

namespace {

std::atomic<std::uint64_t> triangulated_sets{0};

Box grow_box(const Box& b, double margin) { return {b.min - glm::dvec3(margin), b.max + glm::dvec3(margin)}; }

// Where the plane crosses the box's 12 edges (both ends of an edge lying in it), unordered.
void add_edge_crossings(const Box& b, glm::dvec3 normal, double offset, std::vector<glm::dvec3>& out) {
  glm::dvec3 corner[8];
  double dist[8];
  for (int c = 0; c < 8; ++c) {
    corner[c] = b.corner(c);
    dist[c] = glm::dot(normal, corner[c]) - offset;
  }
  for (int c = 0; c < 8; ++c)
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (c & bit) continue;  // each edge once, from its lower corner
      const int e = c | bit;
      const double da = dist[c], db = dist[e];
      if (da == 0.0 && db == 0.0) {
        out.push_back(corner[c]);
        out.push_back(corner[e]);
      } else if ((da <= 0.0 && db >= 0.0) || (da >= 0.0 && db <= 0.0)) {
        out.push_back(corner[c] + (corner[e] - corner[c]) * (da / (da - db)));
      }
    }
}

// Andrew's monotone chain in the plane's (u, w) basis, u × w along the normal: the hull comes out
// counter-clockwise about the normal. Points closer to collinear than `eps` are dropped.
std::vector<glm::dvec3> convex_hull(std::vector<glm::dvec3> points, glm::dvec3 normal) {
  if (points.size() < 3) return {};
  const glm::dvec3 n = glm::normalize(normal);
  const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(helper, n));
  const glm::dvec3 w = glm::cross(n, u);
  struct P {
    double x, y;
    glm::dvec3 world;
  };
  std::vector<P> p;
  p.reserve(points.size());
  double extent = 0.0;
  for (const glm::dvec3& q : points) {
    p.push_back({glm::dot(q, u), glm::dot(q, w), q});
    extent = std::max({extent, std::abs(p.back().x), std::abs(p.back().y)});
  }
  std::sort(p.begin(), p.end(), [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  const double eps = 1e-12 * std::max(extent * extent, 1e-300);
  auto turn = [](const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<P> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], p[i]) <= eps) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && turn(hull[k - 2], hull[k - 1], p[i]) <= eps) --k;
    hull[k++] = p[i];
  }
  if (k < 4) return {};  // the first point closes the chain: fewer than 3 distinct corners
  std::vector<glm::dvec3> out;
  out.reserve(k - 1);
  for (std::size_t i = 0; i + 1 < k; ++i) out.push_back(hull[i].world);
  return out;
}

}  // namespace

SliceRegion SliceRegion::grown(double margin) const {
  SliceRegion r = *this;
  r.grow += margin;
  return r;
}

PlaneSweep::PlaneSweep(const SliceRegion& region, glm::dvec3 normal)
    : box_(grow_box(region.box, region.grow)),
      normal_(normal),
      clips_(region.clips),
      tolerance_(1e-9 * box_.diagonal()) {
  // An interior brick grown by more than half a brick may reach past its neighbours' boxes, and
  // the hull bricks alone would no longer bound the visible set: draw the whole box then.
  narrow_ = !region.bricks.empty() && region.grow <= 0.5 * region.brick_size;
  if (!narrow_) return;
  bricks_.reserve(region.bricks.size());
  const glm::dvec3 an = glm::abs(normal);
  for (const Box& b : region.bricks) {
    const Box g = grow_box(b, region.grow);
    const glm::dvec3 half = 0.5 * g.size();
    const double radius = an.x * half.x + an.y * half.y + an.z * half.z;
    bricks_.push_back({glm::dot(normal, g.center()), radius, g});
    max_radius_ = std::max(max_radius_, radius);
  }
  std::sort(bricks_.begin(), bricks_.end(), [](const Brick& a, const Brick& b) { return a.center < b.center; });
}

std::vector<glm::dvec3> PlaneSweep::polygon(double offset) const {
  std::vector<glm::dvec3> cut = uncut_polygon(offset);
  return clips_.empty() ? cut : clip_polygon(std::move(cut), clips_, tolerance_);
}

std::vector<glm::dvec3> PlaneSweep::uncut_polygon(double offset) const {
  if (!narrow_) return intersect_plane_box(box_, normal_, offset);
  const auto first = std::lower_bound(bricks_.begin(), bricks_.end(), offset - max_radius_,
                                      [](const Brick& b, double v) { return b.center < v; });
  std::vector<glm::dvec3> points;
  for (auto it = first; it != bricks_.end() && it->center <= offset + max_radius_; ++it)
    if (std::abs(it->center - offset) <= it->radius) add_edge_crossings(it->box, normal_, offset, points);
  return convex_hull(std::move(points), normal_);
}

std::uint64_t slice_sets_triangulated() { return triangulated_sets.load(std::memory_order_relaxed); }
void count_slice_set_triangulated() { triangulated_sets.fetch_add(1, std::memory_order_relaxed); }

}  // namespace vkvol::slicing
