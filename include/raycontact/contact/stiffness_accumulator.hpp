#pragma once
#include <cstdint>

#include "../core/config.hpp"
#include "../core/scalar_traits.hpp"
#include "../geometry/vec3.hpp"

namespace raycontact {

/// Running sums of the 6x6 contact stiffness (contact/stiffness.hpp): the one definition of what
/// a contacting face adds, shared by contact_stiffness on the CPU (faces in order) and the CUDA
/// back end (summed per thread, reduced with cub::BlockReduce through merge(), in a fixed order),
/// like ContactAccumulator for the summary. S is the sum type (double). Row-major: rows (force,
/// moment), columns a twist (v, w) of the casting body, all in the target frame.
template <class S>
struct StiffnessAccumulator {
  S m[36] = {};
  std::uint64_t faces = 0;    // contacting faces that contributed
  std::uint64_t grazing = 0;  // left out: |n . mt| < ScalarTraits<S>::grazing_cosine

  /// A face in contact (pressure p > 0 in Pa, its slope dp/dd in Pa/m, area a in m^2, overlap
  /// depth d in m) with unit normal n and centroid c (target frame), hit on a target triangle of
  /// unit normal mt; moments about mp. The hit is held on the target plane through it (the exact
  /// derivative wherever no hit crosses a target edge): dd = g_v . v + g_w . w; the force -p a n
  /// changes with the law's slope and turns with the normal; M = r x F.
  RAYCONTACT_HD RAYCONTACT_INLINE void add_contact(const Vec3<S>& n, const Vec3<S>& c,
                                                   const Vec3<S>& mt, const Vec3<S>& mp, S p,
                                                   S slope, S a, S d) {
    const S nm = dot(n, mt);
    // NaN compares false: a NaN normal counts as grazing, never enters the sums.
    if (!((nm < S(0) ? -nm : nm) >= ScalarTraits<S>::grazing_cosine)) {
      ++grazing;
      return;
    }
    const Vec3<S> r = c - mp;
    const S t = -d;  // the hit's ray parameter
    const Vec3<S> gv{mt.x / nm, mt.y / nm, mt.z / nm};
    const Vec3<S> cr = cross(r, mt), cn = cross(n, mt);
    const Vec3<S> gw{(cr.x + t * cn.x) / nm, (cr.y + t * cn.y) / nm, (cr.z + t * cn.z) / nm};
    const S fa = -p * a;
    const Vec3<S> F{fa * n.x, fa * n.y, fa * n.z};
    const S ks = -a * slope, kp = a * p;
    S dFv[3][3], dFw[3][3], SF[3][3], Sr[3][3], Sn[3][3];
    skew(F, SF);
    skew(r, Sr);
    skew(n, Sn);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        // dF = -A p' n (g . twist) - A p (w x n)
        dFv[i][k] = (ks * n[i]) * gv[k];
        dFw[i][k] = (ks * n[i]) * gw[k] + kp * Sn[i][k];
      }
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        // dM = (v + w x r) x F + r x dF
        const S mv = -SF[i][k] + product(Sr, dFv, i, k);
        const S mw = product(SF, Sr, i, k) + product(Sr, dFw, i, k);
        m[i * 6 + k] += dFv[i][k];
        m[i * 6 + 3 + k] += dFw[i][k];
        m[(3 + i) * 6 + k] += mv;
        m[(3 + i) * 6 + 3 + k] += mw;
      }
    ++faces;
  }
  /// Adds another accumulator's sums (callers fix the order).
  RAYCONTACT_HD RAYCONTACT_INLINE void merge(const StiffnessAccumulator& o) {
    for (int i = 0; i < 36; ++i) m[i] += o.m[i];
    faces += o.faces, grazing += o.grazing;
  }
  /// Entry (row, column) of the 6x6 matrix.
  [[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE S operator()(int row, int col) const {
    return m[row * 6 + col];
  }

 private:
  RAYCONTACT_HD RAYCONTACT_INLINE static void skew(const Vec3<S>& x, S s[3][3]) {
    s[0][0] = S(0), s[0][1] = -x.z, s[0][2] = x.y;
    s[1][0] = x.z, s[1][1] = S(0), s[1][2] = -x.x;
    s[2][0] = -x.y, s[2][1] = x.x, s[2][2] = S(0);
  }
  /// (A B)[i][k], summed over l in order.
  RAYCONTACT_HD RAYCONTACT_INLINE static S product(const S A[3][3], const S B[3][3], int i, int k) {
    return A[i][0] * B[0][k] + A[i][1] * B[1][k] + A[i][2] * B[2][k];
  }
};

}  // namespace raycontact
