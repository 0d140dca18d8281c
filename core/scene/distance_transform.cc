// Two separable passes: exact 1-D distances along columns, then the lower envelope of parabolas along rows, each
// pass in its own axis' spacing (the squared distance is a sum over the axes, so the separation still holds).
#include "core/scene/distance_transform.h"

#include <algorithm>
#include <limits>

namespace sgplan::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every 64 rows: well under a millisecond of work on the widest floors.
bool StoppedAt(int32_t row, const common::Interrupt* interrupt) {
  return interrupt != nullptr && (row & 63) == 0 && interrupt->Stopped();
}

// Pass 1: per column, the squared distance along the column to the nearest source cell (+inf: none).
bool ColumnPass(std::span<const uint8_t> source, int32_t rows, int32_t cols, double spacing,
                const common::Interrupt* interrupt, std::vector<double>& out) {
  std::vector<int32_t> up(cols, -1);  // last source row seen per column
  std::vector<int64_t> rows_away(static_cast<size_t>(rows) * cols);
  const int64_t far = static_cast<int64_t>(rows) + 1;
  for (int32_t r = 0; r < rows; ++r) {
    if (StoppedAt(r, interrupt)) return false;
    const uint8_t* src = source.data() + static_cast<size_t>(r) * cols;
    int64_t* dst = rows_away.data() + static_cast<size_t>(r) * cols;
    for (int32_t c = 0; c < cols; ++c) {
      if (src[c]) up[c] = r;
      dst[c] = up[c] < 0 ? far : r - up[c];
    }
  }
  std::fill(up.begin(), up.end(), -1);
  for (int32_t r = rows - 1; r >= 0; --r) {
    if (StoppedAt(r, interrupt)) return false;
    const uint8_t* src = source.data() + static_cast<size_t>(r) * cols;
    const size_t base = static_cast<size_t>(r) * cols;
    for (int32_t c = 0; c < cols; ++c) {
      if (src[c]) up[c] = r;
      const int64_t below = up[c] < 0 ? far : up[c] - r;
      const int64_t d = std::min(rows_away[base + c], below);
      const double metres = static_cast<double>(d) * spacing;
      out[base + c] = d >= far ? kInf : metres * metres;
    }
  }
  return true;
}

// Pass 2 on one row: d(q) = min_c (spacing (q - c))^2 + f(c), from the lower envelope of those parabolas (sources
// at +inf take no part).
void RowPass(double* row, int32_t cols, double spacing, std::vector<double>& f, std::vector<int32_t>& v,
             std::vector<double>& z) {
  const double s2 = spacing * spacing;
  std::copy(row, row + cols, f.begin());
  auto intersection = [&](int32_t p, int32_t q) {
    return ((f[q] + s2 * q * q) - (f[p] + s2 * p * p)) / (2.0 * s2 * (q - p));
  };
  int32_t k = -1;
  for (int32_t q = 0; q < cols; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = intersection(v[k], q);
    while (s <= z[k]) {  // z[0] is -inf, so k never drops below 0
      --k;
      s = intersection(v[k], q);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // no source in reach of this row: it stays +inf
  k = 0;
  for (int32_t q = 0; q < cols; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = spacing * (q - v[k]);
    row[q] = d * d + f[v[k]];
  }
}

}  // namespace

std::vector<double> SquaredDistanceTransform(std::span<const uint8_t> source, int32_t rows, int32_t cols,
                                             double row_spacing, double col_spacing,
                                             const common::Interrupt* interrupt) {
  std::vector<double> out(static_cast<size_t>(rows) * cols);
  if (!ColumnPass(source, rows, cols, row_spacing, interrupt, out)) return {};
  std::vector<double> f(cols);
  std::vector<int32_t> v(cols);
  std::vector<double> z(static_cast<size_t>(cols) + 1);
  for (int32_t r = 0; r < rows; ++r) {
    if (StoppedAt(r, interrupt)) return {};
    RowPass(out.data() + static_cast<size_t>(r) * cols, cols, col_spacing, f, v, z);
  }
  return out;
}

}  // namespace sgplan::scene
