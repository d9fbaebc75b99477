#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include <raycontact/core/constants.hpp>
#include "helpers.hpp"

using namespace raycontact;

namespace {

constexpr double kPi = raycontact::pi<double>;

/// Rigid sphere (radius R) pressed by delta into an elastic layer of thickness h on a rigid base:
/// closed-form total force, linear law (exact for the sphere, not the parabolic approximation).
double sphere_force_linear(double k, double h, double R, double delta) {
  return k / h * kPi * delta * delta * (R - delta / 3);
}
/// Same, logarithmic law: F = -2 pi K [G(h - delta) - G(h)], G(w) = -c (w ln(w/h) - w) + w^2/2
/// ln(w/h) - w^2/4, c = h - delta + R (substituting u = sqrt(R^2 - r^2) in F = int p 2 pi r dr).
double sphere_force_log(double k, double h, double R, double delta) {
  const double c = h - delta + R;
  auto G = [&](double w) {
    return -c * (w * std::log(w / h) - w) + 0.5 * w * w * std::log(w / h) - 0.25 * w * w;
  };
  return -2 * kPi * k * (G(h - delta) - G(h));
}

struct SphereSetup {
  double R = 0.05, delta = 0.0006, h = 0.006, half = 0.012;
};

template <class T>
ContactPair<T> sphere_pair(std::size_t n, PressureLaw law, const SphereSetup& s = {}) {
  // Casting: flat layer z = 0 (normals +z). Target: the lower cap of a sphere whose bottom is
  // delta below the plane. Lumped thickness h = h/2 + h/2 with equal materials = one layer h.
  auto plate = make_height_field<T>(T(-s.half), T(s.half), T(-s.half), T(s.half), n, n,
                                    [](T, T) { return T(0); });
  auto cap = make_sphere_cap<T>(T(s.R), T(s.R - s.delta), T(s.half), 2 * n);
  ContactConfig<T> cfg;
  cfg.law = law;
  cfg.min_proximity = T(0);
  cfg.max_proximity = T(0.003);
  Layer<T> layer{T(10e6), T(0.45), T(s.h / 2)};
  return make_contact_pair(seq, std::move(plate), std::move(cap), layer, layer, cfg);
}

template <class T>
void check_same_report(const ContactReport<T>& a, const ContactReport<T>& b) {
  CHECK(a.total.contacting_faces == b.total.contacting_faces);
  CHECK(a.total.contact_area == b.total.contact_area);
  CHECK(a.total.force.x == b.total.force.x);
  CHECK(a.total.force.y == b.total.force.y);
  CHECK(a.total.force.z == b.total.force.z);
  CHECK(a.total.moment.z == b.total.moment.z);
  CHECK(a.total.max_pressure == b.total.max_pressure);
  CHECK(a.total.center_of_pressure.x == b.total.center_of_pressure.x);
  CHECK(a.faces_with_hit == b.faces_with_hit);
}

}  // namespace

TEST_CASE("analytic: sphere into an elastic layer, both laws, converging under refinement") {
  const SphereSetup s;
  const double k = aggregate_modulus(10e6, 0.45);
  for (PressureLaw law : {PressureLaw::linear, PressureLaw::logarithmic}) {
    const double exact = law == PressureLaw::linear ? sphere_force_linear(k, s.h, s.R, s.delta)
                                                    : sphere_force_log(k, s.h, s.R, s.delta);
    // The closed form itself against midpoint quadrature of int p(d(r)) 2 pi r dr.
    const double a = std::sqrt(2 * s.R * s.delta - s.delta * s.delta);
    double quad = 0;
    const int m = 200000;
    for (int i = 0; i < m; ++i) {
      const double r = a * (i + 0.5) / m;
      const double d = s.delta - s.R + std::sqrt(s.R * s.R - r * r);
      quad += single_layer_pressure(law, d, s.h, k, 0.95).pressure * 2 * kPi * r * (a / m);
    }
    CHECK(quad == doctest::Approx(exact).epsilon(1e-6));

    double prev_err = 0;
    for (std::size_t n : {24u, 48u, 96u, 192u}) {
      const auto pair = sphere_pair<double>(n, law);
      ContactFields<double> fields;
      const auto rep = evaluate(pair, Pose<double>::Identity(), fields);
      const double err = std::abs(-rep.total.force.z - exact) / exact;
      MESSAGE("law " << int(law) << " n " << n << " force " << -rep.total.force.z << " exact "
                     << exact << " rel.err " << err);
      CHECK(std::abs(rep.total.force.x) < 1e-6 * exact);  // symmetric: no shear
      if (prev_err > 0) CHECK(err < prev_err);            // converges
      prev_err = err;
    }
    CHECK(prev_err < 2e-3);  // 0.2 % at 0.125 mm cells (midpoint rule on faces, O(cell^2) observed)
  }
}

