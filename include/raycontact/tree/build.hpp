#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

#include "../core/error.hpp"
#include "../execution/policy.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "detail/bv_fit.hpp"
#include "tree.hpp"

namespace raycontact {

/// How a node's triangles are split in two (by their centroids).
enum class SplitRule : std::uint8_t {
  tree_default,  ///< mean for binary trees (the paper's rule), sah for wide trees
  mean,          ///< at the mean centroid along the bounding volume's longest axis (the paper)
  sah,           ///< binned surface-area heuristic, 16 bins on each axis (AABB trees only)
};

/// Top-down builder settings (documented defaults).
struct BuildConfig {
  /// Triangles per leaf; 0 takes the tree's default: 1 for binary trees (the paper's tree, a box
  /// around every single triangle), 4 for wide trees (one float leaf block, measured fastest).
  std::uint32_t leaf_size = 0;
  /// Below this depth a node is split by `split`; deeper nodes (and nodes whose split puts every
  /// triangle on one side) are split at the median along the longest axis, which bounds the depth
  /// by max_mean_split_depth + log2(n).
  std::uint32_t max_mean_split_depth = 32;
  /// Subtrees with fewer triangles are not split further across the pool (parallel builds only).
  std::uint32_t parallel_grain = 4096;
  SplitRule split = SplitRule::tree_default;
};

namespace detail {

template <class BV>
class TopDownBuilder {
 public:
  using FaceData = typename BvFit<BV>::FaceData;
  TopDownBuilder(const std::vector<FaceData>& fm, std::vector<std::uint32_t>& prims,
                 const BuildConfig& cfg)
      : fm_(fm), prims_(prims), cfg_(cfg) {}

  /// Appends the subtree over prims_[begin, end) to `out` in pre-order (indices relative to
  /// out.size() at entry + base); returns its depth. Sequential.
  std::uint32_t build(std::vector<Node<BV>>& out, std::uint32_t base, std::uint32_t begin,
                      std::uint32_t end, std::uint32_t depth) {
    const std::uint32_t n = end - begin;
    Eigen::Matrix3d axes;
    const BV bv = BvFit<BV>::fit(fm_, prims_.data() + begin, n, axes);
    const std::size_t self = out.size();
    out.push_back(Node<BV>{bv, begin, n});
    if (n <= cfg_.leaf_size) return 1;
    const std::uint32_t mid = split(bv, axes, begin, end, depth);
    out[self].count = 0;
    const std::uint32_t dl = build(out, base, begin, mid, depth + 1);
    out[self].index = std::uint32_t(base + out.size());
    const std::uint32_t dr = build(out, base, mid, end, depth + 1);
    return 1 + std::max(dl, dr);
  }

  /// The whole tree over prims_[0, n) into `out` (empty), its top `levels` levels split here and
  /// the subtrees below them built as chunks on the process-wide pool (execution/thread_pool.hpp),
  /// then spliced in pre-order: the layout is the sequential one by construction. Returns the
  /// depth.
  std::uint32_t build_parallel(std::vector<Node<BV>>& out, std::uint32_t n, int levels) {
    struct Top {  // a node split here, or a subtree built on the pool (task >= 0)
      Node<BV> node{};
      int left = -1, right = -1, task = -1;
    };
    struct Task {
      std::uint32_t begin, end, depth;
      std::vector<Node<BV>> nodes;
      std::uint32_t height;
    };
    std::vector<Top> tops;
    std::vector<Task> tasks;
    std::function<int(std::uint32_t, std::uint32_t, std::uint32_t, int)> plan =
        [&](std::uint32_t b, std::uint32_t e, std::uint32_t depth, int lv) {
          const int i = int(tops.size());
          tops.emplace_back();
          if (lv <= 0 || e - b < cfg_.parallel_grain) {
            tops[std::size_t(i)].task = int(tasks.size());
            tasks.push_back(Task{b, e, depth, {}, 0});
            return i;
          }
          Eigen::Matrix3d axes;
          const BV bv = BvFit<BV>::fit(fm_, prims_.data() + b, e - b, axes);
          tops[std::size_t(i)].node = Node<BV>{bv, b, e - b};
          if (e - b <= cfg_.leaf_size) return i;
          const std::uint32_t mid = split(bv, axes, b, e, depth);
          tops[std::size_t(i)].node.count = 0;
          const int l = plan(b, mid, depth + 1, lv - 1);
          const int r = plan(mid, e, depth + 1, lv - 1);
          tops[std::size_t(i)].left = l, tops[std::size_t(i)].right = r;
          return i;
        };
    plan(0, n, 0, levels);
    ThreadPool::instance().run(tasks.size(), 1u << std::min(levels, 16), [&](std::size_t t) {
      Task& k = tasks[t];
      k.height = build(k.nodes, 0, k.begin, k.end, k.depth);
    });
    std::function<std::uint32_t(int)> emit = [&](int i) -> std::uint32_t {
      const Top& t = tops[std::size_t(i)];
      if (t.task >= 0) {
        const Task& k = tasks[std::size_t(t.task)];
        append(out, k.nodes, std::uint32_t(out.size()));
        return k.height;
      }
      const std::size_t self = out.size();
      out.push_back(t.node);
      if (t.left < 0) return 1;  // a leaf
      const std::uint32_t dl = emit(t.left);
      out[self].index = std::uint32_t(out.size());
      const std::uint32_t dr = emit(t.right);
      return 1 + std::max(dl, dr);
    };
    return emit(0);
  }

