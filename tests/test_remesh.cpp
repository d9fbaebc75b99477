// Isotropic remeshing: density reached, shape quality, vertices on the input surface and
// boundary, orientation kept, bad input rejected; the box census against brute force.
#include <doctest/doctest.h>

#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/query/box_census.hpp>
#include <raycontact/remeshing/remesh.hpp>
#include <raycontact/remeshing/subdivide.hpp>

#include "helpers.hpp"

using namespace raycontact;

TEST_CASE(
    "remesh: a flat square to coarser and finer densities keeps plane, outline and orientation") {
  // 20 x 20 mm square at ~2 triangles/mm^2 (diagonals alternate), normals +z.
  const auto square = make_height_field<double>(-0.01, 0.01, -0.01, 0.01, 28, 28,
                                                [](double, double) { return 0.0; });
  for (double density : {0.2, 1.0, 8.0, 30.0}) {
    INFO("density " << density);
    RemeshConfig cfg;
    cfg.density_per_mm2 = density;
    RemeshReport rep;
    const TriangleMesh<double> m = remesh(square, cfg, &rep);
    test::check_clean_mesh(m);
    // Density within 8 % (boundary rows are whole edges; small meshes round more).
    CHECK(std::abs(rep.after.density_per_mm2 / density - 1) < (density < 1 ? 0.15 : 0.08));
    CHECK(rep.after.q_p05 > 0.7);
    // The outline's corners are kept, so the area is exactly the square's.
    CHECK(rep.after.area * 1e6 == doctest::Approx(400).epsilon(1e-9));
    for (const Vec3<double>& v : m.vertices()) {
      CHECK(v.z == 0.0);
      CHECK(std::abs(v.x) <= 0.01 + 1e-15);
      CHECK(std::abs(v.y) <= 0.01 + 1e-15);
    }
    for (const Vec3<double>& n : m.normals()) CHECK(n.z > 0.999999);
  }
}

TEST_CASE("remesh: a sphere cap stays on the input surface") {
  const double r = 0.02;
  const auto cap = make_sphere_cap<double>(r, r, 0.012, 24);  // coarse input: edges ~1 mm
  double sagitta = 0;
  for (const auto& f : cap.faces())
    for (int k = 0; k < 3; ++k) {
      const double e =
          norm(cap.vertices()[f[std::size_t(k)]] - cap.vertices()[f[std::size_t((k + 1) % 3)]]);
      sagitta = std::max(sagitta, e * e / (8 * r));
    }
  RemeshConfig cfg;
  cfg.density_per_mm2 = 10.0;
  RemeshReport rep;
  const TriangleMesh<double> m = remesh(cap, cfg, &rep);
  test::check_clean_mesh(m);
  CHECK(std::abs(rep.after.density_per_mm2 / 10.0 - 1) < 0.08);
  CHECK(rep.after.area * 1e6 == doctest::Approx(rep.before.area * 1e6).epsilon(0.005));
  // Projected onto the input's flat faces: never farther from the sphere than their sagitta.
  for (const Vec3<double>& v : m.vertices()) {
    const double d = norm(v - Vec3<double>{0, 0, r}) - r;
    CHECK(d <= 1e-12);
    CHECK(d >= -sagitta - 1e-9);
  }
  for (std::size_t f = 0; f < m.face_count(); ++f)
    CHECK(m.normals()[f].z < 0);  // outward (down), as the input
}

TEST_CASE("remesh: the real tibial cartilage to the paper's converged density") {
  REQUIRE_KNEE();
  const auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  RemeshConfig cfg;
  cfg.density_per_mm2 = 2.6;
  RemeshReport rep;
  const TriangleMesh<double> m = remesh(tibia, cfg, &rep);
  test::check_clean_mesh(m);
  CHECK(std::abs(rep.after.density_per_mm2 / 2.6 - 1) < 0.05);
  CHECK(rep.after.area * 1e6 == doctest::Approx(rep.before.area * 1e6).epsilon(0.01));
  CHECK(rep.after.q_p05 > 0.8);
  CHECK(diagnose(m).boundary_edges > 100);  // both plateaus keep their outline
}

