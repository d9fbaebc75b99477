#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <sstream>

#include <raycontact/contact/stiffness.hpp>
#include <raycontact/synthetic/generate.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include "helpers.hpp"

using namespace raycontact;

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 wrench(const ContactReport<double>& r) {
  Vec6 w;
  w << r.total.force.x, r.total.force.y, r.total.force.z, r.total.moment.x, r.total.moment.y,
      r.total.moment.z;
  return w;
}

/// Central differences of the evaluated wrench: steps `hv` (m) for the translations, `hw` (rad)
/// for the rotations.
template <class TreeKind>
Mat6 finite_difference_stiffness(const ContactPair<double, TreeKind>& pair,
                                 const Pose<double>& pose, double hv, double hw) {
  Mat6 k;
  ContactFields<double> f;
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? hv : hw;
    Vec6 e = Vec6::Zero();
    e[j] = h;
    const Vec6 plus = wrench(evaluate(pair, apply_twist(pose, e, pair.config.moment_point), f));
    const Vec6 minus =
        wrench(evaluate(pair, apply_twist(pose, Vec6(-e), pair.config.moment_point), f));
    k.col(j) = (plus - minus) / (2 * h);
  }
  return k;
}

/// Largest entry error of each 3x3 block relative to the largest entry of that block: the blocks
/// have different units (N/m, N, N m/m, N m/rad).
double block_error(const Mat6& a, const Mat6& b) {
  double worst = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double scale = b.block<3, 3>(3 * i, 3 * j).cwiseAbs().maxCoeff();
      if (scale > 0)
        worst = std::max(worst, (a - b).block<3, 3>(3 * i, 3 * j).cwiseAbs().maxCoeff() / scale);
    }
  return worst;
}

std::string show(const Mat6& m) {
  std::ostringstream s;
  s << m;
  return s.str();
}

/// The analytic stiffness at `pose` against central differences (steps hv, hw).
struct FdComparison {
  std::size_t contacting_faces = 0, stiffness_faces = 0;
  double error = 0;  // block_error
  std::string matrices;
};

template <class TreeKind>
FdComparison compare_with_fd(const ContactPair<double, TreeKind>& pair, const Pose<double>& pose,
                             double hv, double hw) {
  ContactFields<double> f;
  const auto rep = evaluate(pair, pose, f);
  const auto s = contact_stiffness(pair, pose, f);
  const Mat6 fd = finite_difference_stiffness(pair, pose, hv, hw);
  return {rep.total.contacting_faces, s.faces, block_error(s.matrix, fd),
          "analytic\n" + show(s.matrix) + "\nfd\n" + show(fd)};
}

}  // namespace

TEST_CASE("contact stiffness: flat layer on a flat layer, linear law, equals K A / h") {
  // Two parallel plates overlapping by 0.3 mm: the normal stiffness is K/h times the contact area,
  // and a tilt about the moment point (the plate centre) gives K/h times the second moment of area.
  const double half = 0.01, h = 0.004;
  auto plate = make_height_field<double>(-half, half, -half, half, 40, 40,
                                         [](double, double) { return 0.0; });
  auto top = make_height_field<double>(-2 * half, 2 * half, -2 * half, 2 * half, 20, 20,
                                       [](double, double) { return 0.0; });
  top.flip_orientation();  // target normals face down, toward the casting plate
  ContactConfig<double> cfg;
  cfg.law = PressureLaw::linear;
  cfg.min_proximity = 0;
  cfg.max_proximity = 0.002;
  const Layer<double> layer{10e6, 0.45, h / 2};
  const auto pair = make_contact_pair(seq, std::move(plate), std::move(top), layer, layer, cfg);
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0, 0, 0.0003));
  ContactFields<double> f;
  evaluate(pair, pose, f);
  const auto s = contact_stiffness(pair, pose, f);
  const double k = aggregate_modulus(10e6, 0.45) / h, area = 4 * half * half;
  CHECK(s.faces == 2 * 40 * 40);
  CHECK(s.matrix(2, 2) == doctest::Approx(-k * area).epsilon(1e-9));
  // Tilt about x through the moment point (origin): each face's depth changes by w y, so
  // dM_x/dw_x = -K/h sum A y^2; the two terms of the turning force (lever z of the raised plate,
  // force turning with the normal) cancel.
  double second_moment = 0;
  for (std::size_t i = 0; i < pair.casting.face_count(); ++i)
    second_moment +=
        pair.casting.areas()[i] * pair.casting.centroids()[i].y * pair.casting.centroids()[i].y;
  CHECK(s.matrix(3, 3) == doctest::Approx(-k * second_moment).epsilon(1e-9));
  CHECK(s.matrix(2, 3) ==
        doctest::Approx(0).scale(k * area * 1e-9));  // symmetric plate: no coupling
  CHECK(s.grazing_faces == 0);
}

