#pragma once
/// Path wrapping over wrap surfaces (OpenSim's WrapCylinder and WrapEllipsoid semantics), in the surface's own frame: the shortest path from
/// p to s that stays outside the surface is straight to a tangent point t1, along the surface to
/// a tangent point t2, straight to s.
///
/// - Cylinder (axis z, radius r, finite length): exact. The two tangent planes and the cylinder
///   unroll into one plane, where the path is straight: the run around the axis is
///   sqrt(|p_xy|^2 - r^2) + r dtheta + sqrt(|s_xy|^2 - r^2) and the rise is shared in proportion
///   (a helix on the surface), as OpenSim's WrapCylinder converges to.
/// - Ellipsoid: the path in one plane through p and s: the one through the centre (exact for a
///   sphere), or for an elongated ellipsoid the one through the point of its long axis nearest
///   the segment (as OpenSim's cylinder picks its plane); the true geodesic leaves that plane,
///   which the tests measure against brute force.
///
/// When to wrap follows OpenSim: never if p or s lies inside; unconstrained (quadrant "all"):
/// when the straight segment p-s passes through the surface; constrained to a side (quadrant
/// "x", "-y", ...): when the segment passes through the surface and one end is on that side,
/// when the ends are on opposite sides and the segment's closest approach is on the wrong side,
/// or when neither end is on that side. Of the two ways around, a constrained wrap takes the one
/// whose arc midpoint is on its side, an unconstrained one the shorter.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Dense>

namespace raycontact {

/// A wrap surface of a model: ellipsoid (semi-axes) or cylinder (radius, length along its z), in
/// its body. quadrant: axis 0-2 and sign +-1 the path must stay on (OpenSim "x", "-y", ...),
/// axis -1: all.
struct WrapObject {
  std::string name;
  bool cylinder = false;  // else ellipsoid
  int body = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d dimensions = Eigen::Vector3d::Zero();  // ellipsoid semi-axes
  double radius = 0, length = 0;                         // cylinder
  int quadrant_axis = -1, quadrant_sign = 1;
  bool active = true;
};

struct WrapPath {
  bool wrapped = false;
  Eigen::Vector3d t1 = Eigen::Vector3d::Zero(), t2 = Eigen::Vector3d::Zero();  // surface frame
  double arc = 0;  // length on the surface from t1 to t2
  [[nodiscard]] double length(const Eigen::Vector3d& p, const Eigen::Vector3d& s) const {
    return wrapped ? (t1 - p).norm() + arc + (s - t2).norm() : (s - p).norm();
  }
};

namespace detail {

constexpr double kTwoPi = 6.283185307179586476925;

inline double wrap_angle(double a) {  // into [0, 2 pi)
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

/// Sign of x as OpenSim's DSIGN (0 counts as positive).
inline int side_sign(double x) { return x >= 0 ? 1 : -1; }

/// OpenSim's decision whether to wrap: `through` (segment passes through the surface), `near`
/// (closest approach point of the segment, surface frame).
inline bool should_wrap(const Eigen::Vector3d& p, const Eigen::Vector3d& s, bool through,
                        const Eigen::Vector3d& nearest, int axis, int sign) {
  if (axis < 0) return through;
  const int sp = side_sign(p[axis]), ss = side_sign(s[axis]);
  if (sp == sign || ss == sign) {
    if (through) return true;
    return sp != ss && side_sign(nearest[axis]) != sign;
  }
  return true;
}

/// Point of segment p-s closest to the origin in the metric diag(w)^2 (w = 1/semi-axes), and
/// whether that point is inside the unit ball of the metric.
inline bool segment_through(const Eigen::Vector3d& p, const Eigen::Vector3d& s,
                            const Eigen::Vector3d& w, Eigen::Vector3d& nearest) {
  const Eigen::Vector3d a = p.cwiseProduct(w), d = (s - p).cwiseProduct(w);
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  nearest = p + t * (s - p);
  return (a + t * d).squaredNorm() < 1 && t > 0 && t < 1;
}

/// Length of the ellipse (A cos th, B sin th) from th0 over dth >= 0 (Gauss-Legendre, 8 nodes
/// per eighth of a turn: exact to ~1e-12 relative for the axis ratios of wrap surfaces).
inline double ellipse_arc(double a, double b, double th0, double dth) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                              0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                              0.1012285362903763};
  const int n = std::max(1, int(std::ceil(dth / (kTwoPi / 8))));
  const double h = dth / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double c = th0 + (i + 0.5) * h;
    for (int k = 0; k < 4; ++k)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const double th = c + sgn * x[k] * h / 2;
        sum += w[k] * h / 2 * std::hypot(a * std::sin(th), b * std::cos(th));
      }
  }
  return sum;
}

/// Tangent-arc-tangent around the ellipse X^2/A^2 + Y^2/B^2 = 1 from 2D points p to s (outside),
/// both ways: ccw (dir 0) and cw (dir 1). Returns the parameters th1, dth (signed) of each way.
struct PlanarWays {
  double th1[2], dth[2];
};

