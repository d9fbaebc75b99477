#pragma once
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <vector>

#include <Eigen/Geometry>

#include "../core/error.hpp"
#include "../execution/policy.hpp"
#include "../query/nearest_hit.hpp"
#include "../query/nearest_hit_wide.hpp"
#include "contact_pair.hpp"
#include "layer.hpp"
#include "pressure_law.hpp"
#include "summary.hpp"

namespace raycontact {

/// Everything the per-face kernel needs, as plain data (device-safe).
template <class T>
struct FaceKernelParams {
  PressureLaw law;
  LayerModel layers;
  T t_min, t_max;  // ray window: [-max_proximity, -min_proximity]
  T log_limit;
  bool facing_only;
  T k_casting, k_target, k_lumped;  // aggregate moduli, Pa
  const T* casting_h;               // per casting face, or nullptr: casting_h_uniform
  T casting_h_uniform;
  const T* target_h;                // per target face, or nullptr: target_h_uniform
  T target_h_uniform;
};

/// Result of one casting face.
template <class T>
struct FaceContact {
  T depth;
  T pressure;
  T thickness;
  std::int32_t target_face;
  bool beyond_thickness, extrapolated, seeded;
};

template <class T, class Accel>
FaceKernelParams<T> face_kernel_params(const ContactPair<T, Accel>& pair) {
  const ContactConfig<T>& c = pair.config;
  const T ec = pair.casting_layer.youngs_modulus, et = pair.target_layer.youngs_modulus;
  const T nc = pair.casting_layer.poissons_ratio, nt = pair.target_layer.poissons_ratio;
  return {c.law,
          c.layers,
          -c.max_proximity,
          -c.min_proximity,
          c.log_limit,
          c.facing_only,
          aggregate_modulus(ec, nc),
          aggregate_modulus(et, nt),
          aggregate_modulus(T(0.5) * (ec + et), T(0.5) * (nc + nt)),
          pair.casting_thickness.empty() ? nullptr : pair.casting_thickness.data(),
          pair.casting_layer.thickness,
          pair.target_thickness.empty() ? nullptr : pair.target_thickness.data(),
          pair.target_layer.thickness};
}

/// Thicknesses of casting face `casting_face` and target face `target_face` (per face or uniform).
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE void face_thicknesses(const FaceKernelParams<T>& k, std::uint32_t casting_face,
                                                      std::int32_t target_face, T& hc, T& ht) {
  hc = k.casting_h ? k.casting_h[casting_face] : k.casting_h_uniform;
  ht = k.target_h ? k.target_h[target_face] : k.target_h_uniform;
}

/// dp/dd of the pair's law at depth d for a casting face and its hit target face (lumped or two
/// layers, as face_contact).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T face_pressure_slope(const FaceKernelParams<T>& k, T d, std::uint32_t casting_face,
                                                                    std::int32_t target_face) {
  T hc, ht;
  face_thicknesses(k, casting_face, target_face, hc, ht);
  return k.layers == LayerModel::lumped ? single_layer_slope(k.law, d, hc + ht, k.k_lumped, k.log_limit)
                                        : two_layer_slope(k.law, d, hc, k.k_casting, ht, k.k_target, k.log_limit);
}

/// Depth, thickness and pressure of casting face `casting_face` given its nearest hit (Eq. 2 with
/// the sign convention of contact/depth.hpp: d = -t along the outward casting normal). Plain
/// data in and out: the per-face kernel a device back end shares.
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE FaceContact<T> face_contact(const RayHit<T>& hit, const FaceKernelParams<T>& k,
                                                                         std::uint32_t casting_face, bool seeded) {
  FaceContact<T> r{T(0), T(0), T(0), -1, false, false, seeded};
  if (!hit.valid()) return r;
  r.target_face = hit.face;
  r.depth = -hit.t;
  T hc, ht;
  face_thicknesses(k, casting_face, hit.face, hc, ht);
  r.thickness = hc + ht;
  const PressureResult<T> p = k.layers == LayerModel::lumped
                                  ? single_layer_pressure(k.law, r.depth, hc + ht, k.k_lumped, k.log_limit)
                                  : two_layer_pressure(k.law, r.depth, hc, k.k_casting, ht, k.k_target, k.log_limit);
  r.pressure = p.pressure;
  r.beyond_thickness = p.beyond_thickness;
  r.extrapolated = p.extrapolated;
  return r;
}