TEST_CASE(
    "contact stiffness equals central differences: sphere on a layer, both laws, both layer "
    "models") {
  // A smooth target (fine sphere cap) tilted and off-centre, moment point away from the origin.
  // Measured 2e-10 to 5e-10 of each block's largest entry (steps of 0.1 um / 1 urad: almost no
  // hit crosses a target edge within a step); tolerance 1e-7, which still leaves room for
  // rounding on other compilers and catches any wrong term (those are O(1)).
  for (PressureLaw law : {PressureLaw::linear, PressureLaw::logarithmic})
    for (LayerModel layers : {LayerModel::lumped, LayerModel::two_layer}) {
      auto plate = make_height_field<double>(-0.012, 0.012, -0.012, 0.012, 60, 60,
                                             [](double, double) { return 0.0; });
      auto cap = make_sphere_cap<double>(0.05, 0.05 - 0.0006, 0.012, 240);
      ContactConfig<double> cfg;
      cfg.law = law;
      cfg.layers = layers;
      cfg.min_proximity = 0;
      cfg.max_proximity = 0.003;
      cfg.moment_point = {0.002, -0.001, 0.01};
      const auto pair =
          make_contact_pair(seq, std::move(plate), std::move(cap), Layer<double>{10e6, 0.45, 0.002},
                            Layer<double>{6e6, 0.4, 0.0025}, cfg);
      Pose<double> pose = Pose<double>::Identity();
      pose.translate(Eigen::Vector3d(0.0015, -0.001, 0.0001));
      pose.rotate(Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 0.5, 0).normalized()));
      const FdComparison c = compare_with_fd(pair, pose, 1e-7, 1e-6);
      REQUIRE(c.contacting_faces > 200);
      MESSAGE("sphere, law " << int(law) << " layers " << int(layers)
                             << ": stiffness vs central differences " << c.error);
      INFO(c.matrices);
      CHECK(c.error < 1e-7);
      CHECK(c.stiffness_faces == c.contacting_faces);
    }
}

TEST_CASE("contact stiffness equals central differences on the synthetic knee (tibia on femur)") {
  // Coarser, curved, faceted target: hits cross target edges inside the step (the analytic
  // derivative holds them on their triangle), so the tolerance is 0.2 % of each block's largest
  // entry (measured: see the MESSAGE); a sign or lever-arm error is O(1).
  const auto knee = make_synthetic_knee<double>(10.0);
  ContactConfig<double> cfg;
  cfg.law = PressureLaw::logarithmic;
  cfg.min_proximity = -0.003;
  cfg.max_proximity = 0.006;
  auto pair = make_contact_pair(seq, knee.tibia_cartilage, knee.femur_cartilage, Layer<double>{},
                                Layer<double>{}, cfg);
  // Uniform thickness here: with per-face thickness the pressure also jumps where a hit crosses
  // onto a target face of another thickness, a derivative the analytic stiffness leaves out by
  // design (each hit stays on its triangle, thickness included); measured on this knee with the
  // generating thickness fields it is up to 1.1 % of a block's largest entry, in the ML terms.
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0.001, 0.0008, 0.0005));
  pose.rotate(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()));  // ~17 degrees of flexion
  pose.rotate(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()));
  const FdComparison c = compare_with_fd(pair, pose, 2e-7, 2e-6);
  REQUIRE(c.contacting_faces > 500);
  MESSAGE("synthetic knee 10 tri/mm^2: " << c.stiffness_faces
                                         << " faces, stiffness vs central differences " << c.error);
  INFO(c.matrices);
  CHECK(c.error < 2e-3);
  ContactFields<double> f;
  evaluate(pair, pose, f);
  CHECK(contact_stiffness(pair, pose, f).matrix(1, 1) <
        0);  // pushing the tibia up (+y) into the femur pushes it back down harder
}

