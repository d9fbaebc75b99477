// GPU tests: every device result against the CPU sequential path (the reference) on random
// surfaces, the synthetic knee and the real knee. Without a CUDA device every case is skipped
// with a message (CI has none); run on a GPU machine and record the results (README).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>

#include <raycontact/core/constants.hpp>
#include <raycontact/contact/stiffness.hpp>
#include <raycontact/cuda/device_pair.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include "../../tests/helpers.hpp"

using namespace raycontact;

namespace {

bool gpu() {
  static const bool ok = cuda::device_available();
  return ok;
}
#define REQUIRE_GPU()                                                   \
  if (!gpu()) {                                                         \
    MESSAGE("skipped: no CUDA device (" << cuda::device_name() << ")"); \
    return;                                                             \
  }

template <class T>
Pose<T> pose_t(T x, T y, T z, T angle_deg = T(0)) {
  Pose<T> p = Pose<T>::Identity();
  p.translation() = Eigen::Matrix<T, 3, 1>(x, y, z);
  p.rotate(Eigen::AngleAxis<T>(angle_deg * T(raycontact::pi<double> / 180),
                               Eigen::Matrix<T, 3, 1>(T(0.3), T(0.9), T(0.1)).normalized()));
  return p;
}

/// Relative difference, with an absolute floor for values near zero.
double rel(double a, double b, double floor) {
  return std::abs(a - b) / std::max(std::abs(b), floor);
}

/// The device report must equal the CPU one: the same hit faces (checked through fields when
/// given), the same counts, sums within `tol` (float: 1e-4; double: 1e-9 relative, reduction
/// order differs).
template <class T>
void compare(const ContactReport<T>& g, const ContactReport<T>& c, double tol) {
  CHECK(g.faces_with_hit == c.faces_with_hit);
  CHECK(g.degenerate_faces_skipped == c.degenerate_faces_skipped);
  REQUIRE(g.regions.size() == c.regions.size());
  std::vector<std::pair<const ContactSummary<T>*, const ContactSummary<T>*>> s{
      {&g.total, &c.total}};
  for (std::size_t i = 0; i < g.regions.size(); ++i) s.push_back({&g.regions[i], &c.regions[i]});
  for (auto [a, b] : s) {
    CHECK(a->contacting_faces == b->contacting_faces);
    CHECK(a->faces_beyond_thickness == b->faces_beyond_thickness);
    const double fs = std::max(1e-12, norm(cast<double>(b->force)));
    CHECK(rel(a->contact_area, b->contact_area, 1e-12) < tol);
    CHECK(norm(cast<double>(a->force - b->force)) / fs < tol);
    CHECK(rel(a->mean_pressure_area_weighted, b->mean_pressure_area_weighted, 1.0) < tol);
    CHECK(rel(a->max_pressure, b->max_pressure, 1.0) < tol);
    CHECK(std::abs(double(a->max_depth) - double(b->max_depth)) < tol * 0.01);  // 10 mm scale
    CHECK(norm(cast<double>(a->center_of_pressure - b->center_of_pressure)) <
          tol * 0.05);  // 0.05 m scale
  }
}

template <class T>
void random_pairs_case() {
  const char* env = std::getenv("RAYCONTACT_CUDA_TEST_SEEDS");  // fewer under compute-sanitizer
  const unsigned seeds = env ? unsigned(std::atoi(env)) : 6u;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const auto casting = test::random_surface<T>(seed, 40);
    const auto target = test::random_surface<T>(seed + 100, 60);
    Layer<T> l;
    ContactConfig<T> cfg;
    cfg.law = seed % 2 ? PressureLaw::logarithmic : PressureLaw::linear;
    cfg.layers = seed % 3 ? LayerModel::lumped : LayerModel::two_layer;
    auto regions = plane_regions(casting, Vec3<T>{T(0), T(0), T(0)}, Vec3<T>{T(1), T(0), T(0)});
    const auto pair =
        make_contact_pair(seq, casting, target, l, l, cfg, {{}, {}, std::move(regions), 2});
    cuda::Stream stream;
    const cuda::Policy policy{stream};
    for (auto how : {cuda::TreeBuild::device_lbvh, cuda::TreeBuild::host_binary_aabb}) {
      cuda::DevicePair<T> dev(policy, pair, how);
      for (int k = 0; k < 4; ++k) {
        const Pose<T> pose = pose_t<T>(T(0.001 * k), T(-0.0005 * k), T(0.0002), T(2 * k));
        ContactFields<T> fc, fg;
        const ContactReport<T> c = evaluate(seq, pair, pose, fc);
        const ContactReport<T> g = cuda::evaluate(policy, dev, pose, &fg, k % 2 == 0);
        INFO("seed " << seed << " pose " << k << " tree " << int(how));
        CHECK(fg.target_face == fc.target_face);  // the same hit face for every casting face
        // double: the same arithmetic (no FMA), so pressures agree to rounding. float: depths carry
        // the rounding of metre-scale coordinates (~1e-9 m at 0.01 m), which for 10 um overlaps is
        // ~1e-4 relative: per-face pressures within 1e-3 of the largest, sums within 1e-3.
        const double pmax = double(c.total.max_pressure);
        std::size_t off = 0;
        for (std::size_t f = 0; f < fc.pressure.size(); ++f)
          off += sizeof(T) == 8 ? rel(fg.pressure[f], fc.pressure[f], 1.0) > 1e-9
                                : std::abs(double(fg.pressure[f]) - double(fc.pressure[f])) >
                                      1e-3 * pmax + 1.0;
        CHECK(off == 0);
        compare(g, c, sizeof(T) == 4 ? 1e-3 : 1e-9);
      }
    }
  }
}

}  // namespace

