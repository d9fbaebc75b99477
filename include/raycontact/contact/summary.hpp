#pragma once
#include <cstdint>
#include <vector>

#include "../core/warning.hpp"

#include "../geometry/vec3.hpp"

namespace raycontact {

/// Totals of one evaluation (or one region of it). Frame: the target mesh's frame. Units: m, m^2,
/// Pa, N, N m. Force and moment act ON THE CASTING body (pushing it out of the target); the
/// target feels the opposite. With no contact everything is zero (never NaN).
template <class T>
struct ContactSummary {
  std::size_t contacting_faces = 0;              // faces with pressure > 0
  T contact_area = T(0);                         // sum of their areas
  Vec3<T> force{T(0), T(0), T(0)};               // sum of -p A n_c
  Vec3<T> moment{T(0), T(0), T(0)};              // sum of (c - moment_point) x force_face
  Vec3<T> center_of_pressure{T(0), T(0), T(0)};  // sum(p A c) / sum(p A)
  T mean_pressure_area_weighted = T(0);          // sum(p A) / sum(A) = |sum p A| / area
  T mean_pressure_per_face = T(0);               // arithmetic mean of p over contacting faces
  T max_pressure = T(0);
  T max_depth = T(0);  // deepest overlap d among the contacting faces (m)
  std::size_t faces_beyond_thickness = 0;  // d >= h (total h for the lumped/two-layer pair)
  std::size_t faces_extrapolated = 0;  // log law continued along its tangent (see pressure_law.hpp)
};

/// Whole-pair summary plus one per region, and counters of the evaluation itself.
template <class T>
struct ContactReport {
  ContactSummary<T> total;
  std::vector<ContactSummary<T>> regions;
  std::size_t faces_with_hit = 0;            // a target face in the window (overlap or gap)
  std::size_t degenerate_faces_skipped = 0;  // zero-area casting faces: no ray is cast
  std::size_t cache_seeds = 0;  // faces whose cached face was still hit (search seeded)
  /// Faces with a hit whose normal points the same way as the hit target face's (CPU back ends;
  /// 0 from the GPU): most of them means a flipped mesh.
  std::size_t faces_facing_away = 0;
  /// The pair's input warnings and this evaluation's (contact/plausibility.hpp): never changes a
  /// number, says when one is probably wrong.
  std::vector<Warning> warnings;
};

/// Per-casting-face results of the latest evaluation (sized by evaluate).
template <class T>
struct ContactFields {
  std::vector<T> depth;                   // d (m), 0 where nothing was hit
  std::vector<T> pressure;                // Pa
  std::vector<T> thickness;               // h used (m), 0 where nothing was hit
  std::vector<std::int32_t> target_face;  // hit face, -1 for none
};

/// Temporal-coherence cache of one contact pair: each casting face's hit at the previous
/// evaluation. Owned by the caller (one per trajectory/thread); it changes speed, never results.
struct ContactCache {
  std::vector<std::int32_t> previous_face;
  void clear() { previous_face.clear(); }
};

}  // namespace raycontact
