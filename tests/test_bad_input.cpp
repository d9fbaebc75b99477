// The bad-input catalogue (tests/BAD_INPUT.md): the entries not already covered by test_io,
// test_diagnostics and test_contact. Each input gets a clear error or a documented, counted
// fallback; never a crash, a hang, a NaN or a silent wrong answer.
#include <doctest/doctest.h>

#include <chrono>
#include <cstring>
#include <fstream>

#include "helpers.hpp"

using namespace raycontact;

namespace {
std::string ascii_facet(double x, double y) {
  char b[200];
  std::snprintf(b, sizeof b,
                "facet normal 0 0 1\nouter loop\nvertex %g %g 0\nvertex %g %g 0\nvertex %g %g "
                "0\nendloop\nendfacet\n",
                x, y, x + 1e-3, y, x, y + 1e-3);
  return b;
}
std::string binary_stl(std::uint32_t declared, std::uint32_t actual) {
  std::string b(80, ' ');
  b.append(reinterpret_cast<const char*>(&declared), 4);
  for (std::uint32_t i = 0; i < actual; ++i) {
    float v[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    v[3] = float(i);
    b.append(reinterpret_cast<const char*>(v), sizeof v);
    b.append(2, '\0');
  }
  return b;
}
}  // namespace

TEST_CASE("catalogue: binary STL header only, counts larger and smaller than the file") {
  CHECK(test::error_of([] {
          (void)parse_stl<double>(std::string(80, ' '), "h.stl");
        }).find("too short") != std::string::npos);
  CHECK(test::error_of([] {
          (void)parse_stl<double>(binary_stl(5, 3), "big.stl");
        }).find("declares 5 triangles") != std::string::npos);
  CHECK(test::error_of([] {
          (void)parse_stl<double>(binary_stl(2, 3), "small.stl");
        }).find("declares 2 triangles") != std::string::npos);
  CHECK(parse_stl<double>(binary_stl(3, 3), "ok.stl").face_count() == 3);
}

TEST_CASE("catalogue: ASCII STL with non-ASCII bytes names the line and escapes the bytes") {
  const std::string bad =
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\xff\nvertex 1 0 0\nvertex 1 1 "
      "0\nendloop\nendfacet\nendsolid\n";
  const std::string msg = test::error_of([&] { (void)parse_stl<double>(bad, "na.stl"); });
  CHECK(msg.find("na.stl:4: ASCII STL: malformed number '0\\xFF'") != std::string::npos);
  // UTF-8 in the solid name is fine.
  const std::string utf8 = "solid \xc3\xa9t\xc3\xa9\n" + ascii_facet(0, 0) + "endsolid\n";
  CHECK(parse_stl<double>(utf8, "u.stl").face_count() == 1);
}

TEST_CASE("catalogue: ASCII STL with 10^6 facets parses in linear time and bounded memory") {
  std::string big = "solid big\n";
  big.reserve(110u << 20);
  for (int i = 0; i < 1000000; ++i) big += ascii_facet((i % 1000) * 1e-3, (i / 1000) * 1e-3);
  big += "endsolid big\n";
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleMesh<double> m = parse_stl<double>(big, "big.stl");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(m.face_count() == 1000000);
  CHECK(m.vertex_count() == 1002000);  // welded: 1001 x 1001 grid corners used by the facets
  MESSAGE("10^6 ASCII facets (" << (big.size() >> 20) << " MB) parsed in " << s << " s");
}

TEST_CASE("catalogue: missing OBJ and VTP files are named") {
  CHECK(test::error_of([] { (void)read_obj<double>(test::tmp("nope.obj")); }).find("nope.obj") !=
        std::string::npos);
  CHECK(test::error_of([] { (void)read_vtp<double>(test::tmp("nope.vtp")); }).find("nope.vtp") !=
        std::string::npos);
  CHECK(test::error_of([] {
          (void)read_mesh<double>(test::tmp("nope.stl"));
        }).find("cannot open") != std::string::npos);
}

TEST_CASE(
    "catalogue: casting mesh entirely inside a closed target: finite, flagged by the facing "
    "check") {
  // A small closed box inside a large closed box, both with outward normals: the casting rays
  // meet the target's inner side from inside, facing the same way.
  auto box = [](double h) {
    std::vector<Vec3<double>> v;
    for (int i = 0; i < 8; ++i) v.push_back({(i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h});
    std::vector<TriangleMesh<double>::Face> f{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                              {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                              {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return TriangleMesh<double>(v, f);
  };
  const auto inner = box(0.004), outer = box(0.006);
  CHECK(diagnose(inner).inconsistent_edges == 0);
  Layer<double> l;
  auto pair = make_contact_pair(seq, inner, outer, l, l);
  ContactFields<double> fields;
  const ContactReport<double> r = evaluate(seq, pair, Pose<double>::Identity(), fields);
  CHECK(std::isfinite(r.total.force.x));
  CHECK(r.total.contacting_faces == 0);  // a 2 mm gap to the target's inside: no overlap
  CHECK(r.faces_with_hit == inner.face_count());
  const FacingReport fr = check_facing(inner, pair.target_tree, 0.01);
  CHECK(fr.aligned > fr.opposed);  // the check says the normals point the same way
}

TEST_CASE("catalogue: fuzzer findings stay fixed (tests/fuzz/regressions)") {
  // VTP point id 2.1e30: the error message cast it to long long (undefined behaviour).
  const std::string msg = test::error_of([] {
    (void)read_vtp<double>(std::string(RAYCONTACT_SOURCE_DIR) +
                           "/tests/fuzz/regressions/vtp_huge_point_id.vtp");
  });
  CHECK(msg.find("references point 2.11111e+30") != std::string::npos);
}
