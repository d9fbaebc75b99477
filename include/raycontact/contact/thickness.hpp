#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../execution/policy.hpp"
#include "../mesh/require_valid.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "../query/nearest_hit.hpp"
#include "../query/nearest_hit_wide.hpp"
#include "../tree/tree.hpp"
#include "../tree/wide_tree.hpp"

namespace raycontact {

/// What a ray to the bone gives where it finds nothing, or a depth outside the bounds.
///   clamp (raycontact's rule, the default of the library): search up to max_distance; a miss
///     takes `fallback`; a depth outside [min_thickness, max_thickness] is clamped to it. Better
///     where the back mesh has holes or the ray leaves through the far side of the bone: the
///     face keeps a thickness near its neighbours'.
///   jam (OpenSim JAM's Smith2018ContactMesh rule, the default for .osim contacts): search without
///     limit; a miss and a depth above max_thickness both take min_thickness; a depth below
///     min_thickness is raised to it.
enum class ThicknessRule { clamp, jam };

/// The rule named `name` ("jam" or "clamp"; `who` prefixes the Error for any other): the one
/// spelling the CLI and Python accept.
[[nodiscard]] inline ThicknessRule thickness_rule_named(const std::string& name,
                                                        const std::string& who) {
  if (name == "jam") return ThicknessRule::jam;
  if (name == "clamp") return ThicknessRule::clamp;
  throw Error(who + " must be jam or clamp, not '" + name + "'");
}

/// How cartilage thickness is measured from the bone (paper Sec. 2.2).
template <class T>
struct ThicknessConfig {
  T max_distance = T(0.01);  // search the bone up to this far below the surface, metres (clamp)
  T min_thickness = T(0.0005);
  T max_thickness = T(0.008);
  T fallback = T(0.003);  // used where no bone is found within max_distance (clamp)
  ThicknessRule rule = ThicknessRule::clamp;
};

template <class T>
struct ThicknessResult {
  std::vector<T> thickness;  // per cartilage face, metres
  std::size_t missed = 0;    // no bone hit: fallback (clamp) or min_thickness (jam) used
  std::size_t clamped = 0;   // clamp: outside the bounds, clamped; jam: below min, raised
  std::size_t beyond_max = 0;  // jam only: deeper than max_thickness, min_thickness used
};

/// Local thickness of each cartilage face: distance from its centre along its inward normal
/// (-n, toward the bone) to the nearest bone face of `bone_tree` (bone in the cartilage's frame),
/// misses and bounds by cfg.rule.
template <class Policy, class TreeT>
ThicknessResult<typename TreeT::Scalar> compute_thickness(
    const ExecutionPolicy<Policy>& policy, const TriangleMesh<typename TreeT::Scalar>& cartilage,
    const TreeT& bone_tree, const ThicknessConfig<typename TreeT::Scalar>& cfg = {}) {
  using T = typename TreeT::Scalar;
  ThicknessResult<T> out;
  const std::size_t n = cartilage.face_count();
  const bool jam = cfg.rule == ThicknessRule::jam;
  out.thickness.assign(n, jam ? cfg.min_thickness : cfg.fallback);  // what a miss keeps
  std::vector<char> status(n, 0);
  const auto view = bone_tree.view();
  for_each_range(policy.derived(), n, [&](std::size_t b, std::size_t e) {
    for (std::size_t f = b; f < e; ++f) {
      const Ray<T> ray{cartilage.centroids()[f], -cartilage.normals()[f]};
      const RayHit<T> h = nearest_hit(view, ray, T(0), jam ? std::numeric_limits<T>::max()
                                                            : cfg.max_distance);
      if (!h.valid() || !(cartilage.areas()[f] > T(0))) {
        status[f] = 1;
        continue;
      }
      T t = h.t;
      if (jam && t > cfg.max_thickness) {
        out.thickness[f] = cfg.min_thickness, status[f] = 3;
        continue;
      }
      if (t < cfg.min_thickness) t = cfg.min_thickness, status[f] = 2;
      if (t > cfg.max_thickness) t = cfg.max_thickness, status[f] = 2;
      out.thickness[f] = t;
    }
  });
  for (char s : status) out.missed += s == 1, out.clamped += s == 2, out.beyond_max += s == 3;
  return out;
}

/// compute_thickness against a bone mesh (in the cartilage's frame): checks the bone (Error naming
/// `what`), builds its tree with `policy`, casts the rays. Every tree returns the same nearest hit,
/// so the result does not depend on the tree kind; the wide tree is the fastest.
template <class Policy, class T>
ThicknessResult<T> bone_ray_thickness(const ExecutionPolicy<Policy>& policy,
                                      const TriangleMesh<T>& cartilage, const TriangleMesh<T>& bone,
                                      const std::string& what = "bone mesh",
                                      const ThicknessConfig<T>& cfg = {}) {
  require_valid(bone, what);
  return compute_thickness(policy, cartilage, build_wide(policy, bone), cfg);
}

}  // namespace raycontact
