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
          for (int a = 0; a < 3; ++a)
            CHECK(std::abs(dot(nd.bv.axis[a], v - nd.bv.center)) <= nd.bv.half[a]);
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
  std::set<std::int32_t> seen;
  for (const WideNode& n : tree.nodes)
    for (int i = 0; i < 4; ++i) {
      if (n.count[i] == 0) {
        if (n.child[i] != UINT32_MAX) REQUIRE(n.child[i] < tree.nodes.size());
        continue;
      }
      leaf_faces += n.count[i];
      // the lane's blocks hold its triangles, four per block, each face once
      std::uint32_t in_blocks = 0;
      for (std::uint32_t b = n.child[i]; in_blocks < n.count[i]; ++b) {
        REQUIRE(b < tree.blocks.size());
        const LeafBlock<T>& blk = tree.blocks[b];
        REQUIRE(blk.count >= 1);
        REQUIRE(blk.count <= 4);
        for (std::uint32_t k = 0; k < blk.count; ++k) {
          REQUIRE(blk.face[k] >= 0);
          REQUIRE(std::size_t(blk.face[k]) < mesh.face_count());
          CHECK(seen.insert(blk.face[k]).second);
          const auto& f = mesh.faces()[std::size_t(blk.face[k])];
          const TriangleEdges<T> exact = mesh.triangle(std::size_t(blk.face[k]));
          const TriangleEdges<T> copy = triangle_of(tree.view(), std::uint32_t(blk.face[k]));
          for (int a = 0; a < 3; ++a) {
            CHECK(copy.v0[a] == exact.v0[a]);  // the exact test's copy
            CHECK(copy.e1[a] == exact.e1[a]);
            CHECK(copy.e2[a] == exact.e2[a]);
            CHECK(blk.v0[a][k] == float(exact.v0[a]));  // the pre-test's float copy
            CHECK(blk.e1[a][k] == float(exact.e1[a]));
            CHECK(blk.e2[a][k] == float(exact.e2[a]));
            for (std::uint32_t vi : f) {  // the float box contains the exact vertex
              CHECK(double(n.lo[a][i]) <= double(mesh.vertices()[vi][a]));
              CHECK(double(n.hi[a][i]) >= double(mesh.vertices()[vi][a]));
            }
          }
        }
        in_blocks += blk.count;
      }
      CHECK(in_blocks == n.count[i]);
    }
  CHECK(leaf_faces == mesh.face_count());
}

template <class BV, class T>
void compare_with_brute_force(const TriangleMesh<T>& mesh, unsigned seed, const BuildConfig& cfg,
                              int rays) {
  const Tree<BV> tree = build<BV>(mesh, cfg);
  check_tree_invariants(tree, mesh);
  const WideTree<T> wide = collapse_to_wide(tree, mesh);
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
  nearest_hits<T, 4>(wide.view(), batch.data(), batch.size(), T(-0.03), T(0.03), nullptr,
                     got.data());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    REQUIRE(got[i].face == expected[i].face);
    if (got[i].valid()) CHECK(got[i].t == expected[i].t);
  }
  // Packets (these random rays are incoherent: the hard case for lanes that share a walk) on every
  // SIMD path, 8 and 16 lanes, unseeded and seeded (every third ray with its own answer), and a
  // count that leaves the last packet partly empty.
  std::vector<RayHit<T>> seeds(batch.size(), RayHit<T>::none());
  for (std::size_t i = 0; i < batch.size(); i += 3) seeds[i] = expected[i];
  const std::size_t n = batch.size() - 3;
  for (SimdPath path : test::simd_paths())
    for (bool seeded : {false, true})
      for (int lanes : {8, 16}) {
        std::fill(got.begin(), got.end(), RayHit<T>::none());
        QueryStats stats;
        if (lanes == 8)
          nearest_hits_packet<T, 8>(wide.view(), batch.data(), n, T(-0.03), T(0.03),
                                    seeded ? seeds.data() : nullptr, got.data(), {}, &stats, path);
        else
          nearest_hits_packet<T, 16>(wide.view(), batch.data(), n, T(-0.03), T(0.03),
                                     seeded ? seeds.data() : nullptr, got.data(), {}, &stats, path);
        CAPTURE(std::string(simd_path_name(path)));
        CAPTURE(lanes);
        for (std::size_t i = 0; i < n; ++i) {
          REQUIRE(got[i].face == expected[i].face);
          if (got[i].valid()) CHECK(got[i].t == expected[i].t);
        }
        CHECK(got[n].face == -1);  // rays past n are not written
        CHECK(stats.boxes_tested >= stats.boxes_hit);
      }
  // The facing filter through packets.
  std::vector<RayHit<T>> facing(batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i)
    facing[i] = nearest_hit_brute_force(mesh, batch[i], T(-0.03), T(0.03), QueryOptions{true});
  for (SimdPath path : test::simd_paths()) {
    nearest_hits_packet<T>(wide.view(), batch.data(), batch.size(), T(-0.03), T(0.03), nullptr,
                           got.data(), QueryOptions{true}, nullptr, path);
    for (std::size_t i = 0; i < batch.size(); ++i) REQUIRE(got[i].face == facing[i].face);
  }
}

}  // namespace

