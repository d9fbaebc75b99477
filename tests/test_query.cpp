#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <set>

#include "helpers.hpp"

using namespace raycontact;

namespace {

template <class BV, class T>
void check_tree_invariants(const Tree<BV>& tree, const TriangleMesh<T>& mesh) {
  REQUIRE(tree.face_ids.size() == mesh.face_count());
  std::set<std::uint32_t> ids(tree.face_ids.begin(), tree.face_ids.end());
  CHECK(ids.size() == mesh.face_count());  // a permutation
  std::size_t leaf_faces = 0;
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const Node<BV>& nd = tree.nodes[i];
    if (!nd.is_leaf()) {
      REQUIRE(nd.index > i + 1);
      REQUIRE(nd.index < tree.nodes.size());
      continue;
    }
    leaf_faces += nd.count;
    for (std::uint32_t k = nd.index; k < nd.index + nd.count; ++k)
      for (std::uint32_t vi : mesh.faces()[tree.face_ids[k]]) {
        const Vec3<T>& v = mesh.vertices()[vi];
        if constexpr (std::is_same_v<BV, Obb<T>>) {
          for (int a = 0; a < 3; ++a) CHECK(std::abs(dot(nd.bv.axis[a], v - nd.bv.center)) <= nd.bv.half[a]);
        } else {
          for (int a = 0; a < 3; ++a) CHECK((v[a] >= nd.bv.lo[a] && v[a] <= nd.bv.hi[a]));
        }
      }
  }
  CHECK(leaf_faces == mesh.face_count());
}

template <class T>
void check_wide_invariants(const WideTree<T>& tree, const TriangleMesh<T>& mesh) {
  std::size_t leaf_faces = 0;
  for (const WideNode& n : tree.nodes)
    for (int i = 0; i < 4; ++i) {
      if (n.count[i] == 0) {
        if (n.child[i] != UINT32_MAX) REQUIRE(n.child[i] < tree.nodes.size());
        continue;
      }
      leaf_faces += n.count[i];
      for (std::uint32_t k = n.child[i]; k < n.child[i] + n.count[i]; ++k)
        for (std::uint32_t vi : mesh.faces()[tree.face_ids[k]])
          for (int a = 0; a < 3; ++a) {  // the float box contains the exact vertex
            CHECK(double(n.lo[a][i]) <= double(mesh.vertices()[vi][a]));
            CHECK(double(n.hi[a][i]) >= double(mesh.vertices()[vi][a]));
          }
    }
  CHECK(leaf_faces == mesh.face_count());
}

template <class BV, class T>
void compare_with_brute_force(const TriangleMesh<T>& mesh, unsigned seed, const BuildConfig& cfg, int rays) {
  const Tree<BV> tree = build<BV>(mesh, cfg);
  check_tree_invariants(tree, mesh);
  const WideTree<T> wide = collapse_to_wide(tree);
  check_wide_invariants(wide, mesh);
  std::vector<Ray<T>> batch;
  std::vector<RayHit<T>> expected;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray<T> ray = test::random_ray<T>(rng);
    const T lo = T(-0.05 * u(rng)), hi = T(0.05 * u(rng));
    for (bool facing : {false, true}) {
      const QueryOptions opt{facing};
      QueryStats stats;
      const RayHit<T> a = nearest_hit(tree.view(), ray, lo, hi, opt, RayHit<T>::none(), &stats);
      const RayHit<T> b = nearest_hit_brute_force(mesh, ray, lo, hi, opt);
      REQUIRE(a.face == b.face);  // the same triangle routine and order: exactly equal
      const RayHit<T> w = nearest_hit(wide.view(), ray, lo, hi, opt);
      REQUIRE(w.face == b.face);  // float boxes, tested conservatively: still exact
      if (w.valid()) CHECK(w.t == b.t);
      if (a.valid()) {
        CHECK(a.t == b.t);
        ++hits;
        // Seeding with any valid hit of the same ray (here: the answer itself) changes nothing.
        const RayHit<T> s = nearest_hit(tree.view(), ray, lo, hi, opt, a);
        CHECK(s.face == a.face);
      }
      CHECK(stats.boxes_tested >= stats.boxes_hit);
    }
  }
  CHECK(hits > rays / 20);  // the test must exercise hits, not just misses
  // Interleaved batch traversal returns, ray for ray, what the single-ray query returns.
  std::mt19937 rng2(seed + 99);
  for (int i = 0; i < rays; ++i) {
    batch.push_back(test::random_ray<T>(rng2));
    expected.push_back(nearest_hit_brute_force(mesh, batch.back(), T(-0.03), T(0.03)));
  }
  std::vector<RayHit<T>> got(batch.size());
  nearest_hits<T, 4>(wide.view(), batch.data(), batch.size(), T(-0.03), T(0.03), nullptr, got.data());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    REQUIRE(got[i].face == expected[i].face);
    if (got[i].valid()) CHECK(got[i].t == expected[i].t);
  }
}

}  // namespace

