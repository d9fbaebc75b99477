#pragma once
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <vector>

#include "../execution/policy.hpp"
#include "../query/nearest_hit.hpp"
#include "../query/nearest_hit_packet.hpp"
#include "../query/nearest_hit_wide.hpp"
#include "accumulator.hpp"
#include "contact_pair.hpp"
#include "detail/face_kernel.hpp"
#include "plausibility.hpp"
#include "pose.hpp"
#include "summary.hpp"

namespace raycontact {

namespace detail {
/// Nearest hits of a block of rays: interleaved traversal on wide trees, one by one otherwise.
/// Nearest hits of a block of rays on a wide tree: packets of 8 on the AVX2 and AVX-512 paths,
/// the interleaved single-ray walk on the baseline (SSE2), where it is the faster one (bench/NOTES.md
/// v0.22). Both return exactly nearest_hit's answers.
template <class T>
void block_hits(const WideTreeView<T>& tree, const Ray<T>* rays, std::size_t n, T t_min, T t_max,
                const RayHit<T>* seeds, RayHit<T>* hits, const QueryOptions& opt,
                QueryStats* stats) {
  nearest_hits_packet<T, packet_width>(tree, rays, n, t_min, t_max, seeds, hits, opt, stats);
}
template <class BV>
void block_hits(const TreeView<BV>& tree, const Ray<typename BV::Scalar>* rays, std::size_t n,
                typename BV::Scalar t_min, typename BV::Scalar t_max,
                const RayHit<typename BV::Scalar>* seeds, RayHit<typename BV::Scalar>* hits,
                const QueryOptions& opt, QueryStats* stats) {
  for (std::size_t i = 0; i < n; ++i)
    hits[i] = nearest_hit(tree, rays[i], t_min, t_max, opt, seeds[i], stats);
}
}  // namespace detail

/// Evaluates the contact pair at `pose`. Per-face results go to `fields` (resized); `cache`
/// (nullable) seeds each face's search with its previous hit and is updated. Results are the same
/// with and without the cache and for every policy: faces are independent and the totals are
/// summed afterwards in face order, in SumScalar precision, on the calling thread.
template <class SumScalar = double, class Policy, class T, class TreeKind>
ContactReport<T> evaluate(const ExecutionPolicy<Policy>& policy,
                          const ContactPair<T, TreeKind>& pair, const Pose<T>& pose,
                          ContactFields<T>& fields, ContactCache* cache = nullptr,
                          QueryStats* stats = nullptr) {
  check_pose(pose, "evaluate");
  const PoseRows<T> rows = pose_rows(pose);
  const std::size_t n = pair.casting.face_count();
  fields.depth.resize(n);
  fields.pressure.resize(n);
  fields.thickness.resize(n);
  fields.target_face.resize(n);
  if (cache && cache->previous_face.size() != n) cache->previous_face.assign(n, -1);
  const detail::FaceKernelParams<T> k = detail::face_kernel_params(pair);
  const auto tree = pair.target_tree.view();
  enum : char { beyond = 1, extrapolated = 2, seeded = 4, degenerate = 8, facing_away = 16 };
  // The casting order (validate checks it is a permutation); one left stale by replacing the
  // casting mesh afterwards (another size) is ignored: the order changes speed, never results.
  const bool use_order = pair.casting_order.size() == n;
  std::vector<char> flags(n);
  std::mutex stats_mutex;
  for_each_range(policy.derived(), n, [&](std::size_t begin, std::size_t end) {
    QueryStats local;
    constexpr std::size_t block = 64;
    Ray<T> rays[block];
    RayHit<T> seeds[block], hits[block];
    std::uint32_t faces[block];
    const QueryOptions opt{k.facing_only};
    for (std::size_t b0 = begin; b0 < end; b0 += block) {
      std::size_t m = 0;
      for (std::size_t j = b0; j < std::min(end, b0 + block); ++j) {
        const std::size_t f = use_order ? pair.casting_order[j] : j;
        if (!(pair.casting.areas()[f] > T(0))) {  // degenerate: no normal, no ray
          fields.depth[f] = fields.pressure[f] = fields.thickness[f] = T(0);
          fields.target_face[f] = -1;
          flags[f] = degenerate;
          if (cache) cache->previous_face[f] = -1;
          continue;
        }
        rays[m] =
            Ray<T>{rows.point(pair.casting.centroids()[f]), rows.vector(pair.casting.normals()[f])};
        const std::int32_t cached = cache ? cache->previous_face[f] : -1;
        seeds[m] = cached >= 0 ? intersect_face(tree, rays[m], k.t_min, k.t_max, cached, opt)
                               : RayHit<T>::none();
        faces[m++] = std::uint32_t(f);
      }
      detail::block_hits(tree, rays, m, k.t_min, k.t_max, seeds, hits, opt,
                         stats ? &local : nullptr);
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint32_t f = faces[i];
        const detail::FaceContact<T> r = detail::face_contact(hits[i], k, f, seeds[i].valid());
        fields.depth[f] = r.depth;
        fields.pressure[f] = r.pressure;
        fields.thickness[f] = r.thickness;
        fields.target_face[f] = r.target_face;
        // Plausibility only (normals_flipped): the ray's direction is the placed casting normal.
        const bool away = r.target_face >= 0 &&
                          dot(rays[i].dir, pair.target.normals()[std::size_t(r.target_face)]) > T(0);
        flags[f] = char((r.beyond_thickness ? beyond : 0) | (r.extrapolated ? extrapolated : 0) |
                        (r.seeded ? seeded : 0) | (away ? facing_away : 0));
        if (cache) cache->previous_face[f] = r.target_face;
      }
    }
    if (stats) {
      std::lock_guard<std::mutex> lock(stats_mutex);
      stats->boxes_tested += local.boxes_tested;
      stats->boxes_hit += local.boxes_hit;
      stats->triangles_tested += local.triangles_tested;
      stats->triangles_exact += local.triangles_exact;
    }
  });

