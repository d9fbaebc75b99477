#pragma once
#include <cstdint>

#include "../core/config.hpp"
#include "../geometry/vec3.hpp"
#include "summary.hpp"

namespace raycontact {

/// Running sums of one evaluation (or one region of it): the one definition of what a face adds
/// to a ContactSummary and ContactReport, shared by the CPU reduction (contact/evaluate.hpp) and
/// the CUDA back end (summed per thread, reduced with cub::BlockReduce through merge()). Sums in
/// Acc (double by default), counts exact. To add a summary field: a member here, its line in
/// add_contact (or add_face) and merge, and its line in summary(); both back ends then have it.
template <class Acc>
struct ContactAccumulator {
  std::uint64_t contacting_faces = 0, beyond_thickness = 0, extrapolated = 0;
  std::uint64_t faces_with_hit = 0, cache_seeds = 0, degenerate = 0;  // report counters
  Acc area = Acc(0), pa = Acc(0), p = Acc(0), pmax = Acc(0), dmax = Acc(0);
  Vec3<Acc> force{Acc(0), Acc(0), Acc(0)}, moment{Acc(0), Acc(0), Acc(0)},
      pac{Acc(0), Acc(0), Acc(0)};

  /// Counters of every casting face that cast a ray (whether or not it is in contact).
  RAYCONTACT_HD RAYCONTACT_INLINE void add_face(bool hit, bool seeded) {
    faces_with_hit += hit ? 1u : 0u;
    cache_seeds += seeded ? 1u : 0u;
  }
  /// A zero-area casting face: no ray was cast.
  RAYCONTACT_HD RAYCONTACT_INLINE void add_degenerate() { ++degenerate; }
  /// A face in contact: pressure p > 0 (Pa) at overlap depth d (m) on area a (m^2) at centroid c
  /// with unit normal n (target frame); its force -p a n acts on the casting body, its moment is
  /// about mp.
  RAYCONTACT_HD RAYCONTACT_INLINE void add_contact(Acc a, Acc pr, Acc d, const Vec3<Acc>& c,
                                                   const Vec3<Acc>& n, const Vec3<Acc>& mp,
                                                   bool beyond, bool extrap) {
    const Acc pa_f = pr * a;
    const Vec3<Acc> f{-pr * a * n.x, -pr * a * n.y, -pr * a * n.z};
    const Vec3<Acc> r{c.x - mp.x, c.y - mp.y, c.z - mp.z};
    ++contacting_faces;
    beyond_thickness += beyond ? 1u : 0u;
    extrapolated += extrap ? 1u : 0u;
    area += a;
    pa += pa_f;
    p += pr;
    pmax = pmax > pr ? pmax : pr;
    dmax = dmax > d ? dmax : d;
    force.x += f.x, force.y += f.y, force.z += f.z;
    moment.x += r.y * f.z - r.z * f.y, moment.y += r.z * f.x - r.x * f.z,
        moment.z += r.x * f.y - r.y * f.x;
    pac.x += pa_f * c.x, pac.y += pa_f * c.y, pac.z += pa_f * c.z;
  }
  /// Adds another accumulator's sums (associative up to rounding; callers fix the order).
  RAYCONTACT_HD RAYCONTACT_INLINE void merge(const ContactAccumulator& o) {
    contacting_faces += o.contacting_faces, beyond_thickness += o.beyond_thickness,
        extrapolated += o.extrapolated;
    faces_with_hit += o.faces_with_hit, cache_seeds += o.cache_seeds, degenerate += o.degenerate;
    area += o.area, pa += o.pa, p += o.p;
    pmax = pmax > o.pmax ? pmax : o.pmax;
    dmax = dmax > o.dmax ? dmax : o.dmax;
    force.x += o.force.x, force.y += o.force.y, force.z += o.force.z;
    moment.x += o.moment.x, moment.y += o.moment.y, moment.z += o.moment.z;
    pac.x += o.pac.x, pac.y += o.pac.y, pac.z += o.pac.z;
  }
  /// The summary these sums describe (zeros, never NaN, without contact).
  template <class T>
  [[nodiscard]] ContactSummary<T> summary() const {
    ContactSummary<T> out;
    out.contacting_faces = std::size_t(contacting_faces);
    out.contact_area = T(area);
    out.force = {T(force.x), T(force.y), T(force.z)};
    out.moment = {T(moment.x), T(moment.y), T(moment.z)};
    if (pa > Acc(0)) out.center_of_pressure = {T(pac.x / pa), T(pac.y / pa), T(pac.z / pa)};
    if (area > Acc(0)) out.mean_pressure_area_weighted = T(pa / area);
    if (contacting_faces > 0) out.mean_pressure_per_face = T(p / Acc(contacting_faces));
    out.max_pressure = T(pmax);
    out.max_depth = T(dmax);
    out.faces_beyond_thickness = std::size_t(beyond_thickness);
    out.faces_extrapolated = std::size_t(extrapolated);
    return out;
  }
  /// The whole evaluation's counters into `report` (from the total's accumulator).
  template <class T>
  void report_counters(ContactReport<T>& report) const {
    report.faces_with_hit = std::size_t(faces_with_hit);
    report.cache_seeds = std::size_t(cache_seeds);
    report.degenerate_faces_skipped = std::size_t(degenerate);
  }
};

}  // namespace raycontact