TEST_CASE_TEMPLATE("invariants: p >= 0, seq == par, cache == no cache along a trajectory", T, float,
                   double) {
  auto pair = sphere_pair<T>(60, PressureLaw::logarithmic);
  pair.config.min_proximity = T(-0.002);  // both directions: gaps are hits too
  ContactFields<T> f_seq, f_par, f_cache;
  ContactCache cache;
  for (int step = 0; step < 25; ++step) {
    Pose<T> pose = Pose<T>::Identity();
    pose.translate(Eigen::Matrix<T, 3, 1>(T(0.00005) * T(step), T(-0.00003) * T(step),
                                          T(0.00002) * T(step % 5)));
    pose.rotate(Eigen::AngleAxis<T>(T(0.1 * kPi / 180) * T(step),
                                    Eigen::Matrix<T, 3, 1>(T(0.3), T(1), T(0.2)).normalized()));
    const auto a = evaluate(seq, pair, pose, f_seq);
    const auto b = evaluate(ParallelPolicy{3, 64}, pair, pose, f_par);
    const auto c = evaluate(seq, pair, pose, f_cache, &cache);
    check_same_report(a, b);
    check_same_report(a, c);
    CHECK(f_seq.target_face == f_par.target_face);
    CHECK(f_seq.target_face == f_cache.target_face);
    CHECK(std::memcmp(f_seq.pressure.data(), f_cache.pressure.data(),
                      f_seq.pressure.size() * sizeof(T)) == 0);
    if (step > 0) CHECK(c.cache_seeds > 0);
    for (T p : f_seq.pressure) CHECK(p >= T(0));
    CHECK(a.total.contacting_faces > 100);
  }
}

TEST_CASE_TEMPLATE("the three tree types give identical contact results", T, float, double) {
  const auto wide = sphere_pair<T>(40, PressureLaw::logarithmic);
  const auto obb = make_contact_pair<Obb<T>>(seq, wide.casting, wide.target, wide.casting_layer,
                                             wide.target_layer, wide.config);
  const auto aabb = make_contact_pair<Aabb<T>>(seq, wide.casting, wide.target, wide.casting_layer,
                                               wide.target_layer, wide.config);
  ContactFields<T> fw, fo, fa;
  Pose<T> pose = Pose<T>::Identity();
  pose.rotate(Eigen::AngleAxis<T>(T(0.05), Eigen::Matrix<T, 3, 1>(T(1), T(0), T(0))));
  const auto rw = evaluate(wide, pose, fw), ro = evaluate(obb, pose, fo),
             ra = evaluate(aabb, pose, fa);
  check_same_report(rw, ro);
  check_same_report(rw, ra);
  CHECK(fw.target_face == fo.target_face);
  CHECK(fw.target_face == fa.target_face);
}

TEST_CASE("invariants: rigid motion of both meshes leaves the summary unchanged") {
  const auto base = sphere_pair<double>(50, PressureLaw::linear);
  ContactFields<double> fields;
  const auto ref = evaluate(base, Pose<double>::Identity(), fields);
  // Move the casting mesh by A and the target mesh by B; the pose B A^-1 restores the relative
  // placement. Force and COP come out in the (moved) target frame: rotate them back by B.
  const Eigen::Matrix3d RA =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d RB =
      Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d tA(0.3, -0.2, 0.1), tB(-0.05, 0.4, 0.2);
  auto casting = base.casting;
  casting.transform(RA, tA);
  auto target = base.target;
  target.transform(RB, tB);
  const auto moved =
      make_contact_pair(seq, casting, target, base.casting_layer, base.target_layer, base.config);
  Pose<double> A = Pose<double>::Identity(), B = Pose<double>::Identity();
  A.linear() = RA, A.translation() = tA;
  B.linear() = RB, B.translation() = tB;
  const auto rep = evaluate(moved, Pose<double>(B * A.inverse()), fields);
  // Tolerance: moving the meshes rounds vertices at 1e-17 m, so a face whose centre ray grazes a
  // target edge may pick the neighbour; depth is C0 across it (Eq. 2), so totals agree to ~1e-9.
  CHECK(rep.total.contacting_faces == ref.total.contacting_faces);
  CHECK(rep.total.contact_area == doctest::Approx(ref.total.contact_area).epsilon(1e-9));
  const Eigen::Vector3d F = RB.transpose() * to_eigen(rep.total.force);
  CHECK(F.z() == doctest::Approx(ref.total.force.z).epsilon(1e-9));
  CHECK(std::abs(F.x()) < 1e-6 * std::abs(ref.total.force.z));
  const Eigen::Vector3d cop = RB.transpose() * (Eigen::Vector3d(rep.total.center_of_pressure.x,
                                                                rep.total.center_of_pressure.y,
                                                                rep.total.center_of_pressure.z) -
                                                tB);
  CHECK(std::abs(cop.x() - ref.total.center_of_pressure.x) < 1e-9);
  CHECK(rep.total.max_pressure == doctest::Approx(ref.total.max_pressure).epsilon(1e-9));
}