TEST_CASE("remesh: bad input is rejected with a reason") {
  const auto plate =
      make_height_field<double>(0, 0.01, 0, 0.01, 4, 4, [](double, double) { return 0.0; });
  RemeshConfig cfg;
  cfg.density_per_mm2 = 0;
  CHECK(test::error_of([&] { (void)remesh(plate, cfg); }).find("density") != std::string::npos);
  cfg.density_per_mm2 = std::nan("");
  CHECK(test::error_of([&] { (void)remesh(plate, cfg); }).find("density") != std::string::npos);
  cfg.density_per_mm2 = 1;
  CHECK(test::error_of([&] { (void)remesh(TriangleMesh<double>{}, cfg); }).find("empty") !=
        std::string::npos);
  // One face flipped: inconsistent orientation.
  auto faces = plate.faces();
  std::swap(faces[3][1], faces[3][2]);
  const TriangleMesh<double> flipped(plate.vertices(), faces);
  CHECK(test::error_of([&] { (void)remesh(flipped, cfg); }).find("inconsistently oriented") !=
        std::string::npos);
  // Three faces on one edge: non-manifold.
  auto v = plate.vertices();
  auto f2 = plate.faces();
  v.push_back({0.005, 0.005, 0.004});
  f2.push_back({f2[0][0], f2[0][1], std::uint32_t(v.size() - 1)});
  CHECK(test::error_of([&] {
          (void)remesh(TriangleMesh<double>(v, f2), cfg);
        }).find("non-manifold") != std::string::npos);
}

TEST_CASE("box census: finds every triangle hit; false positives are hit boxes with no hit below") {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto mesh = test::random_surface<double>(seed, 20);
    const auto obb = build<Obb<double>>(seq, mesh, BuildConfig{});
    const auto aabb = build<Aabb<double>>(seq, mesh, BuildConfig{});
    std::mt19937 rng(seed);
    for (int i = 0; i < 200; ++i) {
      const Ray<double> ray = test::random_ray<double>(rng);
      std::uint64_t want = 0;  // brute force: triangles hit in the window
      for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        RayHit<double> h = RayHit<double>::none();
        want +=
            detail::improve(mesh.triangle(f), ray, -0.01, 0.01, std::int32_t(f), QueryOptions{}, h);
      }
      for (const BoxCensus& c :
           {box_census(obb.view(), ray, -0.01, 0.01), box_census(aabb.view(), ray, -0.01, 0.01)}) {
        CHECK(c.triangles_hit == want);
        CHECK(c.false_positives <= c.boxes_hit);
        if (want == 0) CHECK(c.false_positives == c.boxes_hit);
        // A hit triangle makes its leaf and every ancestor a true positive: at least one per level.
        if (want > 0) CHECK(c.boxes_hit - c.false_positives >= 1);
      }
    }
  }
}

TEST_CASE("midpoint subdivision: 4x faces, the same surface, area and orientation") {
  const auto cap = make_sphere_cap<double>(0.02, 0.02, 0.012, 8);
  const auto s1 = subdivide_midpoint(cap);
  const auto s2 = subdivide_midpoint(s1);
  CHECK(s1.face_count() == 4 * cap.face_count());
  CHECK(s2.face_count() == 16 * cap.face_count());
  test::check_clean_mesh(s2);
  CHECK(diagnose(s2).boundary_edges == 4 * diagnose(cap).boundary_edges);
  const MeshDiagnostics q0 = diagnose(cap), q2 = diagnose(s2);
  CHECK(q2.area * 1e6 ==
        doctest::Approx(q0.area * 1e6).epsilon(1e-12));  // flat pieces: area unchanged
  CHECK(q2.density_per_mm2 == doctest::Approx(16 * q0.density_per_mm2).epsilon(1e-12));
  for (std::size_t f = 0; f < s2.face_count(); ++f) CHECK(s2.normals()[f].z < 0);
  for (std::size_t i = 0; i < cap.vertex_count(); ++i)
    CHECK(s2.vertices()[i].x == cap.vertices()[i].x);  // input vertices first
}
