#pragma once
#include <cstdint>
#include <vector>

#include "../geometry/ray_triangle.hpp"

namespace raycontact {

/// Depth limit of any tree (traversal stacks are sized from it; the builder enforces it).
inline constexpr std::uint32_t max_tree_depth = 96;

/// One node of a flattened bounding-volume tree in depth-first pre-order. Internal nodes
/// (count == 0) have their left child at the next index and their right child at `index`;
/// leaves (count > 0) own primitives [index, index + count) of the tree's primitive arrays.
template <class BV>
struct Node {
  BV bv;
  std::uint32_t index;
  std::uint32_t count;
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE bool is_leaf() const { return count != 0; }
};

/// Trivially copyable, non-owning view of a tree: what a traversal (CPU or device) needs.
template <class BV>
struct TreeView {
  using Scalar = typename BV::Scalar;
  const Node<BV>* nodes;
  std::uint32_t node_count;
  const TriangleEdges<Scalar>* triangles;  // in leaf order
  const std::uint32_t* face_ids;           // leaf order -> mesh face index
  const std::uint32_t* face_slots;         // mesh face index -> leaf order
  std::uint32_t face_count;
};

/// The triangle of mesh face `face` as a binary tree stores it (the wide tree's overload is in
/// tree/wide_tree.hpp).
template <class BV>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE const TriangleEdges<typename BV::Scalar>& triangle_of(
    const TreeView<BV>& tree, std::uint32_t face) {
  return tree.triangles[tree.face_slots[face]];
}

/// A bounding-volume tree over a triangle mesh (BV = Obb<T> as in the paper, or Aabb<T>).
/// Self-contained: it keeps its own copy of the triangles in leaf order, so queries need no mesh.
template <class BV>
struct Tree {
  using Scalar = typename BV::Scalar;
  using BoundingVolume = BV;
  std::vector<Node<BV>> nodes;
  std::vector<TriangleEdges<Scalar>> triangles;
  std::vector<std::uint32_t> face_ids;
  std::vector<std::uint32_t> face_slots;
  std::uint32_t depth = 0;  // number of levels (1 for a single leaf, 0 for an empty tree)

  [[nodiscard]] TreeView<BV> view() const {
    return {nodes.data(),    std::uint32_t(nodes.size()), triangles.data(),
            face_ids.data(), face_slots.data(),           std::uint32_t(face_ids.size())};
  }
  [[nodiscard]] bool empty() const { return nodes.empty(); }
};

}  // namespace raycontact
