// Packet queries (query/nearest_hit_packet.hpp) and the SIMD paths (execution/simd.hpp): the
// degenerate packets, the real knee's coherent rays, and evaluate's bit-identity across paths and
// casting orders. The random-ray comparisons with brute force are in test_query.cpp.
#include <doctest/doctest.h>

#include <cstring>
#include <numeric>

#include "helpers.hpp"

using namespace raycontact;

TEST_CASE("SIMD paths: names, detection, refusals") {
  const SimdPath d = detected_simd_path();
  CHECK(parse_simd_path("auto") == d);
  CHECK(parse_simd_path("sse2") == SimdPath::generic);
  CHECK_THROWS_WITH_AS((void)parse_simd_path("avx9"),
                       "unknown SIMD path 'avx9' (use sse2, avx2, avx512 or auto)", Error);
  if (d != SimdPath::avx512) {
    CHECK_THROWS_AS((void)parse_simd_path("avx512"), Error);
    CHECK_THROWS_AS(set_simd_path(SimdPath::avx512), Error);
  }
  MESSAGE("this CPU runs the " << simd_path_name(d) << " path");
}

TEST_CASE_TEMPLATE("degenerate packets: empty tree, NaN rays among good ones, empty windows", T,
                   float, double) {
  const auto plate =
      make_height_field<T>(T(-1), T(1), T(-1), T(1), 8, 8, [](T, T) { return T(0); });
  const auto wide = build_wide(seq, plate);
  const auto empty = build_wide(seq, TriangleMesh<T>{});
  const T nan = std::numeric_limits<T>::quiet_NaN();
  std::vector<Ray<T>> rays;
  for (int i = 0; i < 11; ++i)
    rays.push_back({{T(-0.9) + T(0.17) * T(i), T(0.1), T(1)}, {T(0), T(0), T(-1)}});
  rays[3].origin.x = nan;          // a NaN ray inside a packet hits nothing
  rays[5].dir = {T(0), T(0), nan};  // so does a NaN direction
  rays[8].origin.x = T(5);         // outside the plate: a miss
  for (SimdPath path : test::simd_paths()) {
    CAPTURE(std::string(simd_path_name(path)));
    std::vector<RayHit<T>> got(rays.size());
    nearest_hits_packet<T>(wide.view(), rays.data(), rays.size(), T(-2), T(2), nullptr, got.data(),
                           {}, nullptr, path);
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const RayHit<T> b = nearest_hit_brute_force(plate, rays[i], T(-2), T(2));
      CHECK(got[i].face == b.face);
      CHECK(got[i].valid() == (i != 3 && i != 5 && i != 8));
    }
    // an empty window, a window that stops before the plate (at t = 1), an unbounded window
    nearest_hits_packet<T>(wide.view(), rays.data(), rays.size(), T(2), T(-2), nullptr, got.data(),
                           {}, nullptr, path);
    for (const RayHit<T>& h : got) CHECK_FALSE(h.valid());
    nearest_hits_packet<T>(wide.view(), rays.data(), rays.size(), T(-0.5), T(0.5), nullptr,
                           got.data(), {}, nullptr, path);
    for (const RayHit<T>& h : got) CHECK_FALSE(h.valid());
    nearest_hits_packet<T>(wide.view(), rays.data(), rays.size(), -infinity<T>(), infinity<T>(),
                           nullptr, got.data(), {}, nullptr, path);
    for (std::size_t i = 0; i < rays.size(); ++i)
      CHECK(got[i].face == nearest_hit_brute_force(plate, rays[i], -infinity<T>(), infinity<T>()).face);
    nearest_hits_packet<T>(empty.view(), rays.data(), rays.size(), T(-2), T(2), nullptr,
                           got.data(), {}, nullptr, path);
    for (const RayHit<T>& h : got) CHECK_FALSE(h.valid());
    nearest_hits_packet<T>(wide.view(), rays.data(), 0, T(-2), T(2), nullptr, got.data(), {},
                           nullptr, path);  // no rays: nothing to do
  }
}