TEST_CASE_TEMPLATE("tree nearest hit equals brute force: random surfaces and soups, OBB and AABB",
                   T, float, double) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto surface = test::random_surface<T>(seed);
    const auto soup = test::random_soup<T>(seed, 600);
    for (std::uint32_t leaf : {1u, 4u, 7u}) {  // 7: leaves of two blocks, the second partly used
      BuildConfig cfg;
      cfg.leaf_size = leaf;
      compare_with_brute_force<Obb<T>>(surface, seed, cfg, 400);
      compare_with_brute_force<Aabb<T>>(surface, seed + 10, cfg, 400);
      compare_with_brute_force<Obb<T>>(soup, seed + 20, cfg, 400);
      compare_with_brute_force<Aabb<T>>(soup, seed + 30, cfg, 400);
      cfg.split = SplitRule::sah;  // the wide tree's default build
      compare_with_brute_force<Aabb<T>>(surface, seed + 40, cfg, 400);
      compare_with_brute_force<Aabb<T>>(soup, seed + 50, cfg, 400);
    }
  }
  BuildConfig sah_obb;
  sah_obb.split = SplitRule::sah;
  CHECK_THROWS_WITH_AS((void)build<Obb<T>>(test::random_soup<T>(1, 10), sah_obb),
                       "SplitRule::sah is for AABB trees only", Error);
}

TEST_CASE_TEMPLATE("axis-parallel rays through vertices and edges of an axis-aligned grid", T,
                   float, double) {
  // Rays along z exactly through grid vertices and edge midpoints hit several faces at the same
  // t: the answer must be the lowest face index, as brute force says.
  const auto plate =
      make_height_field<T>(T(0), T(0.01), T(0), T(0.01), 10, 10, [](T, T) { return T(0); });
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
        CHECK(nearest_hit(collapse_to_wide(obb, plate).view(), ray, T(-1), T(1)).face == b.face);
      }
  }
}

TEST_CASE_TEMPLATE("degenerate queries: empty tree, NaN ray, empty window", T, float, double) {
  const Tree<Obb<T>> empty = build<Obb<T>>(TriangleMesh<T>{});
  CHECK(empty.empty());
  const Ray<T> ray{{T(0), T(0), T(1)}, {T(0), T(0), T(-1)}};
  CHECK_FALSE(nearest_hit(empty.view(), ray, T(-1), T(1)).valid());
  CHECK_FALSE(
      nearest_hit(collapse_to_wide(empty, TriangleMesh<T>{}).view(), ray, T(-1), T(1)).valid());
  const auto plate =
      make_height_field<T>(T(-1), T(1), T(-1), T(1), 4, 4, [](T, T) { return T(0); });
  const auto tree = build<Obb<T>>(plate);
  CHECK(nearest_hit(tree.view(), ray, T(-2), T(2)).valid());
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_FALSE(nearest_hit(tree.view(), Ray<T>{{nan, T(0), T(1)}, {T(0), T(0), T(-1)}}, T(-2), T(2))
                  .valid());
  CHECK_FALSE(nearest_hit(tree.view(), ray, T(2), T(-2)).valid());
  CHECK_FALSE(nearest_hit(tree.view(), ray, T(-0.5), T(0.5)).valid());  // plane at t = 1
  const auto wide = build_wide(seq, plate);
  CHECK(nearest_hit(wide.view(), ray, T(-2), T(2)).valid());
  CHECK_FALSE(nearest_hit(wide.view(), Ray<T>{{nan, T(0), T(1)}, {T(0), T(0), T(-1)}}, T(-2), T(2))
                  .valid());
  CHECK_FALSE(nearest_hit(wide.view(), ray, T(-0.5), T(0.5)).valid());
  // A single-triangle mesh: the root is one leaf lane.
  const TriangleMesh<T> one({{T(-1), T(-1), T(0)}, {T(1), T(-1), T(0)}, {T(0), T(1), T(0)}},
                            {{0, 1, 2}});
  CHECK(nearest_hit(build_wide(seq, one).view(), ray, T(-2), T(2)).face == 0);
}

