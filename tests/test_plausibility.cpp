// The library's plausibility checks (contact/plausibility.hpp, mesh/unit_check.hpp, check_pose):
// each case of issue 25 that used to pass silently now gives a refusal or a counted warning in
// the report; the clean case gives none.
#include <doctest/doctest.h>

#include "helpers.hpp"

using namespace raycontact;

namespace {
struct Knee {
  TriangleMesh<double> tibia, femur;
};
Knee read_knee(double scale = 1.0) {
  const ReadOptions ro{scale};
  return {read_mesh<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl", ro),
          read_mesh<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl", ro)};
}
Pose<double> up(double metres) {
  Pose<double> p = Pose<double>::Identity();
  p.translate(Eigen::Vector3d(0, metres, 0));
  return p;
}
std::size_t count_of(const std::vector<Warning>& w, const std::string& code) {
  std::size_t n = 0;
  for (const Warning& x : w) n += x.code == code ? 1 : 0;
  return n;
}
}  // namespace

TEST_CASE("plausibility: the shipped knee at 1 mm overlap gives no warning") {
  REQUIRE_KNEE();
  Knee k = read_knee();
  const auto pair = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{});
  CHECK(pair.warnings.empty());
  ContactFields<double> f;
  const auto r = evaluate(pair, up(0.001), f);
  CHECK(r.total.contacting_faces > 200);
  CHECK(r.warnings.empty());
  CHECK(r.faces_facing_away * 10 < r.faces_with_hit);  // outward normals face each other
}

TEST_CASE("plausibility: metre files read as millimetres warn with the guessed unit") {
  REQUIRE_KNEE();
  Knee k = read_knee(1e-3);  // the README's old example: ReadOptions{1e-3} on metre files
  const auto pair = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{});
  REQUIRE(count_of(pair.warnings, "mesh_units") == 2);
  CHECK(pair.warnings[0].message.find("metres scaled as millimetres") != std::string::npos);
  ContactFields<double> f;
  const auto r = evaluate(pair, up(1e-6), f);
  CHECK(count_of(r.warnings, "mesh_units") == 2);  // every report carries the pair's warnings
  // and a millimetre-sized mesh read as metres (x1000) says the opposite
  std::vector<Vec3<double>> v = k.tibia.vertices();
  for (auto& x : v) x = x * 1e6;  // metres read as mm, then x 1000 again: a "mm file as m"
  const TriangleMesh<double> big(v, k.tibia.faces());
  const auto w = mesh_unit_warning(big, "tibia");
  REQUIRE(w);
  CHECK(w->message.find("millimetres read as metres") != std::string::npos);
  CHECK(!mesh_unit_warning(read_knee().tibia, "tibia"));
}

TEST_CASE("plausibility: a mirror pose is refused by evaluate, batch and stiffness alike") {
  REQUIRE_KNEE();
  Knee k = read_knee();
  const auto pair = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{});
  Pose<double> mirror = up(0.001);
  mirror.matrix()(2, 2) = -1;  // z -> -z: a left knee's frame on a right knee (det -1)
  ContactFields<double> f;
  CHECK(test::error_of([&] { (void)evaluate(pair, mirror, f); }).find("determinant -1") !=
        std::string::npos);
  CHECK(test::error_of([&] { (void)evaluate(par, pair, mirror, f); }).find("mirror") !=
        std::string::npos);
  std::vector<ContactJob<double>> jobs{{&pair, mirror}};
  CHECK(test::error_of([&] { (void)evaluate_batch(par, jobs); }).find("mirror") !=
        std::string::npos);
  CHECK(test::error_of([&] { (void)evaluate(pair, up(0.001), f); }).empty());
}

TEST_CASE("plausibility: flipped normals are counted and warned (either mesh)") {
  REQUIRE_KNEE();
  for (int which = 0; which < 2; ++which) {
    Knee k = read_knee();
    (which ? k.femur : k.tibia).flip_orientation();
    const auto pair = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{});
    ContactFields<double> f;
    const auto r = evaluate(pair, up(0.001), f);
    CAPTURE(which);
    CHECK(2 * r.faces_facing_away > r.faces_with_hit);
    CHECK(count_of(r.warnings, "normals_flipped") == 1);
  }
}

