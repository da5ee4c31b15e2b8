// The bench's tables. One list of columns, in the order of the documented CSV header
// (docs/PERFORMANCE.md), drives bench.csv, bench.json and the two tables of bench.md, so the three
// cannot drift apart.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "bench/sweep.h"

namespace vkvol::cli {

// A value in a table: absent (CSV empty, JSON null), text, number, count or yes/no.
using Cell = std::variant<std::monostate, std::string, double, std::int64_t, bool>;

struct Column {
  std::string name;  // CSV header and JSON key
  std::function<Cell(const Point&)> value;
  int digits = 6;  // significant digits of a number in CSV
  // In bench.md: the header in the sweep table and in the error-target table (empty: not shown),
  // and the cell's text there (default: the value, formatted as in CSV).
  std::string sweep_header, target_header;
  std::function<std::string(const Point&)> markdown;
};

const std::vector<Column>& bench_columns();

struct BenchContext {
  std::string device, cpu;
  const std::vector<SceneCase>* cases = nullptr;
};

// The check of one CPU reference (a scene's optical model at one image size): what refining it
// changed, the smallest error it judged, and whether that error is kReferenceCheckFactor times
// the change or more.
struct ReferenceCheck {
  std::string scene, model;
  int width = 0, height = 0;
  double change = 0, smallest_error = 0;
  bool trusted = false;
};
std::vector<ReferenceCheck> reference_checks(const std::vector<Point>& points);
std::string reference_check_text(const ReferenceCheck& check);

std::string csv_text(const std::vector<Point>& points);
std::string json_text(const std::vector<Point>& points, const BenchContext& context);
std::string markdown_text(const std::vector<Point>& points, const BenchContext& context);

}  // namespace vkvol::cli
