#include "scene/preintegrated_table.h"

#include <array>

namespace vkvol {

PreintegratedTable preintegrate(const TransferTable& table) {
  const std::vector<glm::vec4>& e = table.entries;
  const int n = int(e.size());
  PreintegratedTable out;
  out.size = n;
  if (n == 0) return out;
  // Prefix integrals over entry index: sigma[k] = ∫_0^k σ, colour[k] = ∫_0^k σ·c per channel.
  std::vector<double> sigma(std::size_t(n), 0.0);
  std::vector<std::array<double, 3>> colour(std::size_t(n), {0.0, 0.0, 0.0});
  for (int k = 0; k + 1 < n; ++k) {
    const glm::dvec4 a(e[std::size_t(k)]), b(e[std::size_t(k + 1)]);
    const double ds = b.a - a.a;
    sigma[std::size_t(k + 1)] = sigma[std::size_t(k)] + 0.5 * (a.a + b.a);
    for (int c = 0; c < 3; ++c) {
      // ∫_0^1 (σ_a + t·Δσ)(c_a + t·Δc) dt
      const double dc = b[c] - a[c];
      colour[std::size_t(k + 1)][std::size_t(c)] =
          colour[std::size_t(k)][std::size_t(c)] + a.a * a[c] + 0.5 * (a.a * dc + a[c] * ds) + ds * dc / 3.0;
    }
  }
  out.entries.resize(std::size_t(n) * std::size_t(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      glm::vec4 v;
      if (i == j) {
        const glm::dvec4 a(e[std::size_t(i)]);
        v = glm::vec4(glm::dvec3(a) * a.a, a.a);
      } else {
        const double inv = 1.0 / double(j - i);
        for (int c = 0; c < 3; ++c)
          v[c] = float((colour[std::size_t(j)][std::size_t(c)] - colour[std::size_t(i)][std::size_t(c)]) * inv);
        v.a = float((sigma[std::size_t(j)] - sigma[std::size_t(i)]) * inv);
      }
      out.entries[std::size_t(j) * std::size_t(n) + std::size_t(i)] = v;
      out.entries[std::size_t(i) * std::size_t(n) + std::size_t(j)] = v;
    }
  return out;
}

}  // namespace vkvol
