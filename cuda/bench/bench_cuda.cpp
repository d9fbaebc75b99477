// GPU benchmark: per-pose end-to-end time (pose up, kernels, summaries down) and throughput of the
// CUDA back end across the harness densities on the synthetic knee (tibia on femur, 2.5 BW pose),
// single poses and batches, against one CPU core of the same machine measured in the same run;
// device LBVH build against the CPU builders; boxes per ray of both trees. Writes a table to stdout
// and bench_cuda.csv to the folder given as argument (default .).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/cuda/device_pair.hpp>
#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>
#include <raycontact_support/timing.hpp>

using namespace raycontact;
using Clock = std::chrono::steady_clock;

namespace {
double median_ms(const std::function<void()>& f, int reps, double min_ms) {
  return raycontact::support::time_runs(f, reps, min_ms, 2000, 1).median;  // one warm-up run
}
Pose<double> pose_at(double dy, double ang_deg = 0) {
  Pose<double> p = Pose<double>::Identity();
  p.translation() = Eigen::Vector3d(0, dy, 0);
  p.rotate(Eigen::AngleAxisd(ang_deg * raycontact::pi<double> / 180, Eigen::Vector3d(0, 1, 0)));
  return p;
}
}  // namespace

int main(int argc, char** argv) try {
  const std::string out = argc > 1 ? argv[1] : ".";
  std::vector<double> densities{0.02, 0.3, 2.6, 10, 40, 144, 272};
  if (argc > 2) densities = {std::atof(argv[2])};
  if (!cuda::device_available()) {
    std::printf("bench_cuda: %s: nothing to measure\n", cuda::device_name().c_str());
    return 0;
  }
  std::printf("bench_cuda on %s; CPU: one core of this machine, wide tree, double\n",
              cuda::device_name().c_str());
  std::ofstream csv(out + "/bench_cuda.csv");
  csv << "density,casting_faces,target_faces,cpu_build_wide_ms,cpu_build_aabb_ms,gpu_build_lbvh_ms,"
         "lbvh_depth,cpu_aabb_boxes_per_ray,"
         "gpu_lbvh_boxes_per_ray,cpu_seq_ms,gpu_single_ms,gpu_single_cached_ms,gpu_batch16_ms_per_"
         "pose,gpu_batch64_ms_per_pose,"
         "gpu_batch1024_ms_per_pose,speedup_single,speedup_batch64,speedup_batch1024,smallest_"
         "batch_beating_cpu,gpu_float_single_ms\n";
  std::printf("%8s %9s %9s | %8s %8s %8s | %9s %9s %9s %9s %9s | %7s %7s %7s | %s\n", "tri/mm2",
              "casting", "target", "CPUbuild", "GPUbuild", "box/ray", "CPU ms", "GPU 1", "GPU 16/p",
              "GPU 64/p", "GPU1024/p", "x1", "x64", "x1024", "min batch");
  Layer<double> l;
  l.youngs_modulus = 5e6;
  const Pose<double> pose = pose_at(1.4632e-3);
  cuda::Stream stream;
  const cuda::Policy policy{stream};
  for (double d : densities) {
    const SyntheticKnee<double> k = make_synthetic_knee<double>(d);
    const auto pair = make_contact_pair(seq, k.tibia_cartilage, k.femur_cartilage, l, l, {},
                                        {k.tibia_thickness, k.femur_thickness, {}, 1});
    const int reps = d >= 100 ? 3 : 5;
    const double cpu_build_wide =
        median_ms([&] { (void)build_wide(seq, pair.target, BuildConfig{}); }, reps, 100);
    const double cpu_build_aabb =
        median_ms([&] { (void)build<Aabb<double>>(seq, pair.target, BuildConfig{}); }, reps, 100);
    ContactFields<double> fields, gfields;
    const double cpu = median_ms([&] { (void)evaluate(seq, pair, pose, fields); }, reps, 100);
    // correctness first: the GPU must hit the same faces
    cuda::DevicePair<double> dev(policy, pair);
    std::vector<double> builds;
    for (int i = 0; i < 3; ++i)
      builds.push_back(cuda::DevicePair<double>(policy, pair).tree_info().build_ms);
    std::sort(builds.begin(), builds.end());
    (void)evaluate(seq, pair, pose, fields);
    QueryStats gs, cs;
    (void)cuda::evaluate(policy, dev, pose, &gfields, false, &gs);
    if (gfields.target_face != fields.target_face) {
      std::printf("bench_cuda: GPU and CPU hit faces differ at %g tri/mm^2\n", d);
      return 1;
    }
    auto bin = make_contact_pair<Aabb<double>>(seq, k.tibia_cartilage, k.femur_cartilage, l, l);
    (void)evaluate(seq, bin, pose, fields, nullptr, &cs);
    const double n = double(pair.casting.face_count());
    const double single = median_ms([&] { (void)cuda::evaluate(policy, dev, pose, nullptr, false); }, 20, 100);
    int flip = 0;
    const Pose<double> p2 = pose_at(1.4632e-3 + 5e-5, 0.1);
    const double cached =
        median_ms([&] { (void)cuda::evaluate(policy, dev, (flip++ & 1) ? pose : p2, nullptr, true); }, 20, 100);
    std::vector<std::pair<int, double>> per_pose;
    int smallest = -1;
    for (int b : {1, 2, 4, 16, 64, 1024}) {
      if (double(b) * n > 6e8) break;
      std::vector<Pose<double>> poses;
      for (int i = 0; i < b; ++i) poses.push_back(pose_at(1.4632e-3 + 1e-6 * (i % 50), 0.01 * i));
      const double t = median_ms([&] { (void)cuda::evaluate_batch(policy, dev, poses, false); }, 3, 60) / b;
      per_pose.push_back({b, t});
      if (smallest < 0 && t < cpu) smallest = b;
    }
    auto at = [&](int b) {
      for (auto& [bb, t] : per_pose)
        if (bb == b) return t;
      return -1.0;
    };
    // float pair on the GPU, same geometry
    const SyntheticKnee<float> kf = make_synthetic_knee<float>(d);
    Layer<float> lf;
    lf.youngs_modulus = 5e6f;
    auto pf = make_contact_pair(seq, kf.tibia_cartilage, kf.femur_cartilage, lf, lf);
    cuda::DevicePair<float> devf(policy, pf);
    Pose<float> posef = pose.cast<float>();
    const double single_f = median_ms([&] { (void)cuda::evaluate(policy, devf, posef, nullptr, false); }, 20, 100);
    std::printf(
        "%8.3g %9zu %9zu | %8.3g %8.3g %3.0f/%-4.0f | %9.4g %9.4g %9.4g %9.4g %9.4g | %6.1fx "
        "%6.1fx %6.1fx | %d\n",
        d, pair.casting.face_count(), pair.target.face_count(), cpu_build_aabb, builds[1],
        double(cs.boxes_tested) / n, double(gs.boxes_tested) / n, cpu, single, at(16), at(64),
        at(1024), cpu / single, cpu / at(64), at(1024) > 0 ? cpu / at(1024) : 0.0, smallest);
    std::fflush(stdout);
    csv << d << ',' << pair.casting.face_count() << ',' << pair.target.face_count() << ','
        << cpu_build_wide << ',' << cpu_build_aabb << ',' << builds[1] << ','
        << dev.tree_info().depth << ',' << double(cs.boxes_tested) / n << ','
        << double(gs.boxes_tested) / n << ',' << cpu << ',' << single << ',' << cached << ','
        << at(16) << ',' << at(64) << ',' << at(1024) << ',' << cpu / single << ',' << cpu / at(64)
        << ',' << (at(1024) > 0 ? cpu / at(1024) : 0.0) << ',' << smallest << ',' << single_f
        << '\n';
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_cuda: error: %s\n", e.what());
  return 1;
}
