// Issue 18's target: a 1,000-frame motion with the Lenhart knee's two contacts (tf_contact and
// pf_contact, the model's density) in under 10 s on one core, file output (.sto and .csv)
// included, VTP not. The motion is the knee and patella coordinates the gait example solves for
// the measured walking trial (bench/data/lenhart2015_walking_solved_knee.sto, written by
// `gait --real-knee`: 101 frames), interpolated to 1,000 frames. Each iteration does what
// `raycontact joint-mechanics` does: read the model and the motion, evaluate, write the tables.
// First, three frames are checked against evaluations at poses composed by hand. Issue 27's
// target: the same with every ligament and muscle and the .h5 written (ligaments_h5 = 1), under
// 10 s on one core.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>

#include <raycontact/core/constants.hpp>
#include <raycontact/opensim.hpp>
#ifdef RAYCONTACT_HAVE_HDF5
#include <raycontact/opensim/jam_h5.hpp>
#endif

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

/// Before timing: the solved cycle's tibiofemoral force at three frames equals an evaluation of
/// the same pair at the knee_r pose composed by hand (Rz(-flex) Rx(add) Ry(rot), then the
/// translation: the Lenhart knee's CustomJoint), to 1e-9.
bool check_against_hand_posed(benchmark::State& state) {
  const os::Model model = os::read_model(kModel);
  const os::Table t = os::read_table(kSolved);
  os::JointMechanicsOptions o;
  o.contacts = {"tf_contact"};
  o.target_side = false;
  const os::JointMechanics jm = os::joint_mechanics(model, t, o);
  const os::ContactDefinition d = os::contact_definition(model, "tf_contact");
  const auto pair = os::pair_of(d);
  const double deg = raycontact::pi<double> / 180;
  for (std::size_t row : {10u, 45u, 70u}) {
    auto q = [&](const char* c) { return t.rows[row][t.column(c)]; };
    raycontact::Pose<double> x = raycontact::Pose<double>::Identity();
    x.linear() = (Eigen::AngleAxisd(-q("knee_flex_r") * deg, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(q("knee_add_r") * deg, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(q("knee_rot_r") * deg, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    x.translation() = Eigen::Vector3d(q("knee_tx_r"), q("knee_ty_r"), q("knee_tz_r"));
    raycontact::ContactFields<double> f;
    (void)raycontact::evaluate(pair, x, f);
    const Eigen::Vector3d ref = os::jam_stats(d.casting, f.depth, f.pressure).contact_force;
    const Eigen::Vector3d got = jm.contacts[0].casting[row].contact_force;
    if (!(ref.norm() > 100 && (got - ref).norm() <= 1e-9 * ref.norm())) {
      state.SkipWithError("joint mechanics differ from the hand-posed evaluation");
      return false;
    }
  }
  return true;
}

/// Before timing the lines: every ligament of the model is reported, and each two-point ligament
/// without wraps has the length of the segment between its posed points, at three frames, to 1e-12.
bool check_ligaments(benchmark::State& state) {
  const os::Model model = os::read_model(kModel);
  const os::Table t = os::read_table(kSolved);
  os::JointMechanicsOptions o;
  o.contacts = {"none"};
  o.ligaments = true;
  const os::JointMechanics jm = os::joint_mechanics(model, t, o);
  const os::MotionColumns mc = os::match_motion(model, t);
  std::size_t straight = 0;
  bool ok = jm.ligaments.size() == model.ligaments.size();
  for (std::size_t row : {10u, 45u, 70u}) {
    const auto x = os::body_poses(model, os::coordinates_at(model, t, mc, row));
    for (std::size_t i = 0; ok && i < model.ligaments.size(); ++i) {
      const os::GeometryPath& p = model.ligaments[i].path;
      if (p.points.size() != 2 || !p.wraps.empty()) continue;
      Eigen::Vector3d end[2];
      for (int e = 0; e < 2; ++e) {
        const os::Frame& f = model.frames[std::size_t(p.points[std::size_t(e)].frame)];
        end[e] = x[std::size_t(f.body)] * f.pose * p.points[std::size_t(e)].location;
      }
      ok = std::abs(jm.ligaments[i].length[row] - (end[1] - end[0]).norm()) <= 1e-12;
      ++straight;
    }
  }
  if (!ok || straight == 0) state.SkipWithError("ligament lengths differ from the posed points");
  return ok && straight > 0;
}

void BM_JointMechanics(benchmark::State& state) {
  if (!check_against_hand_posed(state)) return;
  const std::string m = motion(std::size_t(state.range(0)));
  os::JointMechanicsOptions o;
  o.target_side = state.range(1) != 0;
  const bool full = state.range(2) != 0;
#ifndef RAYCONTACT_HAVE_HDF5
  if (full) {
    state.SkipWithError("built without HDF5: no .h5");
    return;
  }
#endif
  if (full && !check_ligaments(state)) return;
  o.ligaments = o.muscles = full;
  double frames_s = 0;
  for (auto _ : state) {
    const os::Model model = os::read_model(kModel);
    const os::Table t = os::read_table(m);
    const os::JointMechanics jm = os::joint_mechanics(model, t, o);
    os::write_table("/tmp/raycontact_bench_jm.sto", jm, false);
    os::write_table("/tmp/raycontact_bench_jm.csv", jm, true);
#ifdef RAYCONTACT_HAVE_HDF5
    if (full) os::write_jam_h5("/tmp/raycontact_bench_jm.h5", jm);
#endif
    frames_s = jm.seconds;
    benchmark::DoNotOptimize(jm.contacts[0].casting.back().contact_area);
  }
  state.counters["frames_only_s"] = frames_s;
  state.counters["ms_per_frame"] = 1e3 * frames_s / double(state.range(0));
}

}  // namespace

BENCHMARK(BM_JointMechanics)
    ->ArgNames({"frames", "target_side", "ligaments_h5"})
    ->Args({1000, 1, 0})
    ->Args({1000, 0, 0})
    ->Args({1000, 1, 1})
    ->Args({1000, 0, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
