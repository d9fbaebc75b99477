// Core benchmarks on the real knee (Lenhart 2015: tibia cartilage 8,602 casting faces vs femur
// cartilage 29,782 target faces, model pose, window +-10 mm, one thread). Every benchmark first
// checks its answer against the brute-force loop and fails (SkipWithError) on a mismatch.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <raycontact/core/constants.hpp>
#include <raycontact/raycontact.hpp>

using namespace raycontact;

namespace {

const std::string kKnee = RAYCONTACT_KNEE_DIR;

template <class T>
struct Knee {
  TriangleMesh<T> tibia, femur;
  bool ok = false;
};

template <class T = double>
const Knee<T>& knee() {
  static const Knee<T> k = [] {
    Knee<T> out;
    if (!std::filesystem::exists(kKnee + "/lenhart2015-R-femur-cartilage.stl")) return out;
    out.tibia = read_stl<T>(kKnee + "/lenhart2015-R-tibia-cartilage.stl");
    out.femur = read_stl<T>(kKnee + "/lenhart2015-R-femur-cartilage.stl");
    out.ok = true;
    return out;
  }();
  return k;
}

template <class T>
ContactConfig<T> knee_config() {
  ContactConfig<T> c;  // window +-10 mm (the default), model's linear law
  c.law = PressureLaw::linear;
  return c;
}

/// Brute-force per-face hits at the model pose (computed once per scalar; ~0.3 G triangle tests).
template <class T>
const std::vector<std::int32_t>& brute_force_faces() {
  static const std::vector<std::int32_t> faces = [] {
    const Knee<T>& k = knee<T>();
    std::vector<std::int32_t> out(k.tibia.face_count());
    for_each_range(par, out.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t f = b; f < e; ++f)
        out[f] =
            nearest_hit_brute_force(k.femur, Ray<T>{k.tibia.centroids()[f], k.tibia.normals()[f]},
                                    T(-0.01), T(0.01))
                .face;
    });
    return out;
  }();
  return faces;
}

/// Checks that evaluating the pair with `policy` hits, face for face, what brute force hits.
template <class T, class TreeKind, class Policy = SequentialPolicy>
bool validate_against_brute_force(benchmark::State& state, const ContactPair<T, TreeKind>& pair,
                                  const Policy& policy = {}) {
  ContactFields<T> fields;
  (void)evaluate(policy, pair, Pose<T>::Identity(), fields);
  if (fields.target_face != brute_force_faces<T>()) {
    state.SkipWithError("tree hits differ from the brute-force reference");
    return false;
  }
  return true;
}

/// The knee pair with leaf size state.range(0), validated against brute force (nullopt: skipped).
template <class TreeKind>
std::optional<ContactPair<typename TreeKind::Scalar, TreeKind>> knee_pair(benchmark::State& state) {
  using T = typename TreeKind::Scalar;
  if (!knee<T>().ok) {
    state.SkipWithError(("knee data not found at " + kKnee).c_str());
    return std::nullopt;
  }
  BuildConfig bc;
  bc.leaf_size = std::uint32_t(state.range(0));
  auto pair = make_contact_pair<TreeKind>(seq, knee<T>().tibia, knee<T>().femur, Layer<T>{},
                                          Layer<T>{}, knee_config<T>(), {}, bc);
  if (!validate_against_brute_force(state, pair)) return std::nullopt;
  return pair;
}