TEST_CASE("float and double agree") {
  const auto pd = sphere_pair<double>(80, PressureLaw::logarithmic);
  const auto pf = sphere_pair<float>(80, PressureLaw::logarithmic);
  ContactFields<double> fd;
  ContactFields<float> ff;
  const auto d = evaluate(pd, Pose<double>::Identity(), fd);
  const auto f = evaluate(pf, Pose<float>::Identity(), ff);
  // float depth error ~ 1e-7 * 0.05 m = 5 nm against 0.6 mm indentation: force to 1e-4; the area
  // may differ by faces at the contact edge whose depth is within rounding of 0.
  CHECK(double(f.total.force.z) == doctest::Approx(d.total.force.z).epsilon(1e-4));
  CHECK(double(f.total.contact_area) == doctest::Approx(d.total.contact_area).epsilon(1e-2));
}

TEST_CASE("no contact gives zeros; deep overlap is counted and finite; regions add up") {
  auto pair = sphere_pair<double>(40, PressureLaw::logarithmic);
  ContactFields<double> fields;
  Pose<double> away = Pose<double>::Identity();
  away.translate(Eigen::Vector3d(0, 0, -0.01));  // casting plate 10 mm below the sphere
  const auto none = evaluate(pair, away, fields);
  CHECK(none.total.contacting_faces == 0);
  CHECK(none.total.force.z == 0);
  CHECK(none.total.center_of_pressure.x == 0);
  CHECK(none.total.mean_pressure_area_weighted == 0);
  CHECK(none.total.mean_pressure_per_face == 0);

  Pose<double> deep = Pose<double>::Identity();
  deep.translate(Eigen::Vector3d(0, 0, 0.0065));  // 7.1 mm overlap > 6 mm lumped thickness
  pair.config.max_proximity = 0.01;
  const auto d = evaluate(pair, deep, fields);
  CHECK(d.total.faces_beyond_thickness > 0);
  CHECK(d.total.faces_extrapolated >= d.total.faces_beyond_thickness);
  CHECK(std::isfinite(d.total.force.z));
  CHECK(std::isfinite(d.total.max_pressure));

  pair.casting_region =
      plane_regions(pair.casting, Vec3<double>{0.001, 0, 0}, Vec3<double>{1, 0, 0});
  pair.region_count = 2;
  validate(pair);
  const auto r = evaluate(pair, Pose<double>::Identity(), fields);
  REQUIRE(r.regions.size() == 2);
  CHECK(r.regions[0].force.z + r.regions[1].force.z ==
        doctest::Approx(r.total.force.z).epsilon(1e-12));
  CHECK(r.regions[0].contacting_faces + r.regions[1].contacting_faces == r.total.contacting_faces);
  CHECK(r.regions[0].contact_area >
        r.regions[1].contact_area);  // the plane is off centre toward +x
}

TEST_CASE(
    "two-layer model: equal layers equal the lumped model; stiffer target carries less overlap") {
  auto pair = sphere_pair<double>(40, PressureLaw::logarithmic);
  ContactFields<double> fields;
  const auto lumped = evaluate(pair, Pose<double>::Identity(), fields);
  pair.config.layers = LayerModel::two_layer;
  const auto two = evaluate(pair, Pose<double>::Identity(), fields);
  CHECK(two.total.force.z == doctest::Approx(lumped.total.force.z).epsilon(1e-9));
  pair.target_layer.youngs_modulus = 1e9;  // a nearly rigid target: the casting layer takes all
  const auto stiff = evaluate(pair, Pose<double>::Identity(), fields);
  // Casting layer alone (h/2, E): compare with the analytic force on a layer of thickness h/2.
  const double k = aggregate_modulus(10e6, 0.45);
  CHECK(-stiff.total.force.z ==
        doctest::Approx(sphere_force_log(k, 0.003, 0.05, 0.0006)).epsilon(0.03));
}