  // Sequential reduction in face order: identical totals for every policy.
  using Acc = ContactAccumulator<SumScalar>;
  const std::int32_t nreg = pair.region_count;
  std::vector<Acc> acc(std::size_t(nreg) + 1);  // regions, then the total
  Acc& total = acc[std::size_t(nreg)];
  const Vec3<SumScalar> mp = cast<SumScalar>(pair.config.moment_point);
  std::size_t faces_away = 0;
  for (std::size_t f = 0; f < n; ++f) {
    if (flags[f] & degenerate) {
      total.add_degenerate();
      continue;
    }
    total.add_face(fields.target_face[f] >= 0, (flags[f] & seeded) != 0);
    faces_away += (flags[f] & facing_away) != 0;
    const T p = fields.pressure[f];
    if (!(p > T(0))) continue;
    const Vec3<SumScalar> c = cast<SumScalar>(rows.point(pair.casting.centroids()[f]));
    const Vec3<SumScalar> nn = cast<SumScalar>(rows.vector(pair.casting.normals()[f]));
    const SumScalar a = SumScalar(pair.casting.areas()[f]);
    const std::int32_t label = pair.casting_region.empty() ? 0 : pair.casting_region[f];
    for (Acc* s : {&acc[std::size_t(label)], &total})
      s->add_contact(a, SumScalar(p), SumScalar(fields.depth[f]), c, nn, mp,
                     (flags[f] & beyond) != 0, (flags[f] & extrapolated) != 0);
  }
  ContactReport<T> report;
  report.total = total.template summary<T>();
  total.report_counters(report);
  for (std::int32_t i = 0; i < nreg; ++i)
    report.regions.push_back(acc[std::size_t(i)].template summary<T>());
  report.faces_facing_away = faces_away;
  finish_report_warnings(pair.warnings, report);
  return report;
}

/// Sequential evaluation (no policy given).
template <class SumScalar = double, class T, class TreeKind>
ContactReport<T> evaluate(const ContactPair<T, TreeKind>& pair, const Pose<T>& pose,
                          ContactFields<T>& fields, ContactCache* cache = nullptr,
                          QueryStats* stats = nullptr) {
  return evaluate<SumScalar>(seq, pair, pose, fields, cache, stats);
}

}  // namespace raycontact
