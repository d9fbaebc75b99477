#pragma once
/// The built-in knee: the library's synthetic knee (raycontact/mesh/synthetic_knee.hpp) with 14
/// ligament bundles and 8 muscles placed by the team on its geometry (millimetres below, in the
/// frame of the body each point is fixed in; see examples/gait/README.md for the sources of the
/// stiffnesses and forces). Nothing here is fitted to the paper's results.
#include <cmath>
#include <string>

#include <raycontact/geometry/eigen_interop.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include "model.hpp"
#include "paths.hpp"

namespace gait {

namespace detail {
inline SegmentPoint mm(int segment, double x, double y, double z) {
  return {segment, Vec3(x, y, z) * 1e-3};
}
}  // namespace detail

/// Contact settings of the example: the paper's log law with E = 5 MPa, nu = 0.45 for both layers
/// (lumped), the thickness per face from the synthetic knee's generating fields (or a bone ray).
inline raycontact::ContactConfig<double> gait_contact_config() {
  raycontact::ContactConfig<double> c;
  c.law = raycontact::PressureLaw::logarithmic;
  c.layers = raycontact::LayerModel::lumped;
  c.min_proximity = -0.002;
  c.max_proximity = 0.008;
  return c;
}

inline raycontact::Layer<double> gait_layer(double thickness = 0.003) {
  return {5e6, 0.45, thickness};
}

/// Ligaments and muscles of the synthetic knee (its bodies' frames as in synthetic_knee.hpp).
inline void add_synthetic_soft_tissue(Model& m) {
  using detail::mm;
  auto lig = [&](const std::string& name, SegmentPoint a, SegmentPoint b, double k) {
    m.ligaments.push_back({name, LinePath{{a, b}, {}}, Blankevoort{k, 0, 0.06, 0.003}});
  };
  // Cruciates in the notch (z in (-8, 9)), collaterals on the epicondyles (near the flexion axis,
  // so nearly isometric), posterior capsule, patellar tendon, patellar retinacula.
  lig("aACL", mm(femur, -3, -4, 8), mm(tibia, 11, -23, -3), 5000);
  lig("pACL", mm(femur, -6, -5, 8), mm(tibia, 6, -23, 1), 5000);
  lig("aPCL", mm(femur, 4, -5, -6), mm(tibia, -17, -27, -1), 9000);
  lig("pPCL", mm(femur, 1, -7, -6), mm(tibia, -20, -28, 1), 9000);
  lig("sMCLa", mm(femur, 2, 2, -38), mm(tibia, 10, -65, -28), 2750);
  lig("sMCLp", mm(femur, -5, 2, -38), mm(tibia, 2, -65, -29), 2750);
  lig("dMCL", mm(femur, -2, -6, -37), mm(tibia, -2, -30, -35), 2000);
  lig("LCL", mm(femur, -4, 2, 36), mm(tibia, -12, -50, 38), 2000);
  lig("PCAPm", mm(femur, -27, 0, -20), mm(tibia, -24, -30, -20), 1000);
  lig("PCAPl", mm(femur, -27, 0, 20), mm(tibia, -22, -30, 20), 1000);
  lig("PTm", mm(patella, -4, -17, -6), mm(tibia, 30, -52, -4), 60000);
  lig("PTl", mm(patella, -4, -17, 6), mm(tibia, 30, -52, 6), 60000);
  lig("MPFL", mm(patella, -6, 4, -19), mm(femur, 0, 2, -38), 1000);
  lig("LPFL", mm(patella, -6, 4, 19), mm(femur, -2, 2, 36), 1000);
  // Reference strains at the model pose (full extension): cruciates, collaterals and capsule
  // slightly taut, PCL slack in extension, tendon at its slack length, retinacula slack.
  set_slack_from_reference(
      m, {0.03, 0.03, -0.08, -0.06, 0.02, 0.02, 0.0, 0.02, 0.03, 0.03, 0.0, 0.0, -0.02, -0.02});

  // Muscles (max isometric forces of Arnold et al. 2010). Origins of the two-joint muscles are
  // fixed in the femur frame (hip and ankle held; the example balances the knee only).
  auto mus = [&](const std::string& name, std::vector<SegmentPoint> path, double f0) {
    m.muscles.push_back({name, LinePath{std::move(path), {}}, f0});
  };
  mus("vasmed", {mm(femur, 12, 150, -12), mm(patella, -5, 16, -7)}, 1294);
  mus("vaslat", {mm(femur, 12, 150, 18), mm(patella, -5, 16, 7)}, 1871);
  mus("vasint", {mm(femur, 18, 150, 2), mm(patella, -5, 17, 0)}, 1365);
  mus("recfem", {mm(femur, 25, 400, 0), mm(patella, -4, 17, 0)}, 1169);
  mus("medham", {mm(femur, -30, 400, -10), mm(tibia, -22, -25, -30), mm(tibia, -12, -45, -28)},
      1698);  // semimem + semiten
  mus("latham", {mm(femur, -30, 400, 10), mm(tibia, -20, -30, 34), mm(tibia, -10, -48, 37)},
      1700);  // biceps long + short
  mus("medgas", {mm(femur, -20, 12, -22), mm(tibia, -36, -60, -20), mm(tibia, -45, -400, 0)}, 1558);
  mus("latgas", {mm(femur, -20, 12, 22), mm(tibia, -36, -60, 20), mm(tibia, -45, -400, 0)}, 683);
}

/// The built-in model at `density` triangles/mm^2.
inline Model make_synthetic_model(double density = 2.6) {
  const auto knee = raycontact::make_synthetic_knee<double>(density);
  Model m;
  m.name = "synthetic knee";
  m.body_mass = 61;  // kg: the built-in subject
  m.add_solved_segments();
  m.contact_source =
      "the example's: log law, E = 5 MPa, nu = 0.45, generated thickness, window -2..8 mm";
  m.patella_offset = raycontact::to_eigen(knee.patella_origin);
  const auto cfg = gait_contact_config();
  m.tf_pair = raycontact::make_contact_pair(
      raycontact::seq, knee.tibia_cartilage, knee.femur_cartilage, gait_layer(), gait_layer(), cfg,
      {knee.tibia_thickness, knee.femur_thickness, knee.tibia_region, 2});
  m.pf_pair = raycontact::make_contact_pair(raycontact::seq, knee.patella_cartilage,
                                            knee.femur_cartilage, gait_layer(), gait_layer(), cfg,
                                            {knee.patella_thickness, knee.femur_thickness, {}, 1});
  // Plateau outlines: the synthetic plateaus' ellipses (tibia frame).
  const raycontact::SyntheticKneeParams p;
  for (const auto& pl : {p.medial_plateau, p.lateral_plateau}) {
    std::vector<Vec3> ring;
    for (int i = 0; i <= 64; ++i) {
      const double a = 2 * 3.14159265358979323846 * i / 64;
      const double dx = pl.half_ap * std::cos(a), dz = pl.half_ml * std::sin(a);
      ring.push_back(1e-3 * Vec3(pl.x + dx, pl.y0, pl.z + dz));
    }
    m.plateau_outline.push_back(ring);
  }
  add_synthetic_soft_tissue(m);
  return m;
}

}  // namespace gait
