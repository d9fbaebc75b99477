#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "../core/error.hpp"
#include "../core/float_rounding.hpp"
#include "../execution/policy.hpp"
#include "../geometry/aabb.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "build.hpp"
#include "tree.hpp"

namespace raycontact {

/// A node of the 4-wide tree: the axis-aligned boxes of up to four children in float,
/// structure-of-arrays ([axis][lane]) so that one SIMD instruction tests all four. Lane i is an
/// inner node (count[i] == 0, child[i] = its node index), a leaf (count[i] > 0 triangles, held by
/// the ceil(count[i] / 4) leaf blocks from child[i] on) or empty (count 0, child = UINT32_MAX, and
/// lo = hi = +inf, a box no ray enters).
/// Boxes are rounded outward from double, so they contain their triangles exactly.
struct WideNode {
  alignas(16) float lo[3][4];
  alignas(16) float hi[3][4];
  std::uint32_t child[4];
  std::uint32_t count[4];
};

/// Up to four triangles of one leaf in float, structure of arrays ([component][lane]), for the
/// four-at-once conservative pre-test of the wide traversal (query/nearest_hit_wide.hpp), with
/// their mesh face indices; the exact test of those that pass reads the triangle in T from the
/// tree's own copy of the mesh (WideTree::vertices, ::triangles). Lanes >= count are zero.
template <class T>
struct LeafBlock {
  alignas(16) float v0[3][4];
  alignas(16) float e1[3][4];
  alignas(16) float e2[3][4];
  std::uint32_t count;
  std::int32_t face[4];
};

/// The vertex indices of one mesh face (a plain struct: device code reads it too).
struct TriangleIndices {
  std::uint32_t v[3];
};

/// Non-owning, trivially copyable view of a WideTree (what traversals need).
template <class T>
struct WideTreeView {
  using Scalar = T;
  const WideNode* nodes;
  std::uint32_t node_count;
  const LeafBlock<T>* blocks;
  const std::uint32_t* face_ids;     // leaf order -> mesh face index
  const Vec3<T>* vertices;           // the mesh's
  const TriangleIndices* triangles;  // mesh face index -> its vertices
  std::uint32_t face_count;
  Aabb<T> bounds;     // of the whole mesh, in T
  float coord_bound;  // no vertex coordinate exceeds it in magnitude
};

/// The triangle of mesh face `face` in a wide tree (as triangle_of for binary trees): the same
/// values as TriangleMesh::triangle, from the tree's copy of the mesh.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE TriangleEdges<T> triangle_of(
    const WideTreeView<T>& tree, std::uint32_t face) {
  const TriangleIndices& i = tree.triangles[face];
  return make_triangle_edges(tree.vertices[i.v[0]], tree.vertices[i.v[1]], tree.vertices[i.v[2]]);
}

/// 4-wide tree with float child boxes and float leaf blocks, collapsed from a binary top-down
/// tree: the faster query structure on CPUs. Queries on it return exactly what the binary tree
/// returns (the float box and triangle pre-tests are conservative and the final triangle tests
/// run in T, see query/nearest_hit_wide.hpp).
template <class T>
struct WideTree {
  using Scalar = T;
  std::vector<WideNode> nodes;
  std::vector<LeafBlock<T>> blocks;
  std::vector<std::uint32_t> face_ids;
  std::vector<Vec3<T>> vertices;           // the mesh's, for the exact triangle tests
  std::vector<TriangleIndices> triangles;  // per mesh face
  Aabb<T> bounds{};

  [[nodiscard]] WideTreeView<T> view() const {
    double m = 0;
    for (int a = 0; a < 3; ++a)
      m = std::max(m, std::max(std::abs(double(bounds.lo[a])), std::abs(double(bounds.hi[a]))));
    return {nodes.data(),
            std::uint32_t(nodes.size()),
            blocks.data(),
            face_ids.data(),
            vertices.data(),
            triangles.data(),
            std::uint32_t(face_ids.size()),
            bounds,
            detail::float_above(m)};
  }
  [[nodiscard]] bool empty() const { return nodes.empty(); }
};