namespace {
/// Reorders rays by the Morton order of their origins (as evaluate orders the casting faces).
void in_morton_order(std::vector<Ray<double>>& rays) {
  std::vector<Vec3<double>> o;
  for (const auto& r : rays) o.push_back(r.origin);
  const std::vector<std::uint32_t> order = morton_order(o);
  std::vector<Ray<double>> sorted;
  for (std::uint32_t i : order) sorted.push_back(rays[i]);
  rays = sorted;
}
}  // namespace

TEST_CASE("real knee: packets of the tibia's and patella's rays equal the single-ray walk") {
  REQUIRE_KNEE();
  const auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  const auto wide = build_wide(seq, femur);
  for (const char* name : {"tibia", "patella"}) {
    const auto cast =
        read_stl<double>(test::knee_dir() + "/lenhart2015-R-" + name + "-cartilage.stl");
    const Vec3<double> shift = std::string(name) == "patella" ? Vec3<double>{0.053, 0.005, 0.004}
                                                               : Vec3<double>{0, 0, 0};
    std::vector<Ray<double>> rays;
    for (std::size_t f = 0; f < cast.face_count(); ++f)
      rays.push_back({cast.centroids()[f] + shift, cast.normals()[f]});
    for (bool morton : {false, true}) {
      if (morton) in_morton_order(rays);
      std::vector<RayHit<double>> ref(rays.size()), got(rays.size());
      std::size_t hits = 0;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        ref[i] = nearest_hit(wide.view(), rays[i], -0.01, 0.01);
        hits += ref[i].valid();
      }
      CHECK(hits > rays.size() / 4);
      for (SimdPath path : test::simd_paths()) {
        nearest_hits_packet<double>(wide.view(), rays.data(), rays.size(), -0.01, 0.01, nullptr,
                                    got.data(), {}, nullptr, path);
        std::size_t bad = 0;
        for (std::size_t i = 0; i < rays.size(); ++i)
          bad += got[i].face != ref[i].face || (ref[i].valid() && got[i].t != ref[i].t);
        CAPTURE(name);
        CAPTURE(std::string(simd_path_name(path)));
        CHECK(bad == 0);
      }
    }
  }
}

TEST_CASE("evaluate: identical on every SIMD path and in every casting order") {
  REQUIRE_KNEE();
  auto pair = make_contact_pair(
      seq, read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl"),
      read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl"),
      Layer<double>{}, Layer<double>{});
  REQUIRE(pair.casting_order.size() == pair.casting.face_count());
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0.0003, 0.0015, -0.0002));  // the tibia up into the femur
  pose.rotate(Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.2, 0.3, 1).normalized()));
  test::SimdPathGuard guard;
  ContactFields<double> ref_fields;
  set_simd_path(SimdPath::generic);
  const ContactReport<double> ref = evaluate(pair, pose, ref_fields);
  REQUIRE(ref.total.contacting_faces > 100);
  auto same = [&](const ContactReport<double>& r, const ContactFields<double>& f) {
    CHECK(std::memcmp(&r.total.force, &ref.total.force, sizeof ref.total.force) == 0);
    CHECK(r.total.contacting_faces == ref.total.contacting_faces);
    CHECK(f.target_face == ref_fields.target_face);
    CHECK(f.pressure == ref_fields.pressure);
    CHECK(f.depth == ref_fields.depth);
  };
  for (SimdPath path : test::simd_paths()) {
    set_simd_path(path);
    CAPTURE(std::string(simd_path_name(path)));
    ContactFields<double> f;
    ContactCache cache;
    same(evaluate(pair, pose, f), f);
    same(evaluate(pair, pose, f, &cache), f);  // a cold cache
    same(evaluate(pair, pose, f, &cache), f);  // seeded by the previous evaluation
    same(evaluate(par, pair, pose, f), f);
  }
  auto file_order = pair;
  file_order.casting_order.clear();
  auto reversed = pair;
  std::iota(reversed.casting_order.rbegin(), reversed.casting_order.rend(), 0u);
  for (const auto* p : {&file_order, &reversed}) {
    ContactFields<double> f;
    same(evaluate(*p, pose, f), f);
  }
  auto broken = pair;
  broken.casting_order[1] = broken.casting_order[0];
  CHECK_THROWS_AS(validate(broken), Error);
  broken.casting_order.pop_back();
  CHECK_THROWS_AS(validate(broken), Error);
}