TEST_CASE("thickness from a ray to the bone; misses use the fallback and are counted") {
  const auto cart = make_height_field<double>(-0.01, 0.01, -0.01, 0.01, 20, 20,
                                              [](double, double) { return 0.0; });
  const auto bone = make_height_field<double>(
      -0.005, 0.005, -0.02, 0.02, 8, 8, [](double x, double) { return -0.002 - 0.05 * x * x; });
  const auto tree = build<Obb<double>>(bone);
  ThicknessConfig<double> cfg;
  const auto th = compute_thickness(par, cart, tree, cfg);
  std::size_t inside = 0;
  for (std::size_t f = 0; f < cart.face_count(); ++f) {
    const auto c = cart.centroids()[f];
    if (std::abs(c.x) < 0.0049) {
      ++inside;
      // the bone is faceted: its chord lies above the parabola by at most 0.05 * (1.25 mm)^2 / 4
      CHECK(std::abs(th.thickness[f] - (0.002 + 0.05 * c.x * c.x)) < 2.5e-8);
    }
  }
  CHECK(inside > 0);
  CHECK(th.missed > 0);
  CHECK(th.missed + inside <= cart.face_count());
  // bone_ray_thickness (the bone mesh itself, wide tree) gives the OBB tree's values exactly.
  const auto by_mesh = bone_ray_thickness(par, cart, bone, "bone", cfg);
  CHECK(by_mesh.thickness == th.thickness);
  CHECK(by_mesh.missed == th.missed);
  CHECK(by_mesh.clamped == th.clamped);
  auto broken = bone;
  std::vector<Vec3<double>> v = broken.vertices();
  v[2].y = std::nan("");
  CHECK(test::error_of([&] {
          (void)bone_ray_thickness(seq, cart, TriangleMesh<double>(v, bone.faces()), "tibia bone");
        }).find("tibia bone: vertex 2 has a non-finite") != std::string::npos);
}

TEST_CASE("TriangleMesh::from_eigen refuses vertex indices outside 0 .. 2^32 - 1") {
  Eigen::Matrix<double, 3, 3> V = Eigen::Matrix3d::Identity();
  Eigen::Matrix<std::int64_t, 1, 3> F;
  F << 0, 1, 2;
  CHECK(TriangleMesh<double>::from_eigen(V, F).face_count() == 1);
  F << 0, 1, (std::int64_t(1) << 32) + 2;  // would wrap to vertex 2 as a 32-bit index
  CHECK(test::error_of([&] { (void)TriangleMesh<double>::from_eigen(V, F); })
            .find("triangle 0 has vertex index 4294967298") != std::string::npos);
  F << 0, -1, 2;
  CHECK(test::error_of([&] { (void)TriangleMesh<double>::from_eigen(V, F); })
            .find("vertex index -1") != std::string::npos);
}

TEST_CASE("bad parameters and inputs are rejected with a clear message") {
  auto pair = sphere_pair<double>(10, PressureLaw::logarithmic);
  auto expect = [](const std::function<void()>& f, const std::string& text) {
    const std::string msg = test::error_of(f);
    INFO(msg);
    CHECK(msg.find(text) != std::string::npos);
  };
  auto with = [&](auto change) {
    auto p = pair;
    change(p);
    return [p] { validate(p); };
  };
  expect(with([](auto& p) { p.casting_layer.poissons_ratio = 0.5; }),
         "Poisson's ratio must be in (-1, 0.5)");
  expect(with([](auto& p) { p.target_layer.poissons_ratio = -1; }), "target layer: Poisson");
  expect(with([](auto& p) { p.casting_layer.youngs_modulus = 0; }),
         "Young's modulus must be a positive");
  expect(with([](auto& p) { p.casting_layer.thickness = -0.001; }), "thickness must be a positive");
  expect(with([](auto& p) { p.config.max_proximity = -0.02; }), "max_proximity");
  expect(with([](auto& p) { p.config.min_proximity = std::nan(""); }), "finite");
  expect(with([](auto& p) { p.casting_thickness.assign(p.casting.face_count(), 0.0); }),
         "casting thickness of face 0");
  expect(with([](auto& p) { p.casting_region.assign(p.casting.face_count(), 3); }),
         "region label 3");
  ContactFields<double> fields;
  Pose<double> bad = Pose<double>::Identity();
  bad.translation().x() = std::nan("");
  expect([&] { (void)evaluate(pair, bad, fields); }, "NaN");
  expect(
      [&] {
        (void)make_contact_pair(seq, TriangleMesh<double>{}, pair.target, pair.casting_layer,
                                pair.target_layer);
      },
      "casting mesh: mesh has no faces");
  auto nan_mesh = pair.target;
  std::vector<Vec3<double>> v = nan_mesh.vertices();
  v[3].y = std::nan("");
  const TriangleMesh<double> broken(v, nan_mesh.faces());
  expect(
      [&] {
        (void)make_contact_pair(seq, pair.casting, broken, pair.casting_layer, pair.target_layer);
      },
      "target mesh: vertex 3 has a non-finite");
}

