#include "scene/voxel_rows.h"
#include "vkvol/histogram.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "vkvol/volume.h"

namespace vkvol {
namespace {

// The central span is re-binned while it covers fewer bins than this.
constexpr int kMinCentralBins = 64;
constexpr double kCentralLow = 0.05, kCentralHigh = 99.95;  // percent
constexpr double kModeEdge = 0.05;                           // of the peak's count
constexpr double kMinModeFraction = 0.005;

std::vector<double> gaussian_smooth(const std::vector<std::uint64_t>& counts, double sigma) {
  const int n = int(counts.size());
  const int radius = int(std::ceil(3.0 * sigma));
  std::vector<double> kernel(std::size_t(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) kernel[std::size_t(k + radius)] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<double> out(counts.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, weight = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;  // renormalised at the ends: no phantom zeros beyond the range
      sum += kernel[std::size_t(k + radius)] * double(counts[std::size_t(j)]);
      weight += kernel[std::size_t(k + radius)];
    }
    out[std::size_t(i)] = sum / weight;
  }
  return out;
}

}  // namespace

Histogram Histogram::of(const Volume& volume) {
  return build(volume.type() != VoxelType::Float32, [&](const auto& f) { volume.for_each_value(f); });
}

namespace {

bool integer_type(ElementType t) { return t != ElementType::Float16 && t != ElementType::Float32 && t != ElementType::Float64; }

}  // namespace

Histogram Histogram::of(const VolumeView& view) {
  if (!view.validate().ok()) return build(false, [](const auto&) {});
  const VoxelRows rows(view);
  std::vector<double> row(std::size_t(view.dims.x));
  return build(integer_type(view.type), [&](const auto& f) {
    for (int k = 0; k < view.dims.z; ++k)
      for (int j = 0; j < view.dims.y; ++j) {
        rows.read(j, k, row.data());
        for (double v : row) f(v);
      }
  });
}

Histogram Histogram::of_parts(const VolumeView& owned, const Combine& combine) {
  // An invalid part still takes part in every pass, with no values.
  std::optional<VoxelRows> rows;
  if (owned.validate().ok()) rows.emplace(owned);
  std::vector<double> row(std::size_t(rows ? owned.dims.x : 0));
  return build(
      integer_type(owned.type),
      [&](const auto& f) {
        if (!rows) return;
        for (int k = 0; k < owned.dims.z; ++k)
          for (int j = 0; j < owned.dims.y; ++j) {
            rows->read(j, k, row.data());
            for (double v : row) f(v);
          }
      },
      &combine);
}

template <class ForEachValue>
Histogram Histogram::build(bool integer, const ForEachValue& for_each_value, const Combine* combine) {
  Histogram h;
  h.integer_ = integer;
  // Range, mean and spread in one pass (shifted by the first value against cancellation).
  double lo = INFINITY, hi = -INFINITY, shift = NAN, sum = 0.0, sum_sq = 0.0;
  std::uint64_t n = 0;
  if (combine) {
    // Parts: the range first, then the sums shifted by the common minimum.
    for_each_value([&](double v) {
      if (!std::isfinite(v)) return;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      ++n;
    });
    double range[2] = {lo, -hi};
    combine->doubles(range, CombineOp::Min);
    lo = range[0], hi = -range[1];
    combine->sum_counts({&n, 1});
    shift = std::isfinite(lo) ? lo : 0.0;
    for_each_value([&](double v) {
      if (!std::isfinite(v)) return;
      sum += v - shift;
      sum_sq += (v - shift) * (v - shift);
    });
    double sums[2] = {sum, sum_sq};
    combine->doubles(sums, CombineOp::Sum);
    sum = sums[0], sum_sq = sums[1];
  } else {
    for_each_value([&](double v) {
      if (!std::isfinite(v)) return;
      if (std::isnan(shift)) shift = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      const double d = v - shift;
      sum += d;
      sum_sq += d * d;
      ++n;
    });
  }
  h.total_ = n;
  if (n == 0) {
    h.counts_.assign(1, 0);
    return h;
  }
  h.min_ = lo;
  h.max_ = hi;
  h.mean_ = shift + sum / double(n);
  h.stddev_ = std::sqrt(std::max(0.0, sum_sq / double(n) - (sum / double(n)) * (sum / double(n))));

  // Integer data: one bin per value where they fit, so modes at an exact value stay one bin wide.
  double span_low = lo, span_high = hi;
  int bins = kMaxBins;
  if (h.integer_) {
    span_low = lo - 0.5;
    span_high = hi + 0.5;
    bins = int(std::min<double>(kMaxBins, hi - lo + 1.0));
  } else if (!(hi > lo)) {
    span_low = lo - 0.5;
    span_high = hi + 0.5;
    bins = 1;
  }
  for (int pass = 0; pass < 4; ++pass) {
    h.low_ = span_low;
    h.high_ = span_high;
    h.counts_.assign(std::size_t(bins), 0);
    h.below_ = h.above_ = 0;
    const double scale = double(bins) / (span_high - span_low);
    for_each_value([&](double v) {
      if (!std::isfinite(v)) return;
      if (v < span_low) {
        ++h.below_;
      } else if (v > span_high) {
        ++h.above_;
      } else {
        const int b = std::min(bins - 1, int((v - span_low) * scale));
        ++h.counts_[std::size_t(b)];
      }
    });
    if (combine) {
      combine->sum_counts(h.counts_);
      std::uint64_t outside[2] = {h.below_, h.above_};
      combine->sum_counts(outside);
      h.below_ = outside[0], h.above_ = outside[1];
    }
    // Narrow to the bins holding the central 99.9 % when it covers too few of them (integer
    // data already one bin per value cannot gain resolution).
    if (h.integer_ && h.bin_width() <= 1.0) break;
    const double c_low = h.percentile(kCentralLow), c_high = h.percentile(kCentralHigh);
    const double width = h.bin_width();
    const int first = std::clamp(int(std::floor((c_low - span_low) / width)), 0, bins - 1);
    const int last = std::clamp(int(std::floor((c_high - span_low) / width)), 0, bins - 1);
    if (last - first + 1 >= kMinCentralBins || (first == 0 && last == bins - 1)) break;
    double new_low = span_low + first * width, new_high = span_low + (last + 1) * width;
    int new_bins = kMaxBins;
    if (h.integer_) {
      // Whole values again: edges at half-integers, one bin per value where they fit.
      new_low = std::floor(new_low + 0.5) - 0.5;
      new_high = std::ceil(new_high - 0.5) + 0.5;
      new_bins = int(std::min<double>(kMaxBins, new_high - new_low));
    }
    if (new_low == span_low && new_high == span_high) break;
    span_low = new_low;
    span_high = new_high;
    bins = new_bins;
  }
  return h;
}

double Histogram::percentile(double percent) const {
  if (total_ == 0) return 0.0;
  const double rank = std::clamp(percent, 0.0, 100.0) / 100.0 * double(total_);
  double seen = 0.0;
  // Outliers below the bins lie somewhere in [min, low): spread them evenly.
  if (below_ > 0) {
    if (rank <= double(below_)) return min_ + (low_ - min_) * rank / double(below_);
    seen = double(below_);
  } else if (rank <= 0.0) {
    return min_;
  }
  const double width = bin_width();
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    const double c = double(counts_[i]);
    if (c > 0.0 && seen + c >= rank) {
      // One bin per integer value: the value itself, not a fraction inside its bin.
      if (integer_ && width <= 1.0) return std::clamp(bin_center(int(i)), min_, max_);
      const double v = low_ + (double(i) + (rank - seen) / c) * width;
      return std::clamp(v, min_, max_);
    }
    seen += c;
  }
  if (above_ > 0) return high_ + (max_ - high_) * std::clamp((rank - seen) / double(above_), 0.0, 1.0);
  return max_;
}