TEST_CASE_TEMPLATE("tree nearest hit equals brute force: random surfaces and soups, OBB and AABB", T, float, double) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto surface = test::random_surface<T>(seed);
    const auto soup = test::random_soup<T>(seed, 600);
    for (std::uint32_t leaf : {1u, 4u}) {
      BuildConfig cfg;
      cfg.leaf_size = leaf;
      compare_with_brute_force<Obb<T>>(surface, seed, cfg, 400);
      compare_with_brute_force<Aabb<T>>(surface, seed + 10, cfg, 400);
      compare_with_brute_force<Obb<T>>(soup, seed + 20, cfg, 400);
      compare_with_brute_force<Aabb<T>>(soup, seed + 30, cfg, 400);
    }
  }
}

TEST_CASE_TEMPLATE("axis-parallel rays through vertices and edges of an axis-aligned grid", T, float, double) {
  // Rays along z exactly through grid vertices and edge midpoints hit several faces at the same
  // t: the answer must be the lowest face index, as brute force says.
  const auto plate = make_height_field<T>(T(0), T(0.01), T(0), T(0.01), 10, 10, [](T, T) { return T(0); });
  for (const auto& tree_cfg : {BuildConfig{}, BuildConfig{3, 32, 4096}}) {
    const auto obb = build<Obb<T>>(plate, tree_cfg);
    const auto aabb = build<Aabb<T>>(plate, tree_cfg);
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j <= 20; ++j) {
        const Ray<T> ray{{T(0.0005) * T(i), T(0.0005) * T(j), T(0.001)}, {T(0), T(0), T(-1)}};
        const RayHit<T> b = nearest_hit_brute_force(plate, ray, T(-1), T(1));
        REQUIRE(b.valid());
        CHECK(nearest_hit(obb.view(), ray, T(-1), T(1)).face == b.face);
        CHECK(nearest_hit(aabb.view(), ray, T(-1), T(1)).face == b.face);
        CHECK(nearest_hit(collapse_to_wide(obb).view(), ray, T(-1), T(1)).face == b.face);
      }
  }
}

