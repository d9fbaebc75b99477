// Issue 18's target: a 1,000-frame motion with the Lenhart knee's two contacts (tf_contact and
// pf_contact, the model's density) in under 10 s on one core, file output (.sto and .csv)
// included, VTP not. The motion is the knee and patella coordinates the gait example solves for
// the measured walking trial (bench/data/lenhart2015_walking_solved_knee.sto, written by
// `gait --real-knee`: 101 frames), interpolated to 1,000 frames. Each iteration does what
// `raycontact joint-mechanics` does: read the model and the motion, evaluate, write the tables.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>

#include <raycontact/opensim.hpp>

namespace os = raycontact::opensim;

namespace {

const std::string kModel = std::string(RAYCONTACT_KNEE_DIR) + "/lenhart2015.osim";
const std::string kSolved = RAYCONTACT_BENCH_DATA "/lenhart2015_walking_solved_knee.sto";

/// The solved cycle resampled to n frames (linear interpolation), written as a .sto.
std::string motion(std::size_t n) {
  const os::Table t = os::read_table(kSolved);
  const std::string path = "/tmp/raycontact_bench_motion_" + std::to_string(n) + ".sto";
  std::ofstream out(path);
  out << "motion\nversion=1\ninDegrees=" << (t.in_degrees ? "yes" : "no") << "\nendheader\n";
  for (std::size_t c = 0; c < t.columns.size(); ++c) out << (c ? "\t" : "") << t.columns[c];
  out << '\n';
  out.precision(12);
  for (std::size_t i = 0; i < n; ++i) {
    const double time = t.t0() + (t.t1() - t.t0()) * double(i) / double(n - 1);
    out << time;
    for (std::size_t c = 1; c < t.columns.size(); ++c) out << '\t' << t.at(c, time);
    out << '\n';
  }
  return path;
}

void BM_JointMechanics(benchmark::State& state) {
  const std::string m = motion(std::size_t(state.range(0)));
  os::JointMechanicsOptions o;
  o.target_side = state.range(1) != 0;
  double frames_s = 0;
  for (auto _ : state) {
    const os::Model model = os::read_model(kModel);
    const os::Table t = os::read_table(m);
    const os::JointMechanics jm = os::joint_mechanics(model, t, o);
    os::write_table("/tmp/raycontact_bench_jm.sto", jm, false);
    os::write_table("/tmp/raycontact_bench_jm.csv", jm, true);
    frames_s = jm.seconds;
    benchmark::DoNotOptimize(jm.contacts[0].casting.back().contact_area);
  }
  state.counters["frames_only_s"] = frames_s;
  state.counters["ms_per_frame"] = 1e3 * frames_s / double(state.range(0));
}

}  // namespace

BENCHMARK(BM_JointMechanics)
    ->ArgNames({"frames", "target_side"})
    ->Args({1000, 1})
    ->Args({1000, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