 private:
  static void append(std::vector<Node<BV>>& out, const std::vector<Node<BV>>& sub,
                     std::uint32_t offset) {
    for (Node<BV> nd : sub) {
      if (!nd.is_leaf()) nd.index += offset;
      out.push_back(nd);
    }
  }

  std::uint32_t split(const BV& bv, const Eigen::Matrix3d& axes, std::uint32_t begin,
                      std::uint32_t end, std::uint32_t depth) {
    const Eigen::Vector3d ext = BvFit<BV>::extents(bv);
    int k = 0;
    if (ext[1] > ext[k]) k = 1;
    if (ext[2] > ext[k]) k = 2;
    const Eigen::Vector3d axis = axes.col(k);
    auto proj = [&](std::uint32_t f) { return fm_[f].centroid.dot(axis); };
    std::uint32_t* first = prims_.data() + begin;
    std::uint32_t* last = prims_.data() + end;
    if constexpr (std::is_same_v<FaceData, FaceBox>) {
      if (cfg_.split == SplitRule::sah && depth < cfg_.max_mean_split_depth) {
        const std::uint32_t m = sah_split(begin, end);
        if (m != begin && m != end) return m;
      }
    }
    if (cfg_.split == SplitRule::mean && depth < cfg_.max_mean_split_depth) {
      double mean = 0;
      for (auto* p = first; p != last; ++p) mean += proj(*p);
      mean /= double(end - begin);
      // std::partition is deterministic: the same range gives the same result on any thread.
      auto* m = std::partition(first, last, [&](std::uint32_t f) { return proj(f) < mean; });
      if (m != first && m != last) return std::uint32_t(m - prims_.data());
    }
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(first, prims_.data() + mid, last, [&](std::uint32_t a, std::uint32_t b) {
      const double pa = proj(a), pb = proj(b);
      return pa < pb || (pa == pb && a < b);
    });
    return mid;
  }

  /// Binned SAH (Wald 2007): 16 bins of the centroid bounds on each axis, the plane with the
  /// least sum of child box area x triangle count; returns the partition point (begin or end when
  /// no plane separates the centroids).
  std::uint32_t sah_split(std::uint32_t begin, std::uint32_t end) {
    constexpr int bins = 16;
    std::uint32_t* first = prims_.data() + begin;
    std::uint32_t* last = prims_.data() + end;
    Eigen::Vector3d clo = Eigen::Vector3d::Constant(INFINITY),
                    chi = Eigen::Vector3d::Constant(-INFINITY);
    for (auto* p = first; p != last; ++p)
      clo = clo.cwiseMin(fm_[*p].centroid), chi = chi.cwiseMax(fm_[*p].centroid);
    struct Bin {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY),
                      hi = Eigen::Vector3d::Constant(-INFINITY);
      std::uint32_t n = 0;
    };
    auto area = [](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
      const Eigen::Vector3d e = hi - lo;
      return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
    };
    Bin b[3][bins];  // one pass over the faces bins all three axes
    double scale[3];
    for (int a = 0; a < 3; ++a) scale[a] = chi[a] > clo[a] ? bins / (chi[a] - clo[a]) : 0.0;
    for (auto* p = first; p != last; ++p) {
      const FaceBox& f = fm_[*p];
      for (int a = 0; a < 3; ++a) {
        Bin& bin = b[a][std::min(bins - 1, int((f.centroid[a] - clo[a]) * scale[a]))];
        bin.lo = bin.lo.cwiseMin(f.lo), bin.hi = bin.hi.cwiseMax(f.hi), ++bin.n;
      }
    }
    double best_cost = INFINITY;
    int best_axis = -1, best_plane = 0;
    for (int a = 0; a < 3; ++a) {
      if (scale[a] == 0.0) continue;  // all centroids in one plane across this axis
      double right_cost[bins];        // right_cost[i]: bins i.. on the right
      Bin acc;
      for (int i = bins - 1; i > 0; --i) {
        acc.lo = acc.lo.cwiseMin(b[a][i].lo), acc.hi = acc.hi.cwiseMax(b[a][i].hi),
        acc.n += b[a][i].n;
        right_cost[i] = acc.n ? area(acc.lo, acc.hi) * acc.n : 0;
      }
      acc = Bin{};
      for (int i = 1; i < bins; ++i) {  // plane i: bins < i on the left
        acc.lo = acc.lo.cwiseMin(b[a][i - 1].lo), acc.hi = acc.hi.cwiseMax(b[a][i - 1].hi),
        acc.n += b[a][i - 1].n;
        const double cost = (acc.n ? area(acc.lo, acc.hi) * acc.n : 0) + right_cost[i];
        if (cost < best_cost) best_cost = cost, best_axis = a, best_plane = i;
      }
    }
    if (best_axis < 0) return begin;
    const double lo = clo[best_axis], sc = scale[best_axis];
    auto* m = std::partition(first, last, [&](std::uint32_t f) {
      return std::min(bins - 1, int((fm_[f].centroid[best_axis] - lo) * sc)) < best_plane;
    });
    return std::uint32_t(m - prims_.data());
  }

