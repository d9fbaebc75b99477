// The built-in synthetic knee: density, mesh validity, the generating surfaces and thickness
// field, and contact behaviour at the model pose.
#include <doctest/doctest.h>

#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include "helpers.hpp"

using namespace raycontact;

namespace {
void check_mesh(const TriangleMesh<double>& m, double density, const char* what) {
  INFO(what << " at " << density << " triangles/mm^2");
  test::check_clean_mesh(m);
  const MeshDiagnostics q = diagnose(m);
  // Rows are rounded to whole segments: the density reached is within a few percent of the
  // request once a patch has many rows (coarse levels: within 25 %).
  const double tol = density >= 1 ? 0.04 : 0.25;
  CHECK(std::abs(q.density_per_mm2 / density - 1) < tol);
  // Near-equilateral: 95 % of triangles have radius ratio > 0.8 (1 for an equilateral triangle).
  if (density >= 1) CHECK(q.q_p05 > 0.8);
}
}  // namespace

TEST_CASE("synthetic knee: valid near-uniform meshes at the requested density") {
  for (double density : {0.05, 2.6, 12.0}) {
    const SyntheticKnee<double> k = make_synthetic_knee<double>(density);
    check_mesh(k.femur_cartilage, density, "femur cartilage");
    check_mesh(k.femur_bone, density, "femur bone");
    check_mesh(k.tibia_cartilage, density, "tibia cartilage");
    check_mesh(k.tibia_bone, density, "tibia bone");
    check_mesh(k.patella_cartilage, density, "patella cartilage");
    check_mesh(k.patella_bone, density, "patella bone");
    CHECK(k.tibia_region.size() == k.tibia_cartilage.face_count());
    CHECK(k.femur_region.size() == k.femur_cartilage.face_count());
    CHECK(k.tibia_thickness.size() == k.tibia_cartilage.face_count());
  }
  CHECK(test::error_of([] { (void)make_synthetic_knee<double>(0.0); }).find("density") !=
        std::string::npos);
  CHECK(test::error_of([] { (void)make_synthetic_knee<double>(std::nan("")); }).find("density") !=
        std::string::npos);
}

TEST_CASE("synthetic knee: adult-knee dimensions, and surfaces on their generating shapes") {
  const SyntheticKneeParams p;
  const SyntheticKnee<double> k = make_synthetic_knee<double>(2.6, p);
  // Areas in the range of the Lenhart 2015 meshes (femur 6,990, tibia 2,024, patella 1,418 mm^2).
  CHECK(diagnose(k.femur_cartilage).area * 1e6 == doctest::Approx(4850).epsilon(0.05));
  CHECK(diagnose(k.tibia_cartilage).area * 1e6 == doctest::Approx(1915).epsilon(0.05));
  CHECK(diagnose(k.patella_cartilage).area * 1e6 == doctest::Approx(1100).epsilon(0.05));
  // Every tibial vertex lies on its plateau's height field (exact up to rounding).
  std::size_t off = 0;
  for (const Vec3<double>& v : k.tibia_cartilage.vertices()) {
    const double x = 1e3 * v.x, y = 1e3 * v.y, z = 1e3 * v.z;
    const auto& pl = z < 0 ? p.medial_plateau : p.lateral_plateau;
    const double dx = x - pl.x, dz = z - pl.z;
    off += std::abs(y - (pl.y0 + 0.5 * pl.k_ap * dx * dx + 0.5 * pl.k_ml * dz * dz)) > 1e-9;
  }
  CHECK(off == 0);
  // Every condyle vertex lies on its torus: distance from the tube's centre circle equals r.
  for (const auto& f : k.femur_cartilage.faces())
    for (std::uint32_t i : f) {
      const Vec3<double> v = 1e3 * k.femur_cartilage.vertices()[i];
      if (v.x > 15.0 || std::abs(v.z) < 8.0) continue;  // the trochlea and the notch
      const auto& c = v.z < 0 ? p.medial_condyle : p.lateral_condyle;
      const double rxy = std::sqrt(v.x * v.x + v.y * v.y);
      if (std::abs(std::hypot(rxy - (c.R - c.r), v.z - c.z) - c.r) > 1e-9) ++off;
    }
  CHECK(off == 0);
}