TEST_CASE_TEMPLATE("leaf-block float pre-test keeps every triangle the exact test accepts", T,
                   float, double) {
  // Adversarial cases for the conservative float test: rays through or next to edges and vertices
  // (barycentrics within 1e-9..1e-3 of the boundary), near-parallel rays, slivers, tiny and large
  // triangles, and meshes far from the origin (1 mm triangles 100 m away). Whenever the exact
  // test in T accepts, the block's lane must be kept; and the filter must still drop most misses
  // of triangles that float resolves (offset <= 1000 sizes), else it tests nothing.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> un(-1, 1), u01(0, 1);
  auto unit = [&] {
    Vec3<double> v{un(rng), un(rng), un(rng)};
    return v * (1.0 / std::sqrt(dot(v, v)));
  };
  long accepted = 0, kept_misses = 0, misses = 0, near_boundary = 0;
  const double scales[] = {1e-6, 1e-3, 1.0};
  const double offsets[] = {0.0, 0.1, 100.0};
  for (int trial = 0; trial < 40000; ++trial) {
    const double size = scales[trial % 3], off = offsets[(trial / 3) % 3];
    const Vec3<double> centre = unit() * off;
    LeafBlock<T> blk{};
    blk.count = 1 + std::uint32_t(trial % 4);
    TriangleEdges<T> tris[4];
    for (std::uint32_t k = 0; k < blk.count; ++k) {
      const Vec3<double> a = centre + unit() * size;
      Vec3<double> b = centre + unit() * size, c = centre + unit() * size;
      if (trial % 7 == 0) c = a + (b - a) * u01(rng) + unit() * (size * 1e-4);  // sliver
      tris[k] = make_triangle_edges(cast<T>(a), cast<T>(b), cast<T>(c));
      for (int ax = 0; ax < 3; ++ax) {
        blk.v0[ax][k] = float(tris[k].v0[ax]);
        blk.e1[ax][k] = float(tris[k].e1[ax]);
        blk.e2[ax][k] = float(tris[k].e2[ax]);
      }
    }
    // Aim at a point of triangle 0 near its boundary: (u, v) pushed to an edge or vertex.
    const TriangleEdges<T>& t0 = tris[0];
    double bu = u01(rng), bv = u01(rng) * (1 - bu);
    const double nudge = std::pow(10.0, -3.0 - 6.0 * u01(rng)) * (u01(rng) < 0.5 ? -1 : 1);
    switch (trial % 5) {
      case 0:
        bu = nudge;
        break;
      case 1:
        bv = nudge;
        break;
      case 2:
        bv = 1 - bu + nudge;
        break;
      case 3:
        bu = nudge, bv = -nudge;
        break;
      default:
        break;
    }
    const Vec3<double> target =
        cast<double>(t0.v0) + cast<double>(t0.e1) * bu + cast<double>(t0.e2) * bv;
    Vec3<double> dir = unit();
    if (trial % 11 == 0) {  // nearly parallel to the triangle's plane
      const Vec3<double> n = cross(cast<double>(t0.e1), cast<double>(t0.e2));
      dir = dir - n * (dot(dir, n) / dot(n, n));
      dir = (dir * (1.0 / std::sqrt(dot(dir, dir)))) + unit() * 1e-5;
    }
    const Ray<T> ray{cast<T>(target - dir * (size * 3 * u01(rng))), cast<T>(dir)};
    const int keep =
        detail::block_candidates<T>(blk, detail::make_block_ray(ray, float(off + 2 * size)));
    CHECK((keep >> blk.count) == 0);
    for (std::uint32_t k = 0; k < blk.count; ++k) {
      const bool hit = intersect(tris[k], ray, -infinity<T>(), infinity<T>(), 0).valid();
      const bool kept = (keep >> k) & 1;
      if (hit) {
        ++accepted;
        if (std::abs(nudge) < 1e-5 && k == 0 && trial % 5 < 4) ++near_boundary;
        if (!kept) {
          CHECK_MESSAGE(
              kept, "trial " << trial << " lane " << k << " size " << size << " offset " << off);
        }
      } else if (k > 0 && off <= 1e3 * size) {  // other triangles, resolvable in float
        ++misses;
        kept_misses += kept;
      }
    }
  }
  MESSAGE("accepted " << accepted << ", near the boundary " << near_boundary << ", misses kept "
                      << kept_misses << " of " << misses);
  CHECK(near_boundary > 1000);
  CHECK(double(kept_misses) < 0.1 * double(misses));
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
  for (SplitRule rule : {SplitRule::mean, SplitRule::sah}) {
    cfg.split = rule;
    const auto c = build<Aabb<T>>(seq, mesh, cfg);
    const auto d = build<Aabb<T>>(ParallelPolicy{3, 64}, mesh, cfg);
    REQUIRE(c.nodes.size() == d.nodes.size());
    CHECK(std::memcmp(c.nodes.data(), d.nodes.data(), c.nodes.size() * sizeof(c.nodes[0])) == 0);
    CHECK(c.face_ids == d.face_ids);
  }
}