namespace detail {
/// Nearest hits of a block of rays: interleaved traversal on wide trees, one by one otherwise.
template <class T>
void block_hits(const WideTreeView<T>& tree, const Ray<T>* rays, std::size_t n, T t_min, T t_max, const RayHit<T>* seeds,
                RayHit<T>* hits, const QueryOptions& opt, QueryStats* stats) {
  nearest_hits<T, 4>(tree, rays, n, t_min, t_max, seeds, hits, opt, stats);
}
template <class BV>
void block_hits(const TreeView<BV>& tree, const Ray<typename BV::Scalar>* rays, std::size_t n, typename BV::Scalar t_min,
                typename BV::Scalar t_max, const RayHit<typename BV::Scalar>* seeds, RayHit<typename BV::Scalar>* hits,
                const QueryOptions& opt, QueryStats* stats) {
  for (std::size_t i = 0; i < n; ++i) hits[i] = nearest_hit(tree, rays[i], t_min, t_max, opt, seeds[i], stats);
}
}  // namespace detail

/// Rigid pose of the casting mesh in the target frame: x_target = pose * x_casting.
template <class T>
using Pose = Eigen::Transform<T, 3, Eigen::Isometry>;

/// Evaluates the contact pair at `pose`. Per-face results go to `fields` (resized); `cache`
/// (nullable) seeds each face's search with its previous hit and is updated. Results are the same
/// with and without the cache and for every policy: faces are independent and the totals are
/// summed afterwards in face order in Acc precision on the calling thread.
template <class Acc = double, class Policy, class T, class Accel>
ContactReport<T> evaluate(const ExecutionPolicy<Policy>& policy, const ContactPair<T, Accel>& pair, const Pose<T>& pose,
                          ContactFields<T>& fields, ContactCache* cache = nullptr, QueryStats* stats = nullptr) {
  const Eigen::Matrix<T, 4, 4> pose_matrix = pose.matrix();
  if (!pose_matrix.allFinite()) throw Error("evaluate: the pose has NaN or Inf entries");
  const Eigen::Matrix<T, 3, 3> R = pose.linear();
  if (!((R.transpose() * R - Eigen::Matrix<T, 3, 3>::Identity()).cwiseAbs().maxCoeff() < T(1e-3)))
    throw Error("evaluate: the pose's rotation part is not orthonormal");
  const std::size_t n = pair.casting.face_count();
  fields.depth.resize(n);
  fields.pressure.resize(n);
  fields.thickness.resize(n);
  fields.target_face.resize(n);
  if (cache && cache->previous_face.size() != n) cache->previous_face.assign(n, -1);
  const FaceKernelParams<T> k = face_kernel_params(pair);
  const auto tree = pair.target_tree.view();
  const Eigen::Matrix<T, 3, 1> tr = pose.translation();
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
      for (std::size_t f = b0; f < std::min(end, b0 + block); ++f) {
        if (!(pair.casting.areas()[f] > T(0))) {  // degenerate: no normal, no ray
          fields.depth[f] = fields.pressure[f] = fields.thickness[f] = T(0);
          fields.target_face[f] = -1;
          flags[f] = 8;
          if (cache) cache->previous_face[f] = -1;
          continue;
        }
        const Vec3<T>& c0 = pair.casting.centroids()[f];
        const Vec3<T>& n0 = pair.casting.normals()[f];
        const Eigen::Matrix<T, 3, 1> c = R * Eigen::Matrix<T, 3, 1>(c0.x, c0.y, c0.z) + tr;
        const Eigen::Matrix<T, 3, 1> nn = R * Eigen::Matrix<T, 3, 1>(n0.x, n0.y, n0.z);
        rays[m] = Ray<T>{{c.x(), c.y(), c.z()}, {nn.x(), nn.y(), nn.z()}};
        const std::int32_t cached = cache ? cache->previous_face[f] : -1;
        seeds[m] = cached >= 0 ? intersect_face(tree, rays[m], k.t_min, k.t_max, cached, opt) : RayHit<T>::none();
        faces[m++] = std::uint32_t(f);
      }
      detail::block_hits(tree, rays, m, k.t_min, k.t_max, seeds, hits, opt, stats ? &local : nullptr);
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint32_t f = faces[i];
        const FaceContact<T> r = face_contact(hits[i], k, f, seeds[i].valid());
        fields.depth[f] = r.depth;
        fields.pressure[f] = r.pressure;
        fields.thickness[f] = r.thickness;
        fields.target_face[f] = r.target_face;
        flags[f] = char((r.beyond_thickness ? 1 : 0) | (r.extrapolated ? 2 : 0) | (r.seeded ? 4 : 0));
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
  struct Acc3 {
    Acc x = 0, y = 0, z = 0;
  };
  struct Sums {
    std::size_t faces = 0, beyond = 0, extrap = 0;
    Acc area = 0, pa = 0, p = 0, pmax = 0;
    Acc3 force, moment, pac;
  };
  const std::int32_t nreg = pair.region_count;
  std::vector<Sums> reg(std::size_t(nreg) + 1);  // last = total
  ContactReport<T> report;
  const Vec3<T> mp = pair.config.moment_point;
  for (std::size_t f = 0; f < n; ++f) {
    if (flags[f] & 8) {
      ++report.degenerate_faces_skipped;
      continue;
    }
    if (fields.target_face[f] >= 0) ++report.faces_with_hit;
    if (flags[f] & 4) ++report.cache_seeds;
    const T p = fields.pressure[f];
    if (!(p > T(0))) continue;
    const Vec3<T>& c0 = pair.casting.centroids()[f];
    const Vec3<T>& n0 = pair.casting.normals()[f];
    const Eigen::Matrix<Acc, 3, 1> c =
        (R * Eigen::Matrix<T, 3, 1>(c0.x, c0.y, c0.z) + tr).template cast<Acc>();
    const Eigen::Matrix<Acc, 3, 1> nn = (R * Eigen::Matrix<T, 3, 1>(n0.x, n0.y, n0.z)).template cast<Acc>();
    const Acc a = Acc(pair.casting.areas()[f]);
    const Eigen::Matrix<Acc, 3, 1> force = -Acc(p) * a * nn;
    const Eigen::Matrix<Acc, 3, 1> r = c - Eigen::Matrix<Acc, 3, 1>(Acc(mp.x), Acc(mp.y), Acc(mp.z));
    const Eigen::Matrix<Acc, 3, 1> moment = r.cross(force);
    const std::int32_t label = pair.casting_region.empty() ? 0 : pair.casting_region[f];
    for (Sums* s : {&reg[std::size_t(label)], &reg[std::size_t(nreg)]}) {
      ++s->faces;
      s->beyond += (flags[f] & 1) ? 1 : 0;
      s->extrap += (flags[f] & 2) ? 1 : 0;
      s->area += a;
      s->pa += Acc(p) * a;
      s->p += Acc(p);
      s->pmax = std::max(s->pmax, Acc(p));
      s->force.x += force.x(), s->force.y += force.y(), s->force.z += force.z();
      s->moment.x += moment.x(), s->moment.y += moment.y(), s->moment.z += moment.z();
      s->pac.x += Acc(p) * a * c.x(), s->pac.y += Acc(p) * a * c.y(), s->pac.z += Acc(p) * a * c.z();
    }
  }
  auto finish = [](const Sums& s) {
    ContactSummary<T> out;
    out.contacting_faces = s.faces;
    out.contact_area = T(s.area);
    out.force = {T(s.force.x), T(s.force.y), T(s.force.z)};
    out.moment = {T(s.moment.x), T(s.moment.y), T(s.moment.z)};
    if (s.pa > 0) out.center_of_pressure = {T(s.pac.x / s.pa), T(s.pac.y / s.pa), T(s.pac.z / s.pa)};
    if (s.area > 0) out.mean_pressure_area_weighted = T(s.pa / s.area);
    if (s.faces > 0) out.mean_pressure_per_face = T(s.p / Acc(s.faces));
    out.max_pressure = T(s.pmax);
    out.faces_beyond_thickness = s.beyond;
    out.faces_extrapolated = s.extrap;
    return out;
  };
  report.total = finish(reg[std::size_t(nreg)]);
  for (std::int32_t i = 0; i < nreg; ++i) report.regions.push_back(finish(reg[std::size_t(i)]));
  return report;
}

/// Sequential evaluation (no policy given).
template <class Acc = double, class T, class Accel>
ContactReport<T> evaluate(const ContactPair<T, Accel>& pair, const Pose<T>& pose, ContactFields<T>& fields,
                          ContactCache* cache = nullptr, QueryStats* stats = nullptr) {
  return evaluate<Acc>(seq, pair, pose, fields, cache, stats);
}

}  // namespace raycontact
