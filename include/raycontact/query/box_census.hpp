#pragma once
#include <cstdint>

#include "nearest_hit.hpp"

namespace raycontact {

/// What one ray meets in a binary tree when nothing is pruned by a best hit: every box it enters
/// within the window, and how many of those are false positives (no triangle below the box is
/// hit in the window). The paper's argument for OBBs over AABBs (Sec. 4) is that tight boxes have
/// fewer false positives; this measures it. A diagnostic: it visits more than nearest_hit does.
struct BoxCensus {
  std::uint64_t boxes_hit = 0;
  std::uint64_t false_positives = 0;
  std::uint64_t triangles_hit = 0;
  BoxCensus& operator+=(const BoxCensus& o) {
    boxes_hit += o.boxes_hit;
    false_positives += o.false_positives;
    triangles_hit += o.triangles_hit;
    return *this;
  }
};

namespace detail {
template <class BV, class Tester>
bool census_node(const TreeView<BV>& tree, const Tester& test, const Ray<typename BV::Scalar>& ray,
                 typename BV::Scalar t_min, typename BV::Scalar t_max, const QueryOptions& opt,
                 std::uint32_t node, BoxCensus& out) {
  using T = typename BV::Scalar;
  const Node<BV>& nd = tree.nodes[node];
  if (test(nd.bv, t_min, t_max).empty()) return false;
  ++out.boxes_hit;
  bool any = false;
  if (nd.is_leaf()) {
    for (std::uint32_t i = nd.index; i < nd.index + nd.count; ++i) {
      RayHit<T> h = RayHit<T>::none();
      if (improve(tree.triangles[i], ray, t_min, t_max, std::int32_t(tree.face_ids[i]), opt, h))
        any = true, ++out.triangles_hit;
    }
  } else {
    const bool l = census_node(tree, test, ray, t_min, t_max, opt, node + 1, out);
    const bool r = census_node(tree, test, ray, t_min, t_max, opt, nd.index, out);
    any = l || r;
  }
  if (!any) ++out.false_positives;
  return any;
}
}  // namespace detail

/// Census of one ray over [t_min, t_max] (recursion depth <= max_tree_depth).
template <class BV>
BoxCensus box_census(const TreeView<BV>& tree, const Ray<typename BV::Scalar>& ray,
                     typename BV::Scalar t_min, typename BV::Scalar t_max,
                     const QueryOptions& opt = {}) {
  BoxCensus out;
  if (tree.node_count == 0 || !(is_finite(ray.origin) && is_finite(ray.dir))) return out;
  const typename detail::BoxTesterOf<BV>::type test(ray);
  detail::census_node(tree, test, ray, t_min, t_max, opt, 0u, out);
  return out;
}

}  // namespace raycontact
