#include "core/plan/euclidean_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sgplan::plan {
namespace {

constexpr int kLeaf = 8;

// Implicit kd-tree: points reordered so range [lo, hi) splits at mid = (lo + hi) / 2 on the axis of the range's
// largest extent, kept in axis_[mid] (a fixed axis cycle would split flat floors on z and visit both halves), with
// the range's bounding box to prune whole ranges.
class KdTree {
 public:
  explicit KdTree(std::vector<Eigen::Vector3d> points)
      : p_(std::move(points)), axis_(p_.size(), 0), box_min_(p_.size()), box_max_(p_.size()) {
    Build(0, p_.size());
  }

  // Squared distance to the nearest point, given an upper bound `best2` (squared).
  double Nearest2(const Eigen::Vector3d& q, double best2) const {
    Search(q, 0, p_.size(), best2);
    return best2;
  }

 private:
  void Build(size_t lo, size_t hi) {
    if (hi - lo <= kLeaf) return;
    Eigen::Vector3d min = p_[lo], max = p_[lo];
    for (size_t i = lo + 1; i < hi; ++i) {
      min = min.cwiseMin(p_[i]);
      max = max.cwiseMax(p_[i]);
    }
    int axis = 0;
    (max - min).maxCoeff(&axis);
    const size_t mid = (lo + hi) / 2;
    box_min_[mid] = min;
    box_max_[mid] = max;
    std::nth_element(p_.begin() + lo, p_.begin() + mid, p_.begin() + hi,
                     [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
    axis_[mid] = static_cast<uint8_t>(axis);
    Build(lo, mid);
    Build(mid + 1, hi);
  }

  void Search(const Eigen::Vector3d& q, size_t lo, size_t hi, double& best2) const {
    if (hi - lo <= kLeaf) {
      for (size_t i = lo; i < hi; ++i) best2 = std::min(best2, (p_[i] - q).squaredNorm());
      return;
    }
    const size_t mid = (lo + hi) / 2;
    // Whole range farther than the best so far (its bounding box): nothing to find.
    const Eigen::Vector3d outside = (box_min_[mid] - q).cwiseMax(q - box_max_[mid]).cwiseMax(0.0);
    if (outside.squaredNorm() >= best2) return;
    const int axis = axis_[mid];
    best2 = std::min(best2, (p_[mid] - q).squaredNorm());
    const double delta = q[axis] - p_[mid][axis];
    if (delta < 0) {
      Search(q, lo, mid, best2);
      if (delta * delta < best2) Search(q, mid + 1, hi, best2);
    } else {
      Search(q, mid + 1, hi, best2);
      if (delta * delta < best2) Search(q, lo, mid, best2);
    }
  }

  std::vector<Eigen::Vector3d> p_;
  std::vector<uint8_t> axis_;
  std::vector<Eigen::Vector3d> box_min_, box_max_;  // per range, at its mid index
};

}  // namespace

void EuclideanDistances(std::span<const uint32_t> set, size_t num_nodes, const PositionFn& position, double* out) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (set.empty()) {
    std::fill(out, out + num_nodes, kInf);
    return;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(set.size());
  for (uint32_t s : set) points.push_back(position(s));
  const KdTree tree(std::move(points));
  // Consecutive nodes are usually close: the previous answer plus the step bounds the next one and prunes the
  // search from the start.
  Eigen::Vector3d prev = position(0);
  double prev_d = std::sqrt(tree.Nearest2(prev, kInf));
  for (size_t v = 0; v < num_nodes; ++v) {
    const Eigen::Vector3d q = position(static_cast<uint32_t>(v));
    const double bound = prev_d + (q - prev).norm();
    const double d = std::sqrt(tree.Nearest2(q, bound * bound * (1.0 + 1e-12) + 1e-300));
    out[v] = d;
    prev = q;
    prev_d = d;
  }
}

double EuclideanScale(const ProductGraph& graph, const PositionFn& position) {
  double scale = 1.0;
  const size_t n = graph.num_nodes();
  for (uint32_t u = 0; u < n; ++u) {
    const Eigen::Vector3d pu = position(u);
    for (uint64_t e = graph.edge_offsets[u]; e < graph.edge_offsets[u + 1]; ++e) {
      const double len = (position(graph.edge_targets[e]) - pu).norm();
      if (len > 0.0) scale = std::min(scale, graph.edge_costs[e] / len);
    }
  }
  return scale;
}

}  // namespace sgplan::plan
