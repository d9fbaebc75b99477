#include <doctest/doctest.h>

#include "helpers.hpp"

using namespace raycontact;

TEST_CASE("diagnostics: counts, density, boundary, orientation, non-manifold, duplicates, units") {
  // 10 x 10 cells over 10 mm x 10 mm: 200 faces on 100 mm^2.
  auto plate =
      make_height_field<double>(0, 0.01, 0, 0.01, 10, 10, [](double, double) { return 0.0; });
  MeshDiagnostics d = diagnose(plate);
  CHECK(d.faces == 200);
  CHECK(d.vertices == 121);
  CHECK(d.area == doctest::Approx(1e-4));
  CHECK(d.density_per_mm2 == doctest::Approx(2.0));
  CHECK(d.boundary_edges == 40);
  CHECK(d.non_manifold_edges == 0);
  CHECK(d.inconsistent_edges == 0);
  CHECK(d.edge_min == doctest::Approx(0.001));
  CHECK(d.edge_max == doctest::Approx(0.001 * std::sqrt(2.0)));
  CHECK(d.warnings.empty());

  auto faces = plate.faces();
  std::swap(faces[57][1],
            faces[57][2]);     // one face flipped: its 3 edges now disagree with neighbours
  faces.push_back(faces[10]);  // duplicate
  faces.push_back({faces[20][0], faces[20][1], 120});  // a third face on an interior edge
  faces.push_back({0, 0, 1});                          // zero area
  const TriangleMesh<double> bad(plate.vertices(), faces);
  d = diagnose(bad);
  CHECK(d.inconsistent_edges >= 3);
  CHECK(d.duplicate_faces == 1);
  CHECK(d.non_manifold_edges >= 1);
  CHECK(d.degenerate_faces == 1);
  CHECK_FALSE(d.warnings.empty());

  auto mm = plate;
  mm.scale(1000.0);  // a millimetre mesh read as metres: 10 m wide
  d = diagnose(mm);
  REQUIRE_FALSE(d.warnings.empty());
  CHECK(d.warnings[0].find("millimetres read as metres") != std::string::npos);
  CHECK(d.density_per_mm2 == doctest::Approx(2e-6));
}

TEST_CASE("facing check: opposed outward normals, and a flipped mesh detected") {
  // Casting plate at z = 0 with normals +z; target plate 1 mm above with normals -z (outward,
  // facing the casting plate), then the same target flipped.
  const auto casting =
      make_height_field<double>(0, 0.01, 0, 0.01, 10, 10, [](double, double) { return 0.0; });
  auto target = make_height_field<double>(
      -0.002, 0.012, -0.002, 0.012, 14, 14, [](double, double) { return 0.001; }, true);
  FacingReport r = check_facing(casting, build_wide(seq, target), 0.01);
  CHECK(r.faces_with_hit == casting.face_count());
  CHECK(r.opposed == casting.face_count());
  CHECK(r.aligned == 0);
  CHECK(r.hits_in_front == casting.face_count());  // a 1 mm gap along +normal
  target.flip_orientation();
  r = check_facing(casting, build<Obb<double>>(target), 0.01);
  CHECK(r.aligned == casting.face_count());
  CHECK(r.opposed == 0);
  // Out of reach: nothing within 0.5 mm.
  CHECK(check_facing(casting, build_wide(seq, target), 0.0005).faces_with_hit == 0);
}