namespace detail {

template <class BV>
class WideCollapser {
 public:
  using T = typename BV::Scalar;
  /// mesh: the one the binary tree was built over (the blocks copy its triangles).
  WideCollapser(const Tree<BV>& bin, WideTree<T>& out, const TriangleMesh<T>& mesh)
      : bin_(bin), out_(out), mesh_(mesh) {
    // The binary AABBs already contain their triangles with padding (BvFit): box() reads them.
    if constexpr (std::is_same_v<BV, Aabb<T>>) return;
    box_.resize(bin.nodes.size());
    // Exact (double) AABB of every binary node's triangles, bottom-up (children follow parents).
    for (std::size_t i = bin.nodes.size(); i-- > 0;) {
      const Node<BV>& nd = bin.nodes[i];
      Box b;
      if (nd.is_leaf()) {
        for (std::uint32_t k = nd.index; k < nd.index + nd.count; ++k) {
          const TriangleEdges<T>& t = bin.triangles[k];
          const Vec3<double> v0 = cast<double>(t.v0);
          // vertices exactly as the triangle test sees them: v0, v0 + e1, v0 + e2 (rounded in T)
          const Vec3<T> v1 = t.v0 + t.e1, v2 = t.v0 + t.e2;
          b.add(v0);
          b.add(cast<double>(v1));
          b.add(cast<double>(v2));
          // the test uses e1, e2 directly, so also cover v0 + e (in double) against rounding in v1
          b.add(v0 + cast<double>(t.e1));
          b.add(v0 + cast<double>(t.e2));
        }
        // Cover the ray-triangle test's barycentric slack (as BvFit does for the binary tree).
        const Vec3<double> ext = b.hi - b.lo;
        const double pad =
            double(ScalarTraits<T>::box_padding) * std::max(ext.x, std::max(ext.y, ext.z)) +
            double(ScalarTraits<T>::box_padding_abs);
        b.lo = b.lo - Vec3<double>{pad, pad, pad};
        b.hi = b.hi + Vec3<double>{pad, pad, pad};
      } else {
        b = box_[i + 1];
        b.merge(box_[nd.index]);
      }
      box_[i] = b;
    }
  }

  /// The binary nodes that become the lanes of the wide node over `bin_node`: its children, then
  /// the inner lane with the largest box surface opened until there are four. Returns how many.
  int choose_lanes(std::uint32_t bin_node, std::uint32_t lanes[4]) const {
    const Node<BV>& nd = bin_.nodes[bin_node];
    if (nd.is_leaf()) {
      lanes[0] = bin_node;  // a tree that is a single leaf: one lane
      return 1;
    }
    int n = 0;
    lanes[n++] = bin_node + 1;
    lanes[n++] = nd.index;
    while (n < 4) {
      int best = -1;
      double best_area = -1;
      for (int i = 0; i < n; ++i) {
        if (bin_.nodes[lanes[i]].is_leaf()) continue;
        const double area = box(lanes[i]).area();
        if (area > best_area) best = i, best_area = area;
      }
      if (best < 0) break;
      const std::uint32_t open = lanes[best];
      lanes[best] = open + 1;
      lanes[n++] = bin_.nodes[open].index;
    }
    return n;
  }

  /// Wide nodes and leaf blocks that collapse(bin_node) appends, to reserve them exactly (a
  /// shrink_to_fit copy would fault in the pages of a second array).
  void count(std::uint32_t bin_node, std::size_t& nodes, std::size_t& blocks) const {
    std::uint32_t lanes[4];
    const int n = choose_lanes(bin_node, lanes);
    ++nodes;
    for (int i = 0; i < n; ++i) {
      const Node<BV>& c = bin_.nodes[lanes[i]];
      if (c.is_leaf())
        blocks += (c.count + 3) / 4;
      else
        count(lanes[i], nodes, blocks);
    }
  }

  /// Appends the wide node over binary node `bin_node` and, depth first, its inner lanes.
  void collapse(std::uint32_t bin_node) {
    const std::uint32_t self = std::uint32_t(out_.nodes.size());
    out_.nodes.emplace_back();
    std::uint32_t lanes[4];
    const int n = choose_lanes(bin_node, lanes);
    for (int i = 0; i < 4; ++i) {
      WideNode& w = out_.nodes[self];
      if (i >= n) {
        // lo = hi = +inf: every slab interval of this box is empty, whatever the ray's direction
        for (int a = 0; a < 3; ++a)
          w.lo[a][i] = w.hi[a][i] = std::numeric_limits<float>::infinity();
        w.child[i] = UINT32_MAX;
        w.count[i] = 0;
        continue;
      }
      const Box b = box(lanes[i]);
      for (int a = 0; a < 3; ++a) {
        w.lo[a][i] = float_below(b.lo[a]);
        w.hi[a][i] = float_above(b.hi[a]);
      }
      const Node<BV>& c = bin_.nodes[lanes[i]];
      if (c.is_leaf()) {
        w.child[i] = std::uint32_t(out_.blocks.size());
        w.count[i] = c.count;
        add_blocks(c.index, c.count);
      } else {
        w.child[i] = std::uint32_t(out_.nodes.size());  // the subtree starts at the next node
        w.count[i] = 0;
        collapse(lanes[i]);  // may reallocate out_.nodes: w is not used after this
      }
    }
  }