template <class TreeKind>
void BM_TreeBuild(benchmark::State& state) {
  if (!knee().ok) return state.SkipWithError(("knee data not found at " + kKnee).c_str());
  BuildConfig cfg;
  cfg.leaf_size = std::uint32_t(state.range(0));
  // Validate first: the tree built with this configuration answers every casting ray as brute
  // force.
  const auto tree = build_tree_for<TreeKind>(seq, knee().femur, cfg);
  const std::vector<std::int32_t>& reference = brute_force_faces<double>();
  for (std::size_t f = 0; f < knee().tibia.face_count(); ++f)
    if (nearest_hit(tree.view(),
                    Ray<double>{knee().tibia.centroids()[f], knee().tibia.normals()[f]}, -0.01,
                    0.01)
            .face != reference[f])
      return state.SkipWithError("tree hits differ from the brute-force reference");
  for (auto _ : state) {
    auto t = build_tree_for<TreeKind>(seq, knee().femur, cfg);
    benchmark::DoNotOptimize(t.nodes.data());
  }
  state.counters["triangles/s"] = benchmark::Counter(double(knee().femur.face_count()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["nodes"] = double(tree.nodes.size());
}

template <class TreeKind>
void BM_ContactCold(benchmark::State& state) {
  using T = typename TreeKind::Scalar;
  std::optional<ContactPair<T, TreeKind>> made = knee_pair<TreeKind>(state);
  if (!made) return;
  const ContactPair<T, TreeKind>& pair = *made;
  ContactFields<T> fields;
  QueryStats stats;
  (void)evaluate(pair, Pose<T>::Identity(), fields, nullptr, &stats);
  for (auto _ : state) {
    auto r = evaluate(pair, Pose<T>::Identity(), fields);
    benchmark::DoNotOptimize(r.total.force);
  }
  const double rays = double(pair.casting.face_count());
  state.counters["rays/s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["boxes/ray"] = double(stats.boxes_tested) / rays;
  state.counters["boxes_hit/ray"] = double(stats.boxes_hit) / rays;
  state.counters["tris/ray"] = double(stats.triangles_tested) / rays;
  state.counters["exact/ray"] = double(stats.triangles_exact) / rays;
}

/// Smooth trajectory: 0.05 mm and 0.1 degree per step, back and forth over 40 steps.
template <class T>
Pose<T> trajectory_pose(long step) {
  const long s = step % 80 < 40 ? step % 80 : 80 - step % 80;
  Pose<double> p = Pose<double>::Identity();
  p.translate(Eigen::Vector3d(0.00005 * double(s) * 0.6, 0.00005 * double(s) * 0.2,
                              0.00005 * double(s) * 0.77));
  p.rotate(Eigen::AngleAxisd(0.1 * raycontact::pi<double> / 180 * double(s), Eigen::Vector3d::UnitZ()));
  return p.cast<T>();
}

template <class TreeKind>
void BM_ContactWarm(benchmark::State& state) {
  using T = typename TreeKind::Scalar;
  std::optional<ContactPair<T, TreeKind>> made = knee_pair<TreeKind>(state);
  if (!made) return;
  const ContactPair<T, TreeKind>& pair = *made;
  ContactFields<T> fields, check;
  ContactCache cache;
  // Cache must not change results along the trajectory.
  for (long s = 0; s < 80; ++s) {
    (void)evaluate(pair, trajectory_pose<T>(s), fields, &cache);
    (void)evaluate(pair, trajectory_pose<T>(s), check);
    if (fields.target_face != check.target_face || fields.pressure != check.pressure)
      return state.SkipWithError("cached evaluation differs from the uncached one");
  }
  long step = 0;
  QueryStats stats;
  std::size_t seeds = 0, steps = 0;
  for (auto _ : state) {
    auto r = evaluate(pair, trajectory_pose<T>(++step), fields, &cache, &stats);
    seeds += r.cache_seeds;
    ++steps;
    benchmark::DoNotOptimize(r.total.force);
  }
  const double rays = double(pair.casting.face_count()) * double(steps);
  state.counters["rays/s"] = benchmark::Counter(double(pair.casting.face_count()),
                                                benchmark::Counter::kIsIterationInvariantRate);
  state.counters["boxes/ray"] = double(stats.boxes_tested) / rays;
  state.counters["seeded/ray"] = double(seeds) / rays;
}

void BM_ContactParallel(benchmark::State& state) {
  if (!knee().ok) return state.SkipWithError(("knee data not found at " + kKnee).c_str());
  const auto pair = make_contact_pair(seq, knee().tibia, knee().femur, Layer<double>{},
                                      Layer<double>{}, knee_config<double>());
  ContactFields<double> fields;
  const ParallelPolicy policy(unsigned(state.range(0)), 256);
  if (!validate_against_brute_force(state, pair, policy)) return;
  for (auto _ : state) {
    auto r = evaluate(policy, pair, Pose<double>::Identity(), fields);
    benchmark::DoNotOptimize(r.total.force);
  }
  state.counters["rays/s"] = benchmark::Counter(double(pair.casting.face_count()),
                                                benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BruteForce(benchmark::State& state) {
  if (!knee().ok) return state.SkipWithError(("knee data not found at " + kKnee).c_str());
  const Knee<double>& k = knee();
  for (auto _ : state) {
    std::int64_t hits = 0;
    for (std::size_t f = 0; f < k.tibia.face_count(); ++f)
      hits += nearest_hit_brute_force(
                  k.femur, Ray<double>{k.tibia.centroids()[f], k.tibia.normals()[f]}, -0.01, 0.01)
                  .valid();
    benchmark::DoNotOptimize(hits);
  }
  state.counters["rays/s"] = benchmark::Counter(double(k.tibia.face_count()),
                                                benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_TreeBuild, Obb<double>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_TreeBuild, Aabb<double>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_TreeBuild, WideTree<double>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactCold, Obb<double>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactCold, Aabb<double>)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactCold, WideTree<double>)
    ->Arg(1)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactCold, WideTree<float>)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactWarm, Obb<double>)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactWarm, Aabb<double>)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactWarm, WideTree<double>)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ContactWarm, WideTree<float>)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactParallel)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForce)->Unit(benchmark::kMillisecond)->Iterations(2);
