// Two separable passes: exact 1-D distances along columns, then the lower envelope of parabolas along rows.
#include "core/scene/distance_transform.h"

#include <algorithm>

namespace sgplan::scene {
namespace {

// Every 64 rows: well under a millisecond of work on the widest floors.
bool StoppedAt(int32_t row, const common::Interrupt* interrupt) {
  return interrupt != nullptr && (row & 63) == 0 && interrupt->Stopped();
}

}  // namespace

std::vector<int64_t> SquaredDistanceTransform(std::span<const uint8_t> source, int32_t rows, int32_t cols,
                                              const common::Interrupt* interrupt) {
  const int64_t far = static_cast<int64_t>(rows) + cols + 1;  // farther than any real distance
  const int64_t far_sq = far * far;
  std::vector<int64_t> out(static_cast<size_t>(rows) * cols);
  // Pass 1: per column, distance in rows to the nearest source cell (capped at `far`), squared.
  std::vector<int32_t> up(cols, -1);  // last source row seen per column
  for (int32_t r = 0; r < rows; ++r) {
    if (StoppedAt(r, interrupt)) return {};
    const uint8_t* src = source.data() + static_cast<size_t>(r) * cols;
    int64_t* dst = out.data() + static_cast<size_t>(r) * cols;
    for (int32_t c = 0; c < cols; ++c) {
      if (src[c]) up[c] = r;
      dst[c] = up[c] < 0 ? far : r - up[c];
    }
  }
  std::fill(up.begin(), up.end(), -1);
  for (int32_t r = rows - 1; r >= 0; --r) {
    if (StoppedAt(r, interrupt)) return {};
    const uint8_t* src = source.data() + static_cast<size_t>(r) * cols;
    int64_t* dst = out.data() + static_cast<size_t>(r) * cols;
    for (int32_t c = 0; c < cols; ++c) {
      if (src[c]) up[c] = r;
      const int64_t below = up[c] < 0 ? far : up[c] - r;
      const int64_t d = std::min(dst[c], below);
      dst[c] = d >= far ? far_sq : d * d;
    }
  }
  // Pass 2: per row, d(q) = min_c (q - c)^2 + f(c) via the lower envelope of parabolas.
  std::vector<int64_t> f(cols);
  std::vector<int32_t> v(cols);
  std::vector<double> z(static_cast<size_t>(cols) + 1);
  for (int32_t r = 0; r < rows; ++r) {
    if (StoppedAt(r, interrupt)) return {};
    int64_t* row = out.data() + static_cast<size_t>(r) * cols;
    std::copy(row, row + cols, f.begin());
    int32_t k = 0;
    v[0] = 0;
    z[0] = -1e300;
    z[1] = 1e300;
    for (int32_t q = 1; q < cols; ++q) {
      auto intersection = [&](int32_t p) {
        return (static_cast<double>(f[q] + static_cast<int64_t>(q) * q) -
                static_cast<double>(f[p] + static_cast<int64_t>(p) * p)) /
               (2.0 * (q - p));
      };
      double s = intersection(v[k]);
      while (s <= z[k]) {  // z[0] is -inf, so k never drops below 0
        --k;
        s = intersection(v[k]);
      }
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = 1e300;
    }
    k = 0;
    for (int32_t q = 0; q < cols; ++q) {
      while (z[k + 1] < q) ++k;
      const int64_t d = q - v[k];
      row[q] = std::min(d * d + f[v[k]], far_sq);
    }
  }
  return out;
}

}  // namespace sgplan::scene
