// The distribution of a volume's values: what `vkvol info` prints, and what the default transfer
// function and the data-relative presets are derived from (vkvol/presets.h).
//
// Bins span the data range, one per integer for integer data with at most kMaxBins distinct
// values. When a few outliers squeeze the rest into a handful of bins, the bins are narrowed to
// the central 99.9 % of the voxels and the outliers are counted apart (below(), above()), so
// percentiles and modes keep their resolution whatever the extremes are.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace vkvol {

class Volume;
struct VolumeView;

// A peak of the distribution: air in CT, background in MRI, solvent in a cryo-EM map, bulk in a
// density.
struct HistogramMode {
  double value = 0.0;            // where the count peaks
  double low = 0.0, high = 0.0;  // its extent: where the count falls below 5 % of the peak
  double fraction = 0.0;         // of all voxels, within [low, high]
};

class Histogram {
 public:
  static constexpr int kMaxBins = 4096;

  // One pass over the voxels, and up to three more while outliers squeeze the central 99.9 %
  // into fewer than 64 bins. Non-finite voxels are not counted.
  static Histogram of(const Volume& volume);
  // The same of an application's memory, of the values as the texture holds them (the rule for
  // non-finite values in vkvol/volume_view.h: they count as the extremes). An invalid view gives
  // an empty histogram.
  static Histogram of(const VolumeView& view);

  // The histogram of a volume no process holds whole (vkvol/distributed.h): each process passes
  // the voxels it owns (every voxel on exactly one process), and `combine` merges each pass's
  // partial results over all of them in place (an MPI_Allreduce), so every process gets
  // Histogram::of of the whole volume (its mean and spread up to rounding). Collective: every
  // process calls it with the same element type.
  enum class CombineOp { Min, Max, Sum };
  struct Combine {
    std::function<void(std::span<double> values, CombineOp op)> doubles;
    std::function<void(std::span<std::uint64_t> values)> sum_counts;
  };
  static Histogram of_parts(const VolumeView& owned, const Combine& combine);

  double value_min() const { return min_; }
  double value_max() const { return max_; }
  bool integer_valued() const { return integer_; }
  // The binned span [low, high] and its bins; voxels outside it are below() and above().
  double low() const { return low_; }
  double high() const { return high_; }
  int bins() const { return int(counts_.size()); }
  const std::vector<std::uint64_t>& counts() const { return counts_; }
  double bin_width() const { return (high_ - low_) / double(counts_.size()); }
  double bin_center(int i) const { return low_ + (double(i) + 0.5) * bin_width(); }
  std::uint64_t below() const { return below_; }
  std::uint64_t above() const { return above_; }
  std::uint64_t total() const { return total_; }
  double mean() const { return mean_; }
  double stddev() const { return stddev_; }

  // The value below which `percent` % of the voxels lie: 0 gives the minimum, 100 the maximum,
  // linear within a bin.
  double percentile(double percent) const;
  // The fraction of voxels below `value` (the inverse of percentile, / 100).
  double fraction_below(double value) const;
  // The peaks, highest first: at most `max_modes`, each holding at least 0.5 % of the voxels.
  std::vector<HistogramMode> modes(std::size_t max_modes = 4) const;

 private:
  template <class ForEachValue>
  static Histogram build(bool integer, const ForEachValue& for_each_value, const Combine* combine = nullptr);

  double min_ = 0.0, max_ = 0.0, mean_ = 0.0, stddev_ = 0.0;
  double low_ = 0.0, high_ = 1.0;
  bool integer_ = false;
  std::vector<std::uint64_t> counts_;
  std::uint64_t below_ = 0, above_ = 0, total_ = 0;
};

}  // namespace vkvol
