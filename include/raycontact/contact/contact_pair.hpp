#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../execution/policy.hpp"
#include "../geometry/morton.hpp"
#include "../geometry/obb.hpp"
#include "../mesh/require_valid.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "../tree/build.hpp"
#include "../tree/wide_tree.hpp"
#include "layer.hpp"
#include "plausibility.hpp"
#include "pressure_law.hpp"

namespace raycontact {

/// Settings of a contact evaluation (documented defaults).
template <class T>
struct ContactConfig {
  PressureLaw law = PressureLaw::logarithmic;  // Eq. 1 of the paper
  LayerModel layers = LayerModel::lumped;
  /// Depth window: only hits with min_proximity <= d <= max_proximity are searched, in metres
  /// (d > 0 overlap, d < 0 gap). The ray parameter window is t in [-max_proximity, -min_proximity].
  T min_proximity = T(-0.01);
  T max_proximity = T(0.01);
  /// Log law: beyond d = log_limit * h the law continues along its tangent (see pressure_law.hpp).
  T log_limit = T(0.95);
  /// Only target faces that face the casting face count as hits (QueryOptions::facing_only).
  bool facing_only = false;
  /// Point about which the moment is reported, in the target frame, metres.
  Vec3<T> moment_point{T(0), T(0), T(0)};
};

/// The tree type a contact pair uses for the key TreeKind: a bounding volume (Obb<T> as in the
/// paper, Aabb<T>) means the binary Tree<BV>; WideTree<T> (the default: fastest on CPUs) is itself.
template <class TreeKind>
struct TreeTypeFor {
  using type = Tree<TreeKind>;
};
template <class T>
struct TreeTypeFor<WideTree<T>> {
  using type = WideTree<T>;
};

/// Builds the tree type of TreeTypeFor<TreeKind> over a mesh.
template <class TreeKind, class Policy, class T>
[[nodiscard]] typename TreeTypeFor<TreeKind>::type build_tree_for(
    const ExecutionPolicy<Policy>& policy, const TriangleMesh<T>& mesh,
    const BuildConfig& cfg = {}) {
  if constexpr (std::is_same_v<typename TreeTypeFor<TreeKind>::type, WideTree<T>>)
    return build_wide(policy, mesh, cfg);
  else
    return build<TreeKind>(policy.derived(), mesh, cfg);
}

/// One casting mesh (tibia, patella) against one target mesh (femur) with its prebuilt tree,
/// the two cartilage layers and per-face data. Everything here is immutable during evaluation;
/// per-call state (cache, per-face results) is owned by the caller.
template <class T, class TreeKind = WideTree<T>>
struct ContactPair {
  using Scalar = T;
  using TreeType = typename TreeTypeFor<TreeKind>::type;
  TriangleMesh<T> casting;
  TriangleMesh<T> target;
  TreeType target_tree;
  Layer<T> casting_layer;
  Layer<T> target_layer;
  /// Per-face thickness in metres (empty: the layer's uniform thickness).
  std::vector<T> casting_thickness;
  std::vector<T> target_thickness;
  /// Per-casting-face region label in [0, region_count) (empty: one region).
  std::vector<std::int32_t> casting_region;
  std::int32_t region_count = 1;
  /// The order in which evaluate casts the faces' rays: a permutation of the casting faces, by
  /// default the Morton order of their centroids, so that consecutive rays are coherent packets
  /// (query/nearest_hit_packet.hpp). Empty (or of another size than the casting mesh, e.g. after
  /// replacing it): face order. Results do not depend on it.
  std::vector<std::uint32_t> casting_order;
  ContactConfig<T> config;
  /// Input plausibility warnings (contact/plausibility.hpp), set by make_contact_pair and copied
  /// into every report.
  std::vector<Warning> warnings;