TEST_CASE("contact stiffness: no contact is zero; fields from another pair are rejected") {
  auto plate =
      make_height_field<double>(-0.01, 0.01, -0.01, 0.01, 8, 8, [](double, double) { return 0.0; });
  auto cap = make_sphere_cap<double>(0.05, 0.05 + 0.001, 0.01, 16);  // 1 mm gap
  ContactConfig<double> cfg;
  cfg.min_proximity = -0.003;
  cfg.max_proximity = 0.003;
  const auto pair = make_contact_pair(seq, std::move(plate), std::move(cap), Layer<double>{},
                                      Layer<double>{}, cfg);
  ContactFields<double> f;
  evaluate(pair, Pose<double>::Identity(), f);
  const auto s = contact_stiffness(pair, Pose<double>::Identity(), f);
  CHECK(s.faces == 0);
  CHECK(s.matrix.isZero(0));
  f.pressure.pop_back();
  CHECK(test::error_of([&] {
          (void)contact_stiffness(pair, Pose<double>::Identity(), f);
        }).find("evaluate the pair") != std::string::npos);
}

TEST_CASE("StiffnessAccumulator: each face's terms equal the Eigen block formulas; merge adds") {
  // The accumulator (one definition for the CPU and the GPU) against the derivative written with
  // Eigen's blocks on random faces: the same terms evaluated in the same order, so the tolerance
  // is a few ulps of the largest entry (an omitted term or a sign is O(1)).
  using V = Eigen::Vector3d;
  using M3 = Eigen::Matrix3d;
  auto skew = [](const V& a) {
    M3 s;
    s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return s;
  };
  std::mt19937 gen(17);
  struct {
    std::mt19937& g;
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  } rng{gen};
  StiffnessAccumulator<double> acc, first, second;
  Mat6 reference = Mat6::Zero();
  const V mp(0.01, -0.02, 0.005);
  for (int face = 0; face < 200; ++face) {
    const V n = V(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0).normalized();
    const V m = V(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), -1.0).normalized();
    const V c(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.01, 0.01));
    const double p = rng.uniform(1e5, 5e6), slope = rng.uniform(1e8, 1e10),
                 a = rng.uniform(1e-7, 1e-6), d = rng.uniform(0, 1e-3);
    const double nm = n.dot(m);
    const V r = c - mp, gv = m / nm, gw = (r.cross(m) + (-d) * n.cross(m)) / nm, F = -p * a * n;
    const M3 dFv = -a * slope * n * gv.transpose();
    const M3 dFw = -a * slope * n * gw.transpose() + a * p * skew(n);
    reference.block<3, 3>(0, 0) += dFv;
    reference.block<3, 3>(0, 3) += dFw;
    reference.block<3, 3>(3, 0) += -skew(F) + skew(r) * dFv;
    reference.block<3, 3>(3, 3) += skew(F) * skew(r) + skew(r) * dFw;
    const auto v3 = [](const V& x) { return Vec3<double>{x.x(), x.y(), x.z()}; };
    acc.add_contact(v3(n), v3(c), v3(m), v3(mp), p, slope, a, d);
    (face < 100 ? first : second).add_contact(v3(n), v3(c), v3(m), v3(mp), p, slope, a, d);
  }
  first.merge(second);
  const double scale = reference.cwiseAbs().maxCoeff();
  double worst = 0, worst_merged = 0;
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) {
      worst = std::max(worst, std::abs(acc(i, k) - reference(i, k)) / scale);
      worst_merged = std::max(worst_merged, std::abs(first(i, k) - reference(i, k)) / scale);
    }
  MESSAGE("accumulator vs Eigen blocks: " << worst << ", two halves merged: " << worst_merged);
  CHECK(acc.faces == 200);
  CHECK(first.faces == 200);
  CHECK(worst < 1e-14);
  CHECK(worst_merged < 1e-12);
  // A ray parallel to its hit plane (and a NaN normal) is counted as grazing, not summed.
  StiffnessAccumulator<double> g;
  g.add_contact({1, 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 1e6, 1e9, 1e-6, 1e-4);
  g.add_contact({std::nan(""), 0, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 1e6, 1e9, 1e-6, 1e-4);
  CHECK(g.grazing == 2);
  CHECK(g.faces == 0);
  CHECK(g(0, 0) == 0);
}