TEST_CASE("cuda: random surfaces, float and double, both trees, both laws, regions, cache on/off") {
  REQUIRE_GPU();
  random_pairs_case<double>();
  random_pairs_case<float>();
}

TEST_CASE(
    "cuda: synthetic knee at 2.6 and 40 triangles/mm^2; batch == singles; cache == no cache") {
  REQUIRE_GPU();
  for (double density : {2.6, 40.0}) {
    const SyntheticKnee<double> k = make_synthetic_knee<double>(density);
    Layer<double> l;
    l.youngs_modulus = 5e6;
    const auto pair = make_contact_pair(seq, k.tibia_cartilage, k.femur_cartilage, l, l, {},
                                        {k.tibia_thickness, k.femur_thickness, k.tibia_region, 2});
    const cuda::Policy policy = cuda::device;  // each pair on its own stream
    cuda::DevicePair<double> dev(policy, pair);
    std::vector<Pose<double>> poses;
    for (int i = 0; i < 16; ++i)
      poses.push_back(pose_t<double>(0.0002 * (i % 4), 0.0012 + 0.00005 * i, 0.0, 0.3 * i));
    const auto batch = cuda::evaluate_batch(policy, dev, poses, true);
    const auto batch2 = cuda::evaluate_batch(policy, dev, poses, true);  // seeded by the first batch
    ContactFields<double> fc, fg;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      INFO("density " << density << " pose " << i);
      const ContactReport<double> c = evaluate(seq, pair, poses[i], fc);
      compare(batch[i], c, 1e-9);
      compare(batch2[i], c, 1e-9);
      CHECK(batch2[i].cache_seeds > 0);
      // Deterministic: the same sums bit for bit, with and without the cache.
      CHECK(batch2[i].total.force.y == batch[i].total.force.y);
      const ContactReport<double> single = cuda::evaluate(policy, dev, poses[i], &fg, false);
      CHECK(fg.target_face == fc.target_face);
      CHECK(single.total.force.y == batch[i].total.force.y);
    }
    // Both pairs of a knee in one launch.
    auto pf = make_contact_pair(seq, k.patella_cartilage, k.femur_cartilage, l, l);
    cuda::DevicePair<double> dpf(policy, pf);
    const Pose<double> ppf =
        pose_t<double>(k.patella_origin.x - 0.001, k.patella_origin.y, k.patella_origin.z);
    const auto both = cuda::evaluate_pairs<double>(policy, {&dev, &dpf}, {poses[3], ppf});
    compare(both[0], evaluate(seq, pair, poses[3], fc), 1e-9);
    compare(both[1], evaluate(seq, pf, ppf, fc), 1e-9);
    MESSAGE("synthetic knee " << density << " tri/mm^2: LBVH " << dev.tree_info().nodes
                              << " nodes, depth " << dev.tree_info().depth << ", built in "
                              << dev.tree_info().build_ms << " ms");
  }
}