TEST_CASE("zero-area casting faces are skipped and counted") {
  auto pair = sphere_pair<double>(10, PressureLaw::linear);
  std::vector<Vec3<double>> v = pair.casting.vertices();
  auto faces = pair.casting.faces();
  faces.push_back({faces[0][0], faces[0][0], faces[0][1]});  // degenerate
  pair.casting = TriangleMesh<double>(v, faces);
  ContactFields<double> fields;
  const auto rep = evaluate(pair, Pose<double>::Identity(), fields);
  CHECK(rep.degenerate_faces_skipped == 1);
  CHECK(fields.target_face.back() == -1);
  CHECK(std::isfinite(rep.total.force.z));
}

TEST_CASE("real knee at the model pose: contact found, seq == par == cached") {
  REQUIRE_KNEE();
  auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  ContactConfig<double> cfg;
  cfg.law = PressureLaw::linear;
  const auto pair = make_contact_pair(par, tibia, femur, Layer<double>{}, Layer<double>{}, cfg);
  ContactFields<double> fa, fb;
  ContactCache cache;
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0, 0.001, 0));  // tibia 1 mm up into the femur
  const auto a = evaluate(seq, pair, pose, fa);
  const auto b = evaluate(par, pair, pose, fb, &cache);
  const auto c = evaluate(par, pair, pose, fb, &cache);
  check_same_report(a, b);
  check_same_report(a, c);
  CHECK(c.cache_seeds > 1000);
  CHECK(a.total.contacting_faces > 200);
  CHECK(a.total.force.y < 0);  // the tibia is pushed down (-y), away from the femur
  MESSAGE("knee: " << a.total.contacting_faces << " faces, area " << a.total.contact_area * 1e6
                   << " mm^2, force " << a.total.force.x << " " << a.total.force.y << " "
                   << a.total.force.z << " N");
}

TEST_CASE("the report equals a direct sum over the per-face fields (every ContactSummary field)") {
  REQUIRE_KNEE();
  auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  ContactConfig<double> cfg;
  cfg.moment_point = {0.001, -0.02, 0.003};
  auto regions = plane_regions(tibia, Vec3<double>{0, 0, 0}, Vec3<double>{0, 0, 1});
  const auto pair = make_contact_pair(seq, tibia, femur, Layer<double>{}, Layer<double>{}, cfg,
                                      {{}, {}, regions, 2});
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0.0003, 0.0015, -0.0002));
  pose.rotate(Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.2, 0.3, 1).normalized()));
  ContactFields<double> f;
  const ContactReport<double> r = evaluate(seq, pair, pose, f);
  // Reference: plain loops over the faces with Eigen, in the order of the definitions in summary.hpp.
  for (int g = -1; g < 2; ++g) {
    const ContactSummary<double>& s = g < 0 ? r.total : r.regions[std::size_t(g)];
    double area = 0, pa = 0, psum = 0, pmax = 0, dmax = 0;
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero(),
                    pac = Eigen::Vector3d::Zero();
    std::size_t faces = 0;
    for (std::size_t i = 0; i < f.pressure.size(); ++i) {
      if (!(f.pressure[i] > 0) || (g >= 0 && regions[i] != g)) continue;
      const Eigen::Vector3d c = pose * to_eigen(pair.casting.centroids()[i]);
      const Eigen::Vector3d n = pose.linear() * to_eigen(pair.casting.normals()[i]);
      const double a = pair.casting.areas()[i], p = f.pressure[i];
      ++faces, area += a, pa += p * a, psum += p;
      pmax = std::max(pmax, p), dmax = std::max(dmax, f.depth[i]);
      force += -p * a * n;
      moment += (c - to_eigen(cfg.moment_point)).cross(-p * a * n);
      pac += p * a * c;
    }
    REQUIRE(faces > 50);
    CHECK(s.contacting_faces == faces);
    CHECK(s.contact_area == doctest::Approx(area).epsilon(1e-12));
    CHECK((to_eigen(s.force) - force).norm() <= 1e-9 * force.norm());
    CHECK((to_eigen(s.moment) - moment).norm() <= 1e-9 * moment.norm());
    CHECK((to_eigen(s.center_of_pressure) - pac / pa).norm() <= 1e-12);
    CHECK(s.mean_pressure_area_weighted == doctest::Approx(pa / area).epsilon(1e-12));
    CHECK(s.mean_pressure_per_face == doctest::Approx(psum / double(faces)).epsilon(1e-12));
    CHECK(s.max_pressure == pmax);
    CHECK(s.max_depth == dmax);
    CHECK(s.max_depth > 0);
  }
  std::size_t hits = 0;
  for (auto t : f.target_face) hits += t >= 0 ? 1 : 0;
  CHECK(r.faces_with_hit == hits);
}