inline PlanarWays planar_ways(double a, double b, const Eigen::Vector2d& p,
                              const Eigen::Vector2d& s) {
  const double rp = std::hypot(p.x() / a, p.y() / b), rs = std::hypot(s.x() / a, s.y() / b);
  const double fp = std::atan2(p.y() / b, p.x() / a), fs = std::atan2(s.y() / b, s.x() / a);
  const double ap = std::acos(std::min(1.0, 1 / rp)), as = std::acos(std::min(1.0, 1 / rs));
  PlanarWays w{};
  // Counter-clockwise: enter at fp + ap, leave at fs - as; clockwise: enter at fp - ap, leave at
  // fs + as (tangency is affine-invariant, so the unit circle's rule holds on the ellipse).
  w.th1[0] = fp + ap;
  w.dth[0] = wrap_angle(fs - as - w.th1[0]);
  w.th1[1] = fp - ap;
  w.dth[1] = -wrap_angle(w.th1[1] - (fs + as));
  return w;
}

/// Which way round (0 or 1): the shorter, unless a quadrant constraint holds at exactly one of
/// the two ways' arc midpoints.
inline int pick_way(bool first_shorter, int axis, int sign, const Eigen::Vector3d& mid0,
                    const Eigen::Vector3d& mid1) {
  if (axis >= 0) {
    const bool ok0 = side_sign(mid0[axis]) == sign, ok1 = side_sign(mid1[axis]) == sign;
    if (ok0 != ok1) return ok0 ? 0 : 1;
  }
  return first_shorter ? 0 : 1;
}

}  // namespace detail

/// Wrap of segment p-s over the cylinder of `radius` about z, |z| <= length / 2 (surface frame).
inline WrapPath wrap_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& s, double radius,
                              double length, int quadrant_axis = -1, int quadrant_sign = 1) {
  WrapPath out;
  const Eigen::Vector2d p2 = p.head<2>(), s2 = s.head<2>();
  if (!(p2.norm() > radius) || !(s2.norm() > radius)) return out;  // an end inside: no wrap
  Eigen::Vector3d nearest;
  const bool through =
      detail::segment_through(p, s, Eigen::Vector3d(1 / radius, 1 / radius, 0), nearest);
  if (!detail::should_wrap(p, s, through, nearest, quadrant_axis, quadrant_sign)) return out;
  const detail::PlanarWays w = detail::planar_ways(radius, radius, p2, s2);
  const double lp = std::sqrt(p2.squaredNorm() - radius * radius),
               ls = std::sqrt(s2.squaredNorm() - radius * radius);
  auto mid = [&](int k) {  // arc midpoint of way k (its height does not matter)
    const double th = w.th1[k] + w.dth[k] / 2;
    return Eigen::Vector3d(std::cos(th), std::sin(th), 0);
  };
  const int pick = detail::pick_way(std::abs(w.dth[0]) <= std::abs(w.dth[1]), quadrant_axis,
                                    quadrant_sign, mid(0), mid(1));
  const double th1 = w.th1[pick], dth = w.dth[pick];
  const double run = lp + radius * std::abs(dth) + ls, rise = s.z() - p.z();
  const double z1 = p.z() + rise * lp / run,
               z2 = p.z() + rise * (lp + radius * std::abs(dth)) / run;
  if (std::abs(z1) > length / 2 && std::abs(z2) > length / 2) return out;
  out.wrapped = true;
  out.t1 = Eigen::Vector3d(radius * std::cos(th1), radius * std::sin(th1), z1);
  out.t2 = Eigen::Vector3d(radius * std::cos(th1 + dth), radius * std::sin(th1 + dth), z2);
  out.arc = std::hypot(radius * dth, z2 - z1);
  return out;
}