TEST_CASE_TEMPLATE("degenerate queries: empty tree, NaN ray, empty window", T, float, double) {
  const Tree<Obb<T>> empty = build<Obb<T>>(TriangleMesh<T>{});
  CHECK(empty.empty());
  const Ray<T> ray{{T(0), T(0), T(1)}, {T(0), T(0), T(-1)}};
  CHECK_FALSE(nearest_hit(empty.view(), ray, T(-1), T(1)).valid());
  CHECK_FALSE(nearest_hit(collapse_to_wide(empty).view(), ray, T(-1), T(1)).valid());
  const auto plate = make_height_field<T>(T(-1), T(1), T(-1), T(1), 4, 4, [](T, T) { return T(0); });
  const auto tree = build<Obb<T>>(plate);
  CHECK(nearest_hit(tree.view(), ray, T(-2), T(2)).valid());
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_FALSE(nearest_hit(tree.view(), Ray<T>{{nan, T(0), T(1)}, {T(0), T(0), T(-1)}}, T(-2), T(2)).valid());
  CHECK_FALSE(nearest_hit(tree.view(), ray, T(2), T(-2)).valid());
  CHECK_FALSE(nearest_hit(tree.view(), ray, T(-0.5), T(0.5)).valid());  // plane at t = 1
  const auto wide = build_wide(seq, plate);
  CHECK(nearest_hit(wide.view(), ray, T(-2), T(2)).valid());
  CHECK_FALSE(nearest_hit(wide.view(), Ray<T>{{nan, T(0), T(1)}, {T(0), T(0), T(-1)}}, T(-2), T(2)).valid());
  CHECK_FALSE(nearest_hit(wide.view(), ray, T(-0.5), T(0.5)).valid());
  // A single-triangle mesh: the root is one leaf lane.
  const TriangleMesh<T> one({{T(-1), T(-1), T(0)}, {T(1), T(-1), T(0)}, {T(0), T(1), T(0)}}, {{0, 1, 2}});
  CHECK(nearest_hit(build_wide(seq, one).view(), ray, T(-2), T(2)).face == 0);
}

TEST_CASE_TEMPLATE("parallel build is identical to the sequential build", T, float, double) {
  const auto mesh = test::random_surface<T>(5, 120);  // 28,800 faces: several spawned subtrees
  BuildConfig cfg;
  cfg.parallel_grain = 1000;
  const auto a = build<Obb<T>>(seq, mesh, cfg);
  const auto b = build<Obb<T>>(ParallelPolicy{4, 64}, mesh, cfg);
  REQUIRE(a.nodes.size() == b.nodes.size());
  CHECK(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(a.nodes[0])) == 0);
  CHECK(a.face_ids == b.face_ids);
  CHECK(a.depth == b.depth);
  const auto c = build<Aabb<T>>(seq, mesh, cfg);
  const auto d = build<Aabb<T>>(ParallelPolicy{3, 64}, mesh, cfg);
  REQUIRE(c.nodes.size() == d.nodes.size());
  CHECK(std::memcmp(c.nodes.data(), d.nodes.data(), c.nodes.size() * sizeof(c.nodes[0])) == 0);
}

TEST_CASE("real knee: tibia casting rays against the femur tree equal brute force") {
  if (!test::have_knee()) {
    MESSAGE("skipped: knee data not found at " << test::knee_dir());
    return;
  }
  const auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  const auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  CHECK(femur.face_count() == 29782);
  CHECK(tibia.face_count() == 8602);
  const auto tree = build<Obb<double>>(femur);
  const auto wide = build_wide(seq, femur);
  const auto ftree = build<Obb<float>>(read_stl<float>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl"));
  int hits = 0;
  for (std::size_t f = 0; f < tibia.face_count(); f += 23) {
    const Ray<double> ray{tibia.centroids()[f], tibia.normals()[f]};
    const RayHit<double> a = nearest_hit(tree.view(), ray, -0.01, 0.01);
    const RayHit<double> b = nearest_hit_brute_force(femur, ray, -0.01, 0.01);
    REQUIRE(a.face == b.face);
    REQUIRE(nearest_hit(wide.view(), ray, -0.01, 0.01).face == b.face);
    if (a.valid()) {
      ++hits;
      CHECK(a.t == b.t);
      // float agrees on hit/miss and distance except at rays grazing an edge (2 um tolerance).
      const RayHit<float> c = nearest_hit(ftree.view(), Ray<float>{cast<float>(ray.origin), cast<float>(ray.dir)}, -0.01f, 0.01f);
      if (c.valid()) CHECK(std::abs(double(c.t) - a.t) < 2e-6);
    }
  }
  CHECK(hits > 50);
}