TEST_CASE_TEMPLATE("build_wide equals collapsing the binary AABB tree, sequential and parallel", T,
                   float, double) {
  // build_wide skips the binary tree's triangle array and reads the mesh; nothing may change.
  const auto mesh = test::random_surface<T>(5, 120);
  BuildConfig cfg;
  cfg.leaf_size = 4;
  cfg.split = SplitRule::sah;
  cfg.parallel_grain = 1000;
  const WideTree<T> ref = collapse_to_wide(build<Aabb<T>>(seq, mesh, cfg), mesh);
  for (const WideTree<T>& w : {build_wide(seq, mesh), build_wide(ParallelPolicy{3, 64}, mesh)}) {
    REQUIRE(w.nodes.size() == ref.nodes.size());
    REQUIRE(w.blocks.size() == ref.blocks.size());
    CHECK(w.nodes.capacity() == w.nodes.size());  // reserved exactly: no second array
    CHECK(w.blocks.capacity() == w.blocks.size());
    CHECK(std::memcmp(w.nodes.data(), ref.nodes.data(), w.nodes.size() * sizeof(WideNode)) == 0);
    CHECK(std::memcmp(w.blocks.data(), ref.blocks.data(), w.blocks.size() * sizeof(LeafBlock<T>)) ==
          0);
    CHECK(w.face_ids == ref.face_ids);
    check_wide_invariants(w, mesh);
  }
}

TEST_CASE("real knee: tibia casting rays against the femur tree equal brute force") {
  REQUIRE_KNEE();
  const auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  const auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  CHECK(femur.face_count() == 29782);
  CHECK(tibia.face_count() == 8602);
  const auto tree = build<Obb<double>>(femur);
  const auto wide = build_wide(seq, femur);
  const auto ftree =
      build<Obb<float>>(read_stl<float>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl"));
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
      const RayHit<float> c = nearest_hit(
          ftree.view(), Ray<float>{cast<float>(ray.origin), cast<float>(ray.dir)}, -0.01f, 0.01f);
      if (c.valid()) CHECK(std::abs(double(c.t) - a.t) < 2e-6);
    }
  }
  CHECK(hits > 50);
}
