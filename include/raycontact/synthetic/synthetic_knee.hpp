#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "../core/constants.hpp"
#include "../core/error.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "row_mesher.hpp"

namespace raycontact {

/// Dimensions of the built-in synthetic right knee, in millimetres and degrees. Frames follow the
/// Lenhart 2015 OpenSim model (data/lenhart2015): x anterior, y superior, z lateral
/// (right knee); the femur frame's z axis is the flexion axis; the tibia frame equals the femur
/// frame at zero knee coordinates; the patella frame sits at `patella_origin` in the femur frame.
/// Sources of the numbers (see README "Synthetic knee"):
/// - posterior femoral condyles are near-circular about the flexion (cylindrical) axis, radius
///   about 20-22 mm (Kurosawa et al. 1985; Freeman & Pinskerova 2005);
/// - articular cartilage 2-3 mm thick, thickest in the loaded centres (Shepherd & Seedhom 1999);
/// - extents, areas and positions chosen to match the Lenhart 2015 meshes (femoral cartilage
///   6,990 mm^2, tibial 2,024 mm^2, patellar 1,418 mm^2; tibial plateaus 40 x 66 mm overall).
struct SyntheticKneeParams {
  // Femoral condyles: tori about the flexion axis (sagittal radius R, coronal radius r) centred
  // at z, covering sagittal angles [theta0, theta1] from the distal direction toward posterior.
  struct Condyle {
    double z, R, r, width, theta0, theta1;
  };
  Condyle medial_condyle{-21.0, 22.0, 20.0, 26.0, -40.0, 120.0};
  Condyle lateral_condyle{21.0, 21.0, 19.0, 24.0, -35.0, 115.0};
  // Trochlea: surface of revolution about an axis parallel to z through (x, y), radius
  // R0 + (z - z_groove)^2 / (2 rho) (a groove), over angles [psi0, psi1] from +x toward +y.
  double trochlea_x = 12.0, trochlea_y = 8.0, trochlea_R0 = 27.0, trochlea_rho = 30.0,
         trochlea_z = 1.0;
  double trochlea_half_width = 21.0, trochlea_psi0 = -55.0, trochlea_psi1 = 45.0;
  // Tibial plateaus: height fields y = y0 + k_ap dx^2 / 2 + k_ml dz^2 / 2 over ellipses with
  // their AP tips cut (positive curvature: concave, dished; negative: convex).
  struct Plateau {
    double x, z, y0, half_ap, half_ml, k_ap, k_ml;
  };
  Plateau medial_plateau{0.0, -21.0, -22.0, 22.0, 15.0, 1.0 / 80.0, 1.0 / 30.0};
  Plateau lateral_plateau{0.0, 21.0, -21.0, 19.0, 14.0, -1.0 / 150.0, 1.0 / 40.0};
  // Patella (its own frame): posterior surface x = apex + y^2/(2 R_si) + (z - z_ridge)^2/(2 R_ml)
  // over an ellipse, facing -x (toward the trochlea).
  double patella_apex = -10.0, patella_R_si = 60.0, patella_R_ml = 22.0, patella_z_ridge = 0.0;
  double patella_half_si = 16.0, patella_half_ml = 20.0;
  Vec3<double> patella_origin{49.0, 8.0, 1.0};  // in the femur frame at the model pose
  // Cartilage thickness: thin at the rim, thick in the centre of each patch.
  double thickness_rim = 2.0, thickness_centre = 3.0;
  // The bone patch extends this far beyond the cartilage outline (so edge rays find bone).
  double bone_margin = 1.5;
};

/// The synthetic knee at one density: three cartilage meshes over three bone meshes, in metres,
/// each in its bone's frame, cartilage normals pointing away from the bone.
template <class T>
struct SyntheticKnee {
  TriangleMesh<T> femur_cartilage, femur_bone;
  TriangleMesh<T> tibia_cartilage, tibia_bone;
  TriangleMesh<T> patella_cartilage, patella_bone;
  /// The generating thickness field at each cartilage face (m): what a bone ray should measure.
  std::vector<T> femur_thickness, tibia_thickness, patella_thickness;
  /// Compartments: tibia 0 medial / 1 lateral; femur 0 medial condyle / 1 lateral / 2 trochlea.
  std::vector<std::int32_t> tibia_region, femur_region;
  /// Patella frame origin in the femur frame at the model pose (m); no rotation.
  Vec3<T> patella_origin;
  double requested_density = 0;  // triangles / mm^2
};

namespace detail {

struct KneePatch {
  std::function<Vec3<double>(double u, double v, double grow)> point;  // mm
  std::function<double(const Vec3<double>&)> thickness;   // mm, at a surface point (mm)
  std::function<Vec3<double>(const Vec3<double>&)> away;  // a direction away from the bone
  std::int32_t region;
};

/// Elliptical outlines are cut where their half-width is a quarter of the other axis, so that no
/// row shrinks to a point (a point row would fan into slivers).
inline const double tip_cut = std::sqrt(1.0 - 0.25 * 0.25);

inline double deg(double a) { return a * pi<double> / 180.0; }

/// Unit normal of the patch at (u, v), pointing away from the bone.
inline Vec3<double> patch_normal(const KneePatch& p, double u, double v) {
  const double e = 1e-5;
  const double u0 = std::max(0.0, u - e), u1 = std::min(1.0, u + e), v0 = std::max(0.0, v - e),
               v1 = std::min(1.0, v + e);
  Vec3<double> n =
      cross(p.point(u1, v, 0) - p.point(u0, v, 0), p.point(u, v1, 0) - p.point(u, v0, 0));
  const double l = norm(n);
  if (!(l > 0)) return p.away(p.point(u, v, 0));
  n = (1.0 / l) * n;
  return dot(n, p.away(p.point(u, v, 0))) < 0 ? -n : n;
}

/// Appends one patch (cartilage or its bone) to vertex/face arrays, oriented away from the bone.
template <class T>
void append_patch(const KneePatch& patch, double edge_mm, bool bone, std::vector<Vec3<T>>& verts,
                  std::vector<typename TriangleMesh<T>::Face>& faces, std::vector<T>* face_h,
                  std::vector<std::int32_t>* face_region, double margin) {
  const double grow = bone ? margin : 0.0;
  auto surface = [&](double u, double v) {
    Vec3<double> p = patch.point(u, v, grow);
    if (bone) p = p - patch.thickness(p) * patch_normal(patch, u, v);
    return p;
  };
  RowPatch rp = mesh_rows(surface, edge_mm);
  // Orientation: the majority of faces must point away from the bone.
  long score = 0;
  for (const auto& f : rp.faces) {
    const Vec3<double>& a = rp.vertices[f[0]];
    const Vec3<double> n = cross(rp.vertices[f[1]] - a, rp.vertices[f[2]] - a);
    score += dot(n, patch.away(a)) >= 0 ? 1 : -1;
  }
  const bool flip = score < 0;
  // Keep only used vertices (rows that shrank to a point next to another point row are unused).
  std::vector<std::uint32_t> remap(rp.vertices.size(), ~0u);
  for (const auto& f : rp.faces)
    for (std::uint32_t i : f)
      if (remap[i] == ~0u) {
        remap[i] = std::uint32_t(verts.size());
        const Vec3<double> p = 1e-3 * rp.vertices[i];
        verts.push_back({T(p.x), T(p.y), T(p.z)});
      }
  for (const auto& f : rp.faces) {
    typename TriangleMesh<T>::Face g{remap[f[0]], remap[f[1]], remap[f[2]]};
    if (flip) std::swap(g[1], g[2]);
    faces.push_back(g);
    if (face_h) {
      const Vec3<double> c =
          (1.0 / 3.0) * (rp.vertices[f[0]] + rp.vertices[f[1]] + rp.vertices[f[2]]);
      face_h->push_back(T(1e-3 * patch.thickness(c)));
    }
    if (face_region) face_region->push_back(patch.region);
  }
}

/// Thickness that falls from `centre` at s = 0 to `rim` at |s| = 1 (s: normalised position).
inline double dome(double rim, double centre, double s2) {
  return rim + (centre - rim) * std::max(0.0, 1.0 - s2);
}

}  // namespace detail

/// Generates the synthetic knee at `triangles_per_mm2` (uniform near-equilateral triangles of edge
/// sqrt(4 / (sqrt(3) density)) on every surface; the density reached is within a few percent).
template <class T = double>
SyntheticKnee<T> make_synthetic_knee(double triangles_per_mm2, const SyntheticKneeParams& k = {}) {
  if (!(triangles_per_mm2 > 0) || !std::isfinite(triangles_per_mm2) || triangles_per_mm2 > 2000)
    throw Error("synthetic knee: density must be in (0, 2000] triangles/mm^2, got " +
                std::to_string(triangles_per_mm2));
  using detail::deg;
  using detail::KneePatch;
  const double edge = std::sqrt(4.0 / (std::sqrt(3.0) * triangles_per_mm2));
  const double hr = k.thickness_rim, hc = k.thickness_centre;

  auto condyle = [&](const SyntheticKneeParams::Condyle& c, std::int32_t region) {
    const double phi_max = std::asin(std::min(0.99, 0.5 * c.width / c.r));
    KneePatch p;
    // v: coronal angle phi (rows: sagittal arcs); u: sagittal angle theta with rounded ends.
    p.point = [=](double u, double v, double grow) {
      const double pm = phi_max + grow / c.r;
      const double phi = -pm + 2 * pm * v, s = phi / phi_max;
      const double t0 = deg(c.theta0) + deg(15.0) * s * s - grow / c.R,
                   t1 = deg(c.theta1) - deg(20.0) * s * s + grow / c.R;
      const double theta = t0 + (t1 - t0) * u;
      const double rho = (c.R - c.r) + c.r * std::cos(phi);
      return Vec3<double>{-rho * std::sin(theta), -rho * std::cos(theta),
                          c.z + c.r * std::sin(phi)};
    };
    p.thickness = [=](const Vec3<double>& q) {
      const double s = std::asin(std::max(-1.0, std::min(1.0, (q.z - c.z) / c.r))) / phi_max;
      const double a = (std::atan2(-q.x, -q.y) - deg(15.0)) / deg(75.0);
      return detail::dome(hr, hc, s * s + a * a);
    };
    p.away = [=](const Vec3<double>& q) {  // from the tube's centre circle outward
      const double rxy = std::sqrt(q.x * q.x + q.y * q.y);
      const Vec3<double> centre{q.x / rxy * (c.R - c.r), q.y / rxy * (c.R - c.r), c.z};
      return q - centre;
    };
    p.region = region;
    return p;
  };

  KneePatch trochlea;
  {
    const double zx = k.trochlea_x, zy = k.trochlea_y, R0 = k.trochlea_R0, rho = k.trochlea_rho,
                 zg = k.trochlea_z;
    const double hw = k.trochlea_half_width, p0 = deg(k.trochlea_psi0), p1 = deg(k.trochlea_psi1);
    trochlea.point = [=](double u, double v, double grow) {
      const double w = hw + grow;
      const double z = zg - w + 2 * w * v, s = (z - zg) / hw;
      const double R = R0 + (z - zg) * (z - zg) / (2 * rho);
      const double a0 = p0 + deg(10.0) * s * s - grow / R, a1 = p1 - deg(15.0) * s * s + grow / R;
      const double psi = a0 + (a1 - a0) * u;
      return Vec3<double>{zx + R * std::cos(psi), zy + R * std::sin(psi), z};
    };
    trochlea.thickness = [=](const Vec3<double>& q) {
      const double s = (q.z - zg) / hw,
                   a = (std::atan2(q.y - zy, q.x - zx) - 0.5 * (p0 + p1)) / (0.5 * (p1 - p0));
      return detail::dome(hr, hc, s * s + 0.5 * a * a);
    };
    trochlea.away = [=](const Vec3<double>& q) { return Vec3<double>{q.x - zx, q.y - zy, 0.0}; };
    trochlea.region = 2;
  }

  auto plateau = [&](const SyntheticKneeParams::Plateau& pl, std::int32_t region) {
    KneePatch p;
    // v: AP position (rows at constant x, across the ellipse in z); u: ML position within the row.
    p.point = [=](double u, double v, double grow) {
      const double ax = pl.half_ap + grow, az = pl.half_ml + grow;
      const double dx = ax * detail::tip_cut * (-1 + 2 * v);
      const double w = az * std::sqrt(std::max(0.0, 1 - (dx / ax) * (dx / ax)));
      const double dz = -w + 2 * w * u;
      return Vec3<double>{pl.x + dx, pl.y0 + 0.5 * pl.k_ap * dx * dx + 0.5 * pl.k_ml * dz * dz,
                          pl.z + dz};
    };
    p.thickness = [=](const Vec3<double>& q) {
      const double sx = (q.x - pl.x) / pl.half_ap, sz = (q.z - pl.z) / pl.half_ml;
      return detail::dome(hr, hc, 0.8 * (sx * sx + sz * sz));
    };
    p.away = [](const Vec3<double>&) { return Vec3<double>{0.0, 1.0, 0.0}; };
    p.region = region;
    return p;
  };

  KneePatch patella;
  {
    const double apex = k.patella_apex, rsi = k.patella_R_si, rml = k.patella_R_ml,
                 zr = k.patella_z_ridge;
    const double hs = k.patella_half_si, hm = k.patella_half_ml;
    patella.point = [=](double u, double v, double grow) {
      const double as = hs + grow, am = hm + grow;
      const double y = as * detail::tip_cut * (-1 + 2 * v);
      const double w = am * std::sqrt(std::max(0.0, 1 - (y / as) * (y / as)));
      const double z = zr - w + 2 * w * u;
      return Vec3<double>{apex + y * y / (2 * rsi) + (z - zr) * (z - zr) / (2 * rml), y, z};
    };
    patella.thickness = [=](const Vec3<double>& q) {
      const double sy = q.y / hs, sz = (q.z - zr) / hm;
      return detail::dome(hr, hc, 0.8 * (sy * sy + sz * sz));
    };
    patella.away = [](const Vec3<double>&) { return Vec3<double>{-1.0, 0.0, 0.0}; };
    patella.region = 0;
  }

  SyntheticKnee<T> out;
  out.requested_density = triangles_per_mm2;
  out.patella_origin = {T(1e-3 * k.patella_origin.x), T(1e-3 * k.patella_origin.y),
                        T(1e-3 * k.patella_origin.z)};
  auto build = [&](const std::vector<KneePatch>& patches, TriangleMesh<T>& cart,
                   TriangleMesh<T>& bone, std::vector<T>& h, std::vector<std::int32_t>* region) {
    std::vector<Vec3<T>> cv, bv;
    std::vector<typename TriangleMesh<T>::Face> cf, bf;
    for (const KneePatch& p : patches) {
      detail::append_patch<T>(p, edge, false, cv, cf, &h, region, k.bone_margin);
      detail::append_patch<T>(p, edge, true, bv, bf, nullptr, nullptr, k.bone_margin);
    }
    cart = TriangleMesh<T>(std::move(cv), std::move(cf));
    bone = TriangleMesh<T>(std::move(bv), std::move(bf));
  };
  build({condyle(k.medial_condyle, 0), condyle(k.lateral_condyle, 1), trochlea},
        out.femur_cartilage, out.femur_bone, out.femur_thickness, &out.femur_region);
  build({plateau(k.medial_plateau, 0), plateau(k.lateral_plateau, 1)}, out.tibia_cartilage,
        out.tibia_bone, out.tibia_thickness, &out.tibia_region);
  build({patella}, out.patella_cartilage, out.patella_bone, out.patella_thickness, nullptr);
  return out;
}

}  // namespace raycontact