TEST_CASE("synthetic knee: bone rays measure the generating thickness field, 2-3 mm") {
  const SyntheticKnee<double> k = make_synthetic_knee<double>(6.0);
  const std::pair<const TriangleMesh<double>*, const TriangleMesh<double>*> pairs[] = {
      {&k.femur_cartilage, &k.femur_bone},
      {&k.tibia_cartilage, &k.tibia_bone},
      {&k.patella_cartilage, &k.patella_bone}};
  const std::vector<double>* want[] = {&k.femur_thickness, &k.tibia_thickness,
                                       &k.patella_thickness};
  for (int i = 0; i < 3; ++i) {
    const auto tree = build_wide(seq, *pairs[i].second, BuildConfig{});
    const ThicknessResult<double> th = compute_thickness(seq, *pairs[i].first, tree);
    // Every cartilage face finds bone along its inward normal: normals point away from the bone.
    CHECK(th.missed == 0);
    CHECK(th.clamped == 0);
    double worst = 0;
    for (std::size_t f = 0; f < th.thickness.size(); ++f) {
      worst = std::max(worst, std::abs(th.thickness[f] - (*want[i])[f]));
      CHECK((*want[i])[f] >= 0.002 - 1e-12);
      CHECK((*want[i])[f] <= 0.003 + 1e-12);
    }
    // The bone is offset along the smooth normal, the ray goes along the flat face's normal and
    // the field varies by 1 mm over ~20 mm: 0.04 mm covers the faceting at 6 triangles/mm^2.
    INFO("surface " << i);
    CHECK(worst < 4e-5);
  }
}

TEST_CASE("synthetic knee: light contact at the model pose, more load medially when pushed") {
  const SyntheticKnee<double> k = make_synthetic_knee<double>(2.6);
  Layer<double> l;
  l.youngs_modulus = 5e6;
  auto pair = make_contact_pair(seq, k.tibia_cartilage, k.femur_cartilage, l, l, {},
                                {k.tibia_thickness, k.femur_thickness, k.tibia_region, 2});
  ContactFields<double> fields;
  double previous = -1;
  for (double dy : {0.0, 0.5e-3, 1.0e-3, 1.5e-3}) {
    Pose<double> pose = Pose<double>::Identity();
    pose.translation() = Eigen::Vector3d(0, dy, 0);
    const ContactReport<double> r = evaluate(seq, pair, pose, fields);
    const double fy = -r.total.force.y;
    if (dy == 0.0) {
      CHECK(std::abs(fy) < 1.0);  // surfaces touch at a point: no load
    } else {
      CHECK(fy > previous);
      CHECK(-r.regions[0].force.y > -r.regions[1].force.y);  // medial carries more
      CHECK(r.regions[0].center_of_pressure.z < 0);          // medial is z < 0 (right knee)
      CHECK(r.regions[1].center_of_pressure.z > 0);
    }
    previous = fy;
  }
  // The patella seats in the trochlear groove: pushed posteriorly it takes load, centred near z = 1
  // mm.
  auto pf = make_contact_pair(seq, k.patella_cartilage, k.femur_cartilage, l, l);
  Pose<double> pose = Pose<double>::Identity();
  pose.translation() =
      Eigen::Vector3d(k.patella_origin.x - 1e-3, k.patella_origin.y, k.patella_origin.z);
  const ContactReport<double> r = evaluate(seq, pf, pose, fields);
  CHECK(r.total.force.x > 100);
  CHECK(std::abs(r.total.force.y) < 1e-3 * r.total.force.x);
  CHECK(r.total.center_of_pressure.z == doctest::Approx(0.001).epsilon(0.2));
}
