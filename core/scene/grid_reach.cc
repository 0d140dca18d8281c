// Prefix-sum window test for reach(object) on grid floors.
#include "core/scene/grid_reach.h"

#include <algorithm>
#include <cmath>

namespace sgplan::scene {

int32_t ReachHalfWindow(double distance, double resolution) {
  if (!(distance > 0) || !(resolution > 0)) return 1;
  const double cells = std::floor(distance / resolution + 1e-9);
  return static_cast<int32_t>(std::clamp(cells, 1.0, 1e8));
}

std::vector<NodeIndex> ReachWindowNodes(int32_t rows, int32_t cols, std::span<const NodeIndex> cell_node,
                                        std::span<const uint32_t> footprint_cells, int32_t half_rows,
                                        int32_t half_cols) {
  std::vector<NodeIndex> out;
  if (footprint_cells.empty()) return out;
  int32_t rmin = rows, rmax = -1, cmin = cols, cmax = -1;
  for (uint32_t cell : footprint_cells) {
    const int32_t r = static_cast<int32_t>(cell / cols), c = static_cast<int32_t>(cell % cols);
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
    cmin = std::min(cmin, c);
    cmax = std::max(cmax, c);
  }
  // Cells that can see the footprint, and the footprint's own box.
  const int32_t r0 = std::max(0, rmin - half_rows), r1 = std::min(rows - 1, rmax + half_rows);
  const int32_t c0 = std::max(0, cmin - half_cols), c1 = std::min(cols - 1, cmax + half_cols);
  const int32_t bh = rmax - rmin + 1, bw = cmax - cmin + 1;
  // prefix[(i) * (bw + 1) + j] = footprint cells in box rows [0, i) x cols [0, j).
  std::vector<uint32_t> prefix(static_cast<size_t>(bh + 1) * (bw + 1), 0);
  for (uint32_t cell : footprint_cells) {
    const int32_t r = static_cast<int32_t>(cell / cols) - rmin, c = static_cast<int32_t>(cell % cols) - cmin;
    prefix[static_cast<size_t>(r + 1) * (bw + 1) + (c + 1)] = 1;
  }
  for (int32_t i = 1; i <= bh; ++i) {
    for (int32_t j = 1; j <= bw; ++j) {
      const size_t k = static_cast<size_t>(i) * (bw + 1) + j;
      prefix[k] += prefix[k - 1] + prefix[k - (bw + 1)] - prefix[k - (bw + 1) - 1];
    }
  }
  auto count = [&](int32_t ra, int32_t rb, int32_t ca, int32_t cb) {  // inclusive box in grid coordinates
    ra = std::max(ra, rmin) - rmin;
    rb = std::min(rb, rmax) - rmin;
    ca = std::max(ca, cmin) - cmin;
    cb = std::min(cb, cmax) - cmin;
    if (ra > rb || ca > cb) return 0u;
    const size_t w = static_cast<size_t>(bw) + 1;
    return prefix[(rb + 1) * w + (cb + 1)] - prefix[ra * w + (cb + 1)] - prefix[(rb + 1) * w + ca] +
           prefix[ra * w + ca];
  };
  for (int32_t r = r0; r <= r1; ++r) {
    const NodeIndex* row = cell_node.data() + static_cast<size_t>(r) * cols;
    for (int32_t c = c0; c <= c1; ++c) {
      if (row[c] == kNoNode) continue;
      if (count(r - half_rows, r + half_rows, c - half_cols, c + half_cols) > 0) out.push_back(row[c]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace sgplan::scene
