// Microbenchmarks across the harness's mesh densities on the built-in synthetic knee (tibia
// cartilage casting on femoral cartilage, pushed 1.46 mm together: about 2.5 body weights):
// tree builds, the bare ray queries and the whole contact evaluation, one thread. Counters:
// density (triangles/mm^2), faces, rays/s (items_per_second). Before timing, each benchmark checks
// its hits against brute force on a sample of rays and fails (SkipWithError) on a mismatch.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

using namespace raycontact;

namespace {

constexpr double kPush = 1.4636e-3;  // the harness's pose for 2.5 x 61 kg x g at 144 triangles/mm^2

struct Level {
  SyntheticKnee<double> knee;
  ContactPair<double> pair;
  std::vector<Ray<double>> rays;
  bool checked = false, ok = true;
};

Pose<double> pose() {
  Pose<double> p = Pose<double>::Identity();
  p.translation() = Eigen::Vector3d(0, kPush, 0);
  return p;
}

Level& level(double density) {
  static std::map<double, std::unique_ptr<Level>> cache;
  auto& slot = cache[density];
  if (!slot) {
    slot = std::make_unique<Level>();
    slot->knee = make_synthetic_knee<double>(density);
    Layer<double> l;
    l.youngs_modulus = 5e6;
    slot->pair =
        make_contact_pair(seq, slot->knee.tibia_cartilage, slot->knee.femur_cartilage, l, l);
    const auto& m = slot->pair.casting;
    for (std::size_t f = 0; f < m.face_count(); ++f) {
      const Vec3<double> c = m.centroids()[f] + Vec3<double>{0, kPush, 0};
      slot->rays.push_back({c, m.normals()[f]});
    }
    // Brute-force check on <= 400 evenly spread rays.
    const std::size_t stride = std::max<std::size_t>(1, slot->rays.size() / 400);
    const auto view = slot->pair.target_tree.view();
    for (std::size_t i = 0; i < slot->rays.size(); i += stride) {
      const RayHit<double> a = nearest_hit(view, slot->rays[i], -0.01, 0.01);
      const RayHit<double> b =
          nearest_hit_brute_force(slot->pair.target, slot->rays[i], -0.01, 0.01);
      if (a.face != b.face || a.t != b.t) slot->ok = false;
    }
  }
  return *slot;
}

void counters(benchmark::State& state, double density, const Level& lv, std::size_t items) {
  state.counters["tri_per_mm2"] = density;
  state.counters["casting_faces"] = double(lv.pair.casting.face_count());
  state.counters["target_faces"] = double(lv.pair.target.face_count());
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(items));
}

double density_of(const benchmark::State& state) { return double(state.range(0)) / 100.0; }

void BM_BuildWide(benchmark::State& state) {
  const double d = density_of(state);
  Level& lv = level(d);
  if (!lv.ok) return state.SkipWithError("tree hits differ from brute force");
  for (auto _ : state) benchmark::DoNotOptimize(build_wide(seq, lv.pair.target, BuildConfig{}));
  counters(state, d, lv, lv.pair.target.face_count());
}

void BM_BuildObb(benchmark::State& state) {
  const double d = density_of(state);
  Level& lv = level(d);
  if (!lv.ok) return state.SkipWithError("tree hits differ from brute force");
  for (auto _ : state)
    benchmark::DoNotOptimize(build<Obb<double>>(seq, lv.pair.target, BuildConfig{}));
  counters(state, d, lv, lv.pair.target.face_count());
}

void BM_RayQueries(benchmark::State& state) {
  const double d = density_of(state);
  Level& lv = level(d);
  if (!lv.ok) return state.SkipWithError("tree hits differ from brute force");
  const auto view = lv.pair.target_tree.view();
  for (auto _ : state)
    for (const Ray<double>& r : lv.rays)
      benchmark::DoNotOptimize(nearest_hit(view, r, -0.01, 0.01));
  counters(state, d, lv, lv.rays.size());
}

void BM_Contact(benchmark::State& state) {
  const double d = density_of(state);
  Level& lv = level(d);
  if (!lv.ok) return state.SkipWithError("tree hits differ from brute force");
  ContactFields<double> fields;
  const Pose<double> p = pose();
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(seq, lv.pair, p, fields));
  counters(state, d, lv, lv.pair.casting.face_count());
}

// Densities x 100 (Google Benchmark arguments are integers): 0.1 ... 144 triangles/mm^2.
#define DENSITIES Arg(10)->Arg(50)->Arg(260)->Arg(1000)->Arg(4000)->Arg(14400)
BENCHMARK(BM_BuildWide)->DENSITIES->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildObb)->DENSITIES->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RayQueries)->DENSITIES->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Contact)->DENSITIES->Unit(benchmark::kMillisecond);

}  // namespace