TEST_CASE("plausibility: layer and window values in the wrong unit warn; impossible ones refuse") {
  REQUIRE_KNEE();
  Knee k = read_knee();
  Layer<double> thick;  // 3 for 3 mm
  thick.thickness = 3;
  Layer<double> soft;  // 10 for 10 MPa
  soft.youngs_modulus = 10;
  ContactConfig<double> wide;
  wide.max_proximity = 20;  // 20 for 20 mm
  const auto a = make_contact_pair(seq, k.tibia, k.femur, thick, Layer<double>{});
  const auto b = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, soft);
  const auto c = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{}, wide);
  CHECK(count_of(a.warnings, "layer_units") == 1);
  CHECK(a.warnings[0].message.find("casting layer: thickness 3 m") != std::string::npos);
  CHECK(count_of(b.warnings, "layer_units") == 1);
  CHECK(b.warnings[0].message.find("MPa given as Pa") != std::string::npos);
  CHECK(count_of(c.warnings, "window_units") == 1);
  PairFaceData<double> fd;
  fd.casting_thickness.assign(k.tibia.face_count(), 0.003);
  fd.casting_thickness[5] = 4.0;
  const auto d = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{}, {}, fd);
  REQUIRE(count_of(d.warnings, "layer_units") == 1);
  CHECK(d.warnings[0].count == 1);
  Layer<double> zero;
  zero.thickness = 0;
  CHECK(!test::error_of([&] {
           (void)make_contact_pair(seq, k.tibia, k.femur, zero, Layer<double>{});
         }).empty());
}

TEST_CASE("plausibility: depth beyond thickness and the log law's continuation are warned") {
  REQUIRE_KNEE();
  Knee k = read_knee();
  const auto pair = make_contact_pair(seq, k.tibia, k.femur, Layer<double>{}, Layer<double>{});
  ContactFields<double> f;
  const auto r = evaluate(pair, up(0.008), f);  // 8 mm up: deeper than 3 mm + 3 mm of cartilage
  REQUIRE(r.total.faces_beyond_thickness > 0);
  CHECK(count_of(r.warnings, "beyond_thickness") == 1);
  CHECK(count_of(r.warnings, "log_extrapolated") == 1);
  for (const Warning& w : r.warnings)
    if (w.code == "beyond_thickness") CHECK(w.count == r.total.faces_beyond_thickness);
}

TEST_CASE("thickness rules: JAM's (miss and beyond max -> min) and the clamp rule, face by face") {
  // Cartilage plate at z = 0 over x in [-10, 10] mm; bone below it over x < 5 mm only: 2 mm deep
  // for x < 0, 9 mm (beyond max_thickness 8 mm) for 0 < x < 5 mm, none beyond.
  const auto cart = make_height_field<double>(-0.01, 0.01, -0.01, 0.01, 40, 40,
                                              [](double, double) { return 0.0; });
  const auto bone = make_height_field<double>(-0.012, 0.005, -0.012, 0.012, 34, 48,
                                              [](double x, double) { return x < 0.0 ? -0.002 : -0.009; });
  ThicknessConfig<double> clamp;  // max_distance 10 mm, bounds [0.5, 8] mm, fallback 3 mm
  ThicknessConfig<double> jam = clamp;
  jam.rule = ThicknessRule::jam;
  const auto a = bone_ray_thickness(seq, cart, bone, "bone", clamp);
  const auto b = bone_ray_thickness(seq, cart, bone, "bone", jam);
  std::size_t checked = 0;
  for (std::size_t f = 0; f < cart.face_count(); ++f) {
    const double x = cart.centroids()[f].x;
    if (std::abs(x) < 0.001 || std::abs(x - 0.005) < 0.001) continue;  // the step and the edge
    ++checked;
    if (x < 0) {
      CHECK(a.thickness[f] == doctest::Approx(0.002));
      CHECK(b.thickness[f] == doctest::Approx(0.002));
    } else if (x < 0.005) {
      CHECK(a.thickness[f] == 0.008);  // clamped to max
      CHECK(b.thickness[f] == 0.0005);  // JAM: min_thickness
    } else {
      CHECK(a.thickness[f] == 0.003);   // no bone: the fallback
      CHECK(b.thickness[f] == 0.0005);  // JAM: min_thickness
    }
  }
  CHECK(checked > 2000);
  CHECK(b.beyond_max > 0);
  CHECK(b.missed > 0);
  CHECK(a.beyond_max == 0);
  CHECK(a.missed == b.missed);  // nothing below: a miss for both (JAM searches without limit)
}