  [[nodiscard]] T casting_h(std::size_t f) const {
    return casting_thickness.empty() ? casting_layer.thickness : casting_thickness[f];
  }
  [[nodiscard]] T target_h(std::size_t f) const {
    return target_thickness.empty() ? target_layer.thickness : target_thickness[f];
  }
};

/// Throws Error when the configuration or a per-face array is unusable (max < min proximity, NaN,
/// log_limit outside (0, 1), wrong array sizes, non-positive thickness, bad region labels).
template <class T, class BV>
void validate(const ContactPair<T, BV>& pair) {
  require_valid(pair.casting, "casting mesh");
  require_valid(pair.target, "target mesh");
  validate(pair.casting_layer, "casting layer");
  validate(pair.target_layer, "target layer");
  const ContactConfig<T>& c = pair.config;
  if (!(std::isfinite(c.min_proximity) && std::isfinite(c.max_proximity)))
    throw Error("contact window: min_proximity and max_proximity must be finite");
  if (!(c.max_proximity >= c.min_proximity))
    throw Error("contact window: max_proximity (" + std::to_string(double(c.max_proximity)) +
                ") < min_proximity (" + std::to_string(double(c.min_proximity)) + ")");
  if (!(c.log_limit > T(0) && c.log_limit < T(1))) throw Error("log_limit must be in (0, 1)");
  if (!is_finite(c.moment_point)) throw Error("moment_point must be finite");
  auto check_h = [](const std::vector<T>& h, std::size_t n, const std::string& what) {
    if (h.empty()) return;
    if (h.size() != n)
      throw Error(what + " thickness has " + std::to_string(h.size()) + " values for " +
                  std::to_string(n) + " faces");
    for (std::size_t i = 0; i < h.size(); ++i)
      if (!(std::isfinite(h[i]) && h[i] > T(0)))
        throw Error(what + " thickness of face " + std::to_string(i) + " is not a positive length");
  };
  check_h(pair.casting_thickness, pair.casting.face_count(), "casting");
  check_h(pair.target_thickness, pair.target.face_count(), "target");
  if (pair.region_count < 1) throw Error("region_count must be at least 1");
  if (!pair.casting_region.empty()) {
    if (pair.casting_region.size() != pair.casting.face_count())
      throw Error("casting_region size differs from the casting face count");
    for (std::size_t i = 0; i < pair.casting_region.size(); ++i)
      if (pair.casting_region[i] < 0 || pair.casting_region[i] >= pair.region_count)
        throw Error("casting face " + std::to_string(i) + " has region label " +
                    std::to_string(pair.casting_region[i]) + " outside [0, " +
                    std::to_string(pair.region_count) + ")");
  }
  if (pair.target_tree.face_ids.size() != pair.target.face_count())
    throw Error("target tree was not built from the target mesh (face counts differ)");
  if (!pair.casting_order.empty()) {
    const std::size_t n = pair.casting.face_count();
    if (pair.casting_order.size() != n)
      throw Error("casting_order has " + std::to_string(pair.casting_order.size()) +
                  " entries for " + std::to_string(n) + " casting faces");
    std::vector<char> seen(n, 0);
    for (std::uint32_t f : pair.casting_order) {
      if (f >= n || seen[f])
        throw Error("casting_order is not a permutation of the casting faces (face " +
                    std::to_string(f) + ")");
      seen[f] = 1;
    }
  }
}

/// Optional per-face data of a pair; empty vectors mean the layer's uniform thickness and one
/// region.
template <class T>
struct PairFaceData {
  std::vector<T>
      casting_thickness;  // m, one per casting face (e.g. from bone rays: contact/thickness.hpp)
  std::vector<T> target_thickness;  // m, one per target face
  std::vector<std::int32_t>
      casting_region;  // one label in [0, region_count) per casting face (contact/regions.hpp)
  std::int32_t region_count = 1;
};

/// Builds the target tree with `policy` and returns a validated pair with the given per-face
/// thickness and regions (default: uniform thickness, one region). TreeKind: void (WideTree<T>),
/// Obb<T>, Aabb<T> or WideTree<T>; see TreeTypeFor. Throws Error on unusable input (validate).
template <class TreeKind = void, class Policy, class T>
[[nodiscard]] auto make_contact_pair(const ExecutionPolicy<Policy>& policy, TriangleMesh<T> casting,
                                     TriangleMesh<T> target, const Layer<T>& casting_layer,
                                     const Layer<T>& target_layer,
                                     const ContactConfig<T>& config = {},
                                     PairFaceData<T> face_data = {},
                                     const BuildConfig& build_config = {}) {
  using A = std::conditional_t<std::is_void_v<TreeKind>, WideTree<T>, TreeKind>;
  require_valid(casting, "casting mesh");
  require_valid(target, "target mesh");
  ContactPair<T, A> pair;
  pair.target_tree = build_tree_for<A>(policy, target, build_config);
  pair.casting = std::move(casting);
  pair.target = std::move(target);
  pair.casting_layer = casting_layer;
  pair.target_layer = target_layer;
  pair.config = config;
  pair.casting_thickness = std::move(face_data.casting_thickness);
  pair.target_thickness = std::move(face_data.target_thickness);
  pair.casting_region = std::move(face_data.casting_region);
  pair.region_count = face_data.region_count;
  pair.casting_order = morton_order(pair.casting.centroids());
  validate(pair);
  pair.warnings = pair_warnings(pair);
  return pair;
}

}  // namespace raycontact