TEST_CASE("evaluate_batch equals single evaluations, seq and par, with fields and caches") {
  // Two pairs (tibia and patella on the femur) at several poses each: every report of the batch
  // is bit-identical to evaluate(seq, ...) of its job alone, for both policies; fields and caches
  // are the caller's and are filled as by single calls.
  const auto knee = make_synthetic_knee<double>(1.0);
  ContactConfig<double> cfg;
  const auto tf = make_contact_pair(seq, knee.tibia_cartilage, knee.femur_cartilage,
                                    Layer<double>{}, Layer<double>{}, cfg);
  const auto pf = make_contact_pair(seq, knee.patella_cartilage, knee.femur_cartilage,
                                    Layer<double>{}, Layer<double>{}, cfg);
  std::vector<Pose<double>> poses;
  for (int i = 0; i < 6; ++i) {
    Pose<double> p = Pose<double>::Identity();
    p.translate(Eigen::Vector3d(0, 0.0005 * i - 0.001, 0));
    poses.push_back(p);
  }
  std::vector<ContactReport<double>> alone;
  std::vector<ContactFields<double>> alone_fields(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    alone.push_back(evaluate(seq, tf, poses[i], alone_fields[i]));
  auto eq = [](const Vec3<double>& a, const Vec3<double>& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  };
  auto same = [&](const ContactReport<double>& a, const ContactReport<double>& b) {
    return eq(a.total.force, b.total.force) && eq(a.total.moment, b.total.moment) &&
           a.total.contact_area == b.total.contact_area &&
           a.total.contacting_faces == b.total.contacting_faces;
  };
  bool touched = false;
  for (const auto& r : alone) touched = touched || r.total.contacting_faces > 0;
  REQUIRE(touched);
  for (int threads : {1, 3}) {
    std::vector<ContactFields<double>> f;
    const auto r = threads == 1 ? evaluate_batch(seq, tf, poses, &f)
                                : evaluate_batch(ParallelPolicy(unsigned(threads)), tf, poses, &f);
    REQUIRE(r.size() == poses.size());
    REQUIRE(f.size() == poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      CHECK(same(r[i], alone[i]));
      CHECK(f[i].pressure == alone_fields[i].pressure);
    }
  }
  // Mixed pairs with caches: the cache is updated as by a single call with that cache.
  ContactCache tf_cache, pf_cache, tf_ref, pf_ref;
  ContactFields<double> a, b, scratch;
  std::vector<ContactJob<double>> jobs = {{&tf, poses[2], &a, &tf_cache},
                                          {&pf, Pose<double>::Identity(), &b, &pf_cache}};
  const auto r = evaluate_batch(par, jobs);
  CHECK(same(r[0], evaluate(seq, tf, poses[2], scratch, &tf_ref)));
  CHECK(same(r[1], evaluate(seq, pf, Pose<double>::Identity(), scratch, &pf_ref)));
  CHECK(tf_cache.previous_face == tf_ref.previous_face);
  CHECK(pf_cache.previous_face == pf_ref.previous_face);
  jobs[1].pair = nullptr;
  CHECK_THROWS_AS(evaluate_batch(seq, jobs), Error);
}