TEST_CASE("cuda: contact stiffness on the device equals contact_stiffness (both knee pairs)") {
  // Same per-face terms as contact/stiffness.hpp, summed in double in a fixed tree order instead
  // of face order: within 1e-9 of the matrix's largest entry (the sums' rounding, ~1e-15 per
  // term over ~10^4 faces, with cancellation between faces), bit-identical run to run.
  REQUIRE_GPU();
  const SyntheticKnee<double> k = make_synthetic_knee<double>(2.6);
  Layer<double> l;
  l.youngs_modulus = 5e6;
  ContactConfig<double> log_law;
  log_law.law = PressureLaw::logarithmic;
  log_law.min_proximity = -0.002;
  const auto tf = make_contact_pair(seq, k.tibia_cartilage, k.femur_cartilage, l, l, log_law,
                                    {k.tibia_thickness, k.femur_thickness, k.tibia_region, 2});
  const auto pf = make_contact_pair(seq, k.patella_cartilage, k.femur_cartilage, l, l, {},
                                    {k.patella_thickness, k.femur_thickness, {}, 1});
  cuda::Stream stream;
  const cuda::Policy policy{stream};
  cuda::DevicePair<double> dtf(policy, tf), dpf(policy, pf);
  for (int i = 0; i < 6; ++i) {
    const Pose<double> ptf = pose_t<double>(0.0003 * (i % 3), 0.0012 + 0.0002 * i, 0.0, 0.4 * i);
    const Pose<double> ppf = pose_t<double>(k.patella_origin.x - 0.0008 - 0.0001 * i,
                                            k.patella_origin.y, k.patella_origin.z, 0.3 * i);
    std::vector<ContactStiffness<double>> ks, ks2;
    const auto g = cuda::evaluate_pairs<double>(policy, {&dtf, &dpf}, {ptf, ppf}, true, &ks);
    (void)cuda::evaluate_pairs<double>(policy, {&dtf, &dpf}, {ptf, ppf}, true, &ks2);
    ContactFields<double> f1, f2;
    const ContactReport<double> c1 = evaluate(seq, tf, ptf, f1), c2 = evaluate(seq, pf, ppf, f2);
    compare(g[0], c1, 1e-9);
    compare(g[1], c2, 1e-9);
    const ContactStiffness<double> r1 = contact_stiffness(tf, ptf, f1),
                                   r2 = contact_stiffness(pf, ppf, f2);
    REQUIRE(ks.size() == 2);
    for (auto [dev, cpu] : {std::pair{&ks[0], &r1}, std::pair{&ks[1], &r2}}) {
      INFO("pose " << i);
      CHECK(dev->faces == cpu->faces);
      CHECK(dev->grazing_faces == cpu->grazing_faces);
      REQUIRE(cpu->faces > 0);
      const double scale = cpu->matrix.cwiseAbs().maxCoeff();
      CHECK((dev->matrix - cpu->matrix).cwiseAbs().maxCoeff() <= 1e-9 * scale);
    }
    CHECK(ks2[0].matrix == ks[0].matrix);  // deterministic
    CHECK(ks2[1].matrix == ks[1].matrix);
  }
}