double Histogram::fraction_below(double value) const {
  if (total_ == 0) return 0.0;
  if (value <= min_) return 0.0;
  if (value >= max_) return 1.0;
  double count = 0.0;
  if (value < low_) return double(below_) * (value - min_) / std::max(low_ - min_, 1e-300) / double(total_);
  count = double(below_);
  const double width = bin_width();
  const double x = (value - low_) / width;
  const std::size_t whole = std::min(counts_.size(), std::size_t(std::max(0.0, std::floor(x))));
  for (std::size_t i = 0; i < whole; ++i) count += double(counts_[i]);
  if (whole < counts_.size()) count += double(counts_[whole]) * (x - double(whole));
  if (value > high_) count += double(above_) * (value - high_) / std::max(max_ - high_, 1e-300);
  return std::clamp(count / double(total_), 0.0, 1.0);
}

std::vector<HistogramMode> Histogram::modes(std::size_t max_modes) const {
  std::vector<HistogramMode> found;
  const int n = bins();
  if (total_ == 0 || n == 0) return found;
  // Peaks are found on a heavily smoothed copy (noise in sparse float bins makes false peaks),
  // their position and extent on a lightly smoothed one.
  const std::vector<double> heavy = gaussian_smooth(counts_, std::max(1.0, double(n) / 256.0));
  const std::vector<double> light = gaussian_smooth(counts_, 1.0);
  const double heavy_radius = std::max(1.0, double(n) / 256.0) * 3.0;
  std::vector<int> peaks;
  for (int i = 0; i < n; ++i) {
    const double left = i > 0 ? heavy[std::size_t(i - 1)] : -1.0;
    const double right = i + 1 < n ? heavy[std::size_t(i + 1)] : -1.0;
    if (heavy[std::size_t(i)] > 0.0 && heavy[std::size_t(i)] >= left && heavy[std::size_t(i)] > right) peaks.push_back(i);
  }
  std::sort(peaks.begin(), peaks.end(), [&](int a, int b) { return heavy[std::size_t(a)] > heavy[std::size_t(b)]; });
  const double width = bin_width();
  for (int peak : peaks) {
    // The lightly smoothed maximum near the heavy peak.
    int at = peak;
    const int reach = int(heavy_radius);
    for (int j = std::max(0, peak - reach); j <= std::min(n - 1, peak + reach); ++j)
      if (light[std::size_t(j)] > light[std::size_t(at)]) at = j;
    const double edge = kModeEdge * light[std::size_t(at)];
    // Walk out until the count stays under the edge for three bins, or rises into another peak.
    auto walk = [&](int step) {
      int last_above = at, below_run = 0;
      double lowest = light[std::size_t(at)];
      for (int j = at + step; j >= 0 && j < n; j += step) {
        const double c = light[std::size_t(j)];
        if (c > 2.0 * lowest && c > edge) break;  // climbing into a neighbour
        lowest = std::min(lowest, c);
        if (c >= edge) {
          last_above = j;
          below_run = 0;
        } else if (++below_run >= 3) {
          break;
        }
      }
      return last_above;
    };
    const int first = walk(-1), last = walk(+1);
    HistogramMode m;
    m.value = std::clamp(bin_center(at), min_, max_);
    m.low = std::max(min_, low_ + double(first) * width);
    m.high = std::min(max_, low_ + double(last + 1) * width);
    std::uint64_t inside = 0;
    for (int j = first; j <= last; ++j) inside += counts_[std::size_t(j)];
    m.fraction = double(inside) / double(total_);
    if (m.fraction < kMinModeFraction) continue;
    const bool overlaps = std::any_of(found.begin(), found.end(), [&](const HistogramMode& f) {
      return m.value >= f.low && m.value <= f.high;
    });
    if (overlaps) continue;
    found.push_back(m);
    if (found.size() >= max_modes) break;
  }
  return found;
}

}  // namespace vkvol