 private:
  /// Leaf blocks of the triangles in slots [first, first + count), four per block.
  void add_blocks(std::uint32_t first, std::uint32_t count) {
    for (std::uint32_t b = 0; b < count; b += 4) {
      LeafBlock<T> blk{};
      blk.count = std::min<std::uint32_t>(4, count - b);
      for (std::uint32_t k = 0; k < blk.count; ++k) {
        const std::uint32_t face = bin_.face_ids[first + b + k];
        const TriangleEdges<T> t = mesh_.triangle(face);
        blk.face[k] = std::int32_t(face);
        for (int a = 0; a < 3; ++a) {
          blk.v0[a][k] = float(t.v0[a]);
          blk.e1[a][k] = float(t.e1[a]);
          blk.e2[a][k] = float(t.e2[a]);
        }
      }
      out_.blocks.push_back(blk);
    }
  }
  struct Box {
    Vec3<double> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    void add(const Vec3<double>& p) {
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
    }
    void merge(const Box& o) {
      add(o.lo);
      add(o.hi);
    }
    [[nodiscard]] double area() const {
      const Vec3<double> e = hi - lo;
      return e.x * e.y + e.y * e.z + e.z * e.x;
    }
  };
  Box box(std::uint32_t i) const {
    if constexpr (std::is_same_v<BV, Aabb<T>>) {
      Box b;
      b.lo = cast<double>(bin_.nodes[i].bv.lo);
      b.hi = cast<double>(bin_.nodes[i].bv.hi);
      return b;
    } else {
      return box_[i];
    }
  }
  const Tree<BV>& bin_;
  WideTree<T>& out_;
  const TriangleMesh<T>& mesh_;
  std::vector<Box> box_;
};

/// Asks Linux for transparent huge pages over the 2 MiB-aligned interior of [p, p + bytes) before
/// it is first written: a fresh process then faults in a large tree in a few huge pages instead of
/// a thousand small ones (each ~10 us on a VM). Advice only; nothing changes where THP is off.
inline void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__) && !defined(__CUDA_ARCH__)
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
  const std::uintptr_t a = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  if (e > a) (void)madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

template <class BV>
void collapse_nodes(const Tree<BV>& bin, WideTree<typename BV::Scalar>& out,
                    const TriangleMesh<typename BV::Scalar>& mesh) {
  using T = typename BV::Scalar;
  if (bin.nodes.empty()) return;
  if (bin.face_ids.size() != mesh.face_count())
    throw Error("collapse_to_wide: the tree was not built over this mesh (face counts differ)");
  if (bin.face_ids.size() >= std::size_t(UINT32_MAX / 4))
    throw Error("mesh has too many faces for a wide tree (>= 2^30)");
  out.vertices = mesh.vertices();
  out.triangles.resize(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (int k = 0; k < 3; ++k) out.triangles[f].v[k] = mesh.faces()[f][std::size_t(k)];
  WideCollapser<BV> c(bin, out, mesh);
  std::size_t nodes = 0, blocks = 0;
  c.count(0, nodes, blocks);
  out.nodes.reserve(nodes);
  out.blocks.reserve(blocks);
  advise_huge_pages(out.blocks.data(), blocks * sizeof(LeafBlock<T>));
  c.collapse(0);
  const WideNode& root = out.nodes[0];
  Vec3<T> lo{infinity<T>(), infinity<T>(), infinity<T>()},
      hi{-infinity<T>(), -infinity<T>(), -infinity<T>()};
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a)
      if (root.child[i] != UINT32_MAX)
        lo[a] = std::min(lo[a], T(root.lo[a][i])), hi[a] = std::max(hi[a], T(root.hi[a][i]));
  out.bounds = {lo, hi};
}
}  // namespace detail

/// Collapses a binary tree (any bounding volume), built over `mesh`, into a wide tree; leaves and
/// their triangle order are kept (face_ids), so both answer every query identically.
template <class BV>
[[nodiscard]] WideTree<typename BV::Scalar> collapse_to_wide(
    const Tree<BV>& bin, const TriangleMesh<typename BV::Scalar>& mesh) {
  WideTree<typename BV::Scalar> out;
  detail::collapse_nodes(bin, out, mesh);
  out.face_ids = bin.face_ids;
  return out;
}

/// Builds the binary AABB tree with `policy` and collapses it (BuildConfig as for build(); the
/// defaults here are leaf size 4, one full leaf block, and SAH splits).
template <class Policy, class T>
[[nodiscard]] WideTree<T> build_wide(const ExecutionPolicy<Policy>& policy,
                                     const TriangleMesh<T>& mesh, const BuildConfig& cfg = {}) {
  const BuildConfig c = detail::with_tree_defaults(cfg, 4, SplitRule::sah);
  Tree<Aabb<T>> bin =
      detail::build_tree<Aabb<T>>(mesh, c, detail::spawn_levels(policy.derived()), false);
  WideTree<T> out;
  detail::collapse_nodes(bin, out, mesh);
  out.face_ids = std::move(bin.face_ids);
  return out;
}

}  // namespace raycontact