TEST_CASE("cuda: real knee (Lenhart 2015), tibia and patella on femur, float and double") {
  REQUIRE_GPU();
  REQUIRE_KNEE();
  const auto tibia = read_stl<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  const auto femur = read_stl<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  Layer<double> l;
  auto pair = make_contact_pair(seq, tibia, femur, l, l);
  cuda::Stream stream;
  const cuda::Policy policy{stream};
  cuda::DevicePair<double> dev(policy, pair);
  ContactFields<double> fc, fg;
  for (int k = 0; k < 5; ++k) {
    const Pose<double> pose = pose_t<double>(0.0, 0.0002 * k, 0.0, 0.2 * k);
    const auto c = evaluate(seq, pair, pose, fc);
    const auto g = cuda::evaluate(policy, dev, pose, &fg);
    CHECK(fg.target_face == fc.target_face);
    compare(g, c, 1e-9);
  }
  // float: the same faces, sums within 1e-3 (see the random-surface case).
  auto tibia_f = read_stl<float>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  auto femur_f = read_stl<float>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  Layer<float> lf;
  auto pf = make_contact_pair(seq, tibia_f, femur_f, lf, lf);
  cuda::DevicePair<float> devf(policy, pf);
  ContactFields<float> cf, gf;
  const Pose<float> pose = pose_t<float>(0.0f, 0.0005f, 0.0f, 0.5f);
  const auto c = evaluate(seq, pf, pose, cf);
  const auto g = cuda::evaluate(policy, devf, pose, &gf);
  CHECK(gf.target_face == cf.target_face);
  compare(g, c, 1e-3);
}

TEST_CASE("cuda: bad input is rejected at the host boundary") {
  REQUIRE_GPU();
  const auto mesh = test::random_surface<double>(3, 10);
  Layer<double> l;
  auto pair = make_contact_pair(seq, mesh, mesh, l, l);
  cuda::Stream stream;
  const cuda::Policy policy{stream};
  cuda::DevicePair<double> dev(policy, pair);
  Pose<double> bad = Pose<double>::Identity();
  bad.translation().x() = std::nan("");
  CHECK(test::error_of([&] { (void)cuda::evaluate(policy, dev, bad); }).find("NaN") != std::string::npos);
  Pose<double> mirror = Pose<double>::Identity();
  mirror.matrix()(2, 2) = -1;  // det -1: refused as on the CPU
  CHECK(test::error_of([&] { (void)cuda::evaluate(policy, dev, mirror); }).find("mirror") !=
        std::string::npos);
  CHECK(test::error_of([&] {
          (void)cuda::evaluate_batch(policy, dev, std::vector<Pose<double>>{mirror});
        }).find("mirror") != std::string::npos);
}

TEST_CASE("cuda: reports carry the same plausibility warnings as the CPU's") {
  REQUIRE_GPU();
  REQUIRE_KNEE();
  const auto tibia = read_mesh<double>(test::knee_dir() + "/lenhart2015-R-tibia-cartilage.stl");
  const auto femur = read_mesh<double>(test::knee_dir() + "/lenhart2015-R-femur-cartilage.stl");
  Layer<double> thick;
  thick.thickness = 3;  // 3 m: layer_units
  Pose<double> deep = Pose<double>::Identity();
  deep.translate(Eigen::Vector3d(0, 0.008, 0));  // beyond the 3 mm + 3 mm of cartilage
  for (const Layer<double>& casting : {Layer<double>{}, thick}) {
    const auto pair = make_contact_pair(seq, tibia, femur, casting, Layer<double>{});
    cuda::DevicePair<double> dev(cuda::device, pair);
    ContactFields<double> f;
    const ContactReport<double> cpu = evaluate(seq, pair, deep, f);
    const ContactReport<double> gpu = cuda::evaluate(cuda::device, dev, deep);
    std::vector<std::string> a, b;
    for (const Warning& w : cpu.warnings)
      if (w.code != "normals_flipped") a.push_back(w.code);  // codes: counts may differ by a face at d = h
    for (const Warning& w : gpu.warnings) b.push_back(w.code);
    CHECK(a == b);
    CHECK(has_warning(gpu.warnings, "beyond_thickness") == (casting.thickness < 1));
    CHECK(has_warning(gpu.warnings, "layer_units") == (casting.thickness > 1));
    CHECK(gpu.faces_facing_away == 0);  // counted on the CPU only
  }
}

int main(int argc, char** argv) {
  if (!cuda::device_available())
    std::printf("raycontact cuda tests: %s: every GPU test is skipped\n",
                cuda::device_name().c_str());
  else
    std::printf("raycontact cuda tests on %s\n", cuda::device_name().c_str());
  doctest::Context ctx(argc, argv);
  return ctx.run();
}