  const std::vector<FaceData>& fm_;
  std::vector<std::uint32_t>& prims_;
  const BuildConfig& cfg_;
};

/// cfg with leaf_size 0 and SplitRule::tree_default replaced by the tree type's defaults.
inline BuildConfig with_tree_defaults(BuildConfig cfg, std::uint32_t leaf_size, SplitRule split) {
  if (cfg.leaf_size == 0) cfg.leaf_size = leaf_size;
  if (cfg.split == SplitRule::tree_default) cfg.split = split;
  return cfg;
}

/// with_triangles false leaves `triangles` and `face_slots` empty: for build_wide, which reads the
/// triangles straight from the mesh into its leaf blocks (fewer fresh pages to fault in).
template <class BV, class T>
Tree<BV> build_tree(const TriangleMesh<T>& mesh, const BuildConfig& given, int spawn_levels,
                    bool with_triangles = true) {
  static_assert(std::is_same_v<typename BV::Scalar, T>,
                "bounding volume and mesh must share the scalar type");
  const BuildConfig cfg = with_tree_defaults(given, 1, SplitRule::mean);
  if (cfg.leaf_size < 1) throw Error("BuildConfig::leaf_size must be at least 1 (0: the default)");
  if (cfg.split == SplitRule::sah && !std::is_same_v<BV, Aabb<T>>)
    throw Error("SplitRule::sah is for AABB trees only");
  if (mesh.face_count() >= std::size_t(UINT32_MAX))
    throw Error("mesh has too many faces for a tree (>= 2^32)");
  Tree<BV> tree;
  const auto n = std::uint32_t(mesh.face_count());
  if (n == 0) return tree;
  const auto fm = BvFit<BV>::face_data(mesh);
  tree.face_ids.resize(n);
  std::iota(tree.face_ids.begin(), tree.face_ids.end(), 0u);
  tree.nodes.reserve(2 * std::size_t(n));
  TopDownBuilder<BV> b(fm, tree.face_ids, cfg);
  tree.depth = spawn_levels > 0 ? b.build_parallel(tree.nodes, n, spawn_levels)
                                : b.build(tree.nodes, 0, 0, n, 0);
  if (tree.depth > max_tree_depth) throw Error("tree depth exceeds the supported maximum");
  if (!with_triangles) return tree;
  tree.triangles.resize(n);
  tree.face_slots.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    tree.triangles[i] = mesh.triangle(tree.face_ids[i]);
    tree.face_slots[tree.face_ids[i]] = i;
  }
  return tree;
}

}  // namespace detail

/// Builds a top-down tree of bounding volumes BV (Obb<T> or Aabb<T>) over the mesh's faces, on
/// the calling thread. Empty meshes give an empty tree (every query misses).
template <class BV, class T>
[[nodiscard]] Tree<BV> build(const SequentialPolicy&, const TriangleMesh<T>& mesh,
                             const BuildConfig& cfg = {}) {
  return detail::build_tree<BV>(mesh, cfg, 0);
}

namespace detail {
/// Levels of the top-down build split before the pool builds the subtrees below them.
inline int spawn_levels(const SequentialPolicy&) { return 0; }
inline int spawn_levels(const ParallelPolicy& policy) {
  int levels = 0;
  while ((1u << levels) < policy.thread_count()) ++levels;
  return levels;
}
}  // namespace detail

/// Parallel build: the top levels' subtrees are built on the worker pool; the result is
/// identical, node for node, to the sequential build.
template <class BV, class T>
[[nodiscard]] Tree<BV> build(const ParallelPolicy& policy, const TriangleMesh<T>& mesh,
                             const BuildConfig& cfg = {}) {
  return detail::build_tree<BV>(mesh, cfg, detail::spawn_levels(policy));
}

/// Sequential build (no policy given).
template <class BV, class T>
[[nodiscard]] Tree<BV> build(const TriangleMesh<T>& mesh, const BuildConfig& cfg = {}) {
  return build<BV>(seq, mesh, cfg);
}

}  // namespace raycontact