/// Wrap of segment p-s over the ellipsoid with semi-axes `semi` (surface frame, centred).
inline WrapPath wrap_ellipsoid(const Eigen::Vector3d& p, const Eigen::Vector3d& s,
                               const Eigen::Vector3d& semi, int quadrant_axis = -1,
                               int quadrant_sign = 1) {
  WrapPath out;
  const Eigen::Vector3d w = semi.cwiseInverse();
  if (!(p.cwiseProduct(w).norm() > 1) || !(s.cwiseProduct(w).norm() > 1)) return out;
  Eigen::Vector3d nearest;
  const bool through = detail::segment_through(p, s, w, nearest);
  if (!detail::should_wrap(p, s, through, nearest, quadrant_axis, quadrant_sign)) return out;
  // The plane through p and s and an anchor: the centre, or for an elongated surface (one axis
  // over 1.05 times the others, as the condylar wraps) the point of its long axis nearest the
  // segment, so that the path goes over the surface rather than along it. If p, s and the
  // anchor are collinear, the plane that also holds the surface's shortest axis.
  Eigen::Index longest = 0, shortest = 0;
  const double big = semi.maxCoeff(&longest);
  semi.minCoeff(&shortest);
  Eigen::Vector3d others = semi;
  others[longest] = 0;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  const Eigen::Vector3d d = (s - p).normalized();
  if (big > 1.05 * others.maxCoeff()) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(longest);
    const double de = d.dot(e), denom = 1 - de * de;  // closest points of line p + t d and axis
    if (denom > 1e-12) {
      const double z = (e.dot(p) - de * d.dot(p)) / denom;
      anchor = std::clamp(z, -big, big) * e;
    }
  }
  Eigen::Vector3d v = (anchor - p) - (anchor - p).dot(d) * d;
  if (!(v.norm() > 1e-9 * (1 + p.norm()))) {
    v = Eigen::Vector3d::Unit(shortest) - Eigen::Vector3d::Unit(shortest).dot(d) * d;
    if (!(v.norm() > 1e-9)) v = d.unitOrthogonal();
  }
  v.normalize();
  const Eigen::Vector3d u = d;
  // The section: x = p + a u + b v on the surface, (a, b) on the conic
  // [a b] Q [a b]^T + l . (a, b) + (p D p - 1) = 0, centred at c0 = -Q^-1 l / 2.
  const Eigen::DiagonalMatrix<double, 3> dm(w.cwiseAbs2());
  Eigen::Matrix2d q;
  q << u.dot(dm * u), u.dot(dm * v), v.dot(dm * u), v.dot(dm * v);
  const Eigen::Vector2d l(2 * p.dot(dm * u), 2 * p.dot(dm * v));
  const Eigen::Vector2d c0 = -q.inverse() * l / 2;
  const double kc = p.dot(dm * p) - 1 - c0.dot(q * c0);  // conic: (y-c0)^T Q (y-c0) = -kc
  if (!(kc < 0)) return out;  // the plane misses the surface (cannot happen when p-s cuts it)
  // The conic's axes: the symmetric 2x2 Q / -kc diagonalized by one Jacobi rotation (closed
  // form; Eigen's SelfAdjointEigenSolver costs every including translation unit seconds of
  // template instantiation), eigenvalues ascending as Eigen orders them, a right-handed basis.
  const Eigen::Matrix2d qn = q / -kc;
  const double off = 0.5 * (qn(0, 1) + qn(1, 0));
  const double axis_angle = 0.5 * std::atan2(2 * off, qn(0, 0) - qn(1, 1));
  const double co = std::cos(axis_angle), si = std::sin(axis_angle);
  double lam[2] = {co * co * qn(0, 0) + 2 * si * co * off + si * si * qn(1, 1),
                   si * si * qn(0, 0) - 2 * si * co * off + co * co * qn(1, 1)};
  Eigen::Matrix2d e;
  e << co, -si, si, co;
  if (lam[0] > lam[1]) {
    std::swap(lam[0], lam[1]);
    e.col(0).swap(e.col(1));
  }
  if (e.determinant() < 0) e.col(1) = -e.col(1);  // keep the plane's orientation
  const double a = 1 / std::sqrt(lam[0]), b = 1 / std::sqrt(lam[1]);
  auto to2 = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector2d(e.transpose() * (Eigen::Vector2d((x - p).dot(u), (x - p).dot(v)) - c0));
  };
  auto to3 = [&](double th) {
    const Eigen::Vector2d c = c0 + e * Eigen::Vector2d(a * std::cos(th), b * std::sin(th));
    return Eigen::Vector3d(p + c.x() * u + c.y() * v);
  };
  const Eigen::Vector2d p2 = to2(p), s2 = to2(s);
  const detail::PlanarWays ways = detail::planar_ways(a, b, p2, s2);
  double len[2], arc[2];
  for (int k = 0; k < 2; ++k) {
    const double lo = ways.dth[k] >= 0 ? ways.th1[k] : ways.th1[k] + ways.dth[k];
    arc[k] = detail::ellipse_arc(a, b, lo, std::abs(ways.dth[k]));
    len[k] = (to3(ways.th1[k]) - p).norm() + arc[k] + (s - to3(ways.th1[k] + ways.dth[k])).norm();
  }
  const int pick =
      detail::pick_way(len[0] <= len[1], quadrant_axis, quadrant_sign,
                       to3(ways.th1[0] + ways.dth[0] / 2), to3(ways.th1[1] + ways.dth[1] / 2));
  out.wrapped = true;
  out.t1 = to3(ways.th1[pick]);
  out.t2 = to3(ways.th1[pick] + ways.dth[pick]);
  out.arc = arc[pick];
  return out;
}

/// Wrap of segment p-s (in the surface's frame) over a model's wrap surface.
inline WrapPath wrap(const WrapObject& w, const Eigen::Vector3d& p, const Eigen::Vector3d& s) {
  return w.cylinder ? wrap_cylinder(p, s, w.radius, w.length, w.quadrant_axis, w.quadrant_sign)
                    : wrap_ellipsoid(p, s, w.dimensions, w.quadrant_axis, w.quadrant_sign);
}

}  // namespace raycontact
