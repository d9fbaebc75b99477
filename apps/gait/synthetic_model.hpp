#pragma once
/// The built-in knee: the library's synthetic knee (raycontact/mesh/synthetic_knee.hpp) with 18
/// ligament bundles and 19 muscle lines (every muscle of the Lenhart 2015 model that crosses the
/// knee, the hip's and the ankle's main ones) placed on its geometry (millimetres below, in the
/// frame of the body each point is fixed in; see apps/gait/README.md for the sources of the
/// stiffnesses and forces). Nothing here is fitted to the paper's results.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/geometry/eigen_interop.hpp>
#include <raycontact/synthetic/synthetic_knee.hpp>

#include "knee.hpp"

namespace gait {

/// The normative gait's cycle duration (s), for the damping's time step and the synthetic knee's
/// time axis: 1.1 s, a typical self-selected walking stride (the Lenhart trial's is 1.06 s).
constexpr double kNormativeCycleSeconds = 1.1;

/// The synthetic knee's damping: JAM's example values over a normative cycle of `frames` frames;
/// returns CycleSettings::frame_dt.
inline double use_synthetic_damping(SolverOptions& opt, int frames) {
  opt.damping = kComakExampleDamping;
  return kNormativeCycleSeconds / (frames - 1);
}

namespace detail {
inline SegmentPoint mm(int segment, double x, double y, double z) {
  return {segment, Vec3(x, y, z) * 1e-3};
}
}  // namespace detail

/// The synthetic leg around the knee: a pelvis on the femur at the hip centre and a foot on the
/// tibia at the ankle centre (the Lenhart model's distances, rounded), posed by the hip and ankle
/// angles of each frame (OpenSim's conventions for the right leg: hip flexion about z, then
/// adduction about x, then rotation about y, the femur in the pelvis; ankle dorsiflexion about
/// the tibia's z). Segment frames: the pelvis at the hip centre, the foot at the ankle centre,
/// both parallel to the femur and tibia frames at zero angles.
enum SyntheticSegment : int { pelvis = 3, foot = 4 };
inline const Vec3 kHipCentre{0.006, 0.374, 0.001};  // femur frame (m)
inline const Vec3 kAnkleCentre{-0.004, -0.403, 0};  // tibia frame (m)

/// The primary coordinates the synthetic leg's muscles balance besides knee flexion.
inline const std::vector<std::string> kSyntheticPrimary{"hip_flex_r", "hip_add_r", "ankle_flex_r"};

/// The synthetic femur's orientation in the pelvis (and in ground: the pelvis is upright) at hip
/// flexion and adduction (rad): flexion about z, then adduction about x.
inline Eigen::Matrix3d synthetic_hip_rotation(double flexion, double adduction) {
  return (Eigen::AngleAxisd(flexion, Vec3::UnitZ()) * Eigen::AngleAxisd(adduction, Vec3::UnitX()))
      .toRotationMatrix();
}

/// Segment poses in their solved bodies at hip flexion, hip adduction and ankle dorsiflexion
/// (rad), in the order of kSyntheticPrimary.
inline Posture synthetic_posture(const std::vector<double>& angle) {
  const Eigen::Matrix3d hip = synthetic_hip_rotation(angle.at(0), angle.at(1));
  Posture p;
  p.segment.assign(5, Pose::Identity());
  // A point x_p of the pelvis is x_f = hip centre + R^T x_p in the femur (R: femur in pelvis).
  p.segment[pelvis].linear() = hip.transpose();
  p.segment[pelvis].translation() = kHipCentre;
  p.segment[foot].linear() = Eigen::AngleAxisd(angle.at(2), Vec3::UnitZ()).toRotationMatrix();
  p.segment[foot].translation() = kAnkleCentre;
  return p;
}

/// Ligaments and muscles of the synthetic knee and leg (its bodies' frames as in
/// synthetic_knee.hpp).
inline void add_synthetic_soft_tissue(Model& m) {
  using detail::mm;
  auto lig = [&](const std::string& name, std::vector<SegmentPoint> path, double k) {
    m.ligaments.push_back({name, LinePath{std::move(path), {}}, Blankevoort{k, 0, 0.06, 0.003}});
  };
  // Cruciates in the notch (z in (-8, 9)), collaterals on the epicondyles (near the flexion axis,
  // so nearly isometric), posterior capsule, patellar tendon, patellar retinacula.
  lig("aACL", {mm(femur, -3, -4, 8), mm(tibia, 11, -23, -3)}, 5000);
  lig("pACL", {mm(femur, -6, -5, 8), mm(tibia, 6, -23, 1)}, 5000);
  lig("aPCL", {mm(femur, 4, -5, -6), mm(tibia, -17, -27, -1)}, 9000);
  lig("pPCL", {mm(femur, 1, -7, -6), mm(tibia, -20, -28, 1)}, 9000);
  lig("sMCLa", {mm(femur, 2, 2, -38), mm(tibia, 10, -65, -28)}, 2750);
  lig("sMCLp", {mm(femur, -5, 2, -38), mm(tibia, 2, -65, -29)}, 2750);
  lig("dMCL", {mm(femur, -2, -6, -37), mm(tibia, -2, -30, -35)}, 2000);
  lig("PCAPm", {mm(femur, -27, 0, -20), mm(tibia, -24, -30, -20)}, 1000);
  lig("PCAPl", {mm(femur, -27, 0, 20), mm(tibia, -22, -30, 20)}, 1000);
  lig("PTm", {mm(patella, -4, -17, -6), mm(tibia, 30, -52, -4)}, 60000);
  lig("PTl", {mm(patella, -4, -17, 6), mm(tibia, 30, -52, 6)}, 60000);
  lig("MPFL", {mm(patella, -6, 4, -19), mm(femur, 0, 2, -38)}, 1000);
  lig("LPFL", {mm(patella, -6, 4, 19), mm(femur, -2, 2, 36)}, 1000);
  // Lateral soft tissue as the Lenhart model's: four LCL bundles from the lateral epicondyle to
  // the fibular head (600 N each, 6 % reference strain) and the iliotibial band from the iliac
  // crest over the greater trochanter to Gerdy's tubercle (10,000 N, 2 % reference strain).
  lig("LCL1", {mm(femur, -4, 2, 35), mm(tibia, -11, -48, 38)}, 600);
  lig("LCL2", {mm(femur, -4, 5, 36), mm(tibia, -14, -51, 39)}, 600);
  lig("LCL3", {mm(femur, -2, 3, 37), mm(tibia, -11, -51, 39)}, 600);
  lig("LCL4", {mm(femur, -2, 6, 36), mm(tibia, -11, -53, 39)}, 600);
  lig("ITB", {mm(pelvis, -17, 136, 27), mm(femur, -4, 370, 57), mm(tibia, 17, -40, 33)}, 10000);
  // Reference strains at the model pose (full extension, hip and ankle at zero): cruciates,
  // medial collaterals and capsule slightly taut, PCL slack in extension, tendon at its slack
  // length, retinacula slack; LCL and ITB as in Lenhart.
  set_slack_from_reference(m, {0.03, 0.03, -0.08, -0.06, 0.02, 0.02, 0.0, 0.03, 0.03, 0.0, 0.0,
                               -0.02, -0.02, 0.06, 0.06, 0.06, 0.06, 0.02});

  // Muscles. Knee: the team's attachments near the knee, max isometric forces of Arnold et al.
  // 2010. Hip and ankle: origins and insertions away from the knee from the Lenhart model at its
  // model pose (relative to its hip and ankle centres, rounded to 1 mm), with its max isometric
  // forces; muscles it splits into bundles are one line each here (forces summed), and no wrap
  // surfaces (via points only).
  auto mus = [&](const std::string& name, std::vector<SegmentPoint> path, double f0) {
    m.muscles.push_back({name, LinePath{std::move(path), {}}, f0});
  };
  mus("vasmed", {mm(femur, 12, 150, -12), mm(patella, -5, 16, -7)}, 1294);
  mus("vaslat", {mm(femur, 12, 150, 18), mm(patella, -5, 16, 7)}, 1871);
  mus("vasint", {mm(femur, 18, 150, 2), mm(patella, -5, 17, 0)}, 1365);
  mus("recfem", {mm(pelvis, 38, 42, 19), mm(femur, 30, 150, 0), mm(patella, -4, 17, 0)}, 1169);
  mus("medham", {mm(pelvis, -51, -37, -19), mm(tibia, -22, -25, -30), mm(tibia, -12, -45, -28)},
      1698);  // semimem + semiten
  mus("bflh", {mm(pelvis, -58, -43, -22), mm(tibia, -20, -30, 34), mm(tibia, -10, -48, 37)}, 705);
  mus("bfsh", {mm(femur, 10, 180, 23), mm(tibia, -20, -30, 34), mm(tibia, -10, -48, 37)}, 632);
  mus("medgas", {mm(femur, -20, 12, -22), mm(tibia, -36, -60, -20), mm(foot, -45, -11, 3)}, 1558);
  mus("latgas", {mm(femur, -20, 12, 22), mm(tibia, -36, -60, 20), mm(foot, -45, -11, 3)}, 683);
  // Hip.
  mus("glmax",
      {mm(pelvis, -91, 93, -37), mm(pelvis, -94, 19, 5), mm(femur, -36, 320, 24),
       mm(femur, -9, 280, 40)},
      3711);                                                                  // glmax1-3
  mus("glmed_a", {mm(pelvis, 14, 109, 48), mm(femur, -15, 363, 53)}, 3242);   // glmed1, glmin1-2
  mus("glmed_p", {mm(pelvis, -53, 96, -21), mm(femur, -21, 370, 50)}, 3297);  // glmed2-3, glmin3
  mus("iliopsoas",
      {mm(pelvis, -3, 133, -17), mm(pelvis, 51, 20, -6), mm(femur, 3, 322, 14),
       mm(femur, -6, 315, 19)},
      4404);                                                                  // iliacus, psoas
  mus("adductors", {mm(pelvis, 33, -20, -71), mm(femur, 6, 210, 24)}, 2000);  // addbrev, long, mag
  // The knee-crossing muscles of the pes anserinus and the iliotibial tract (2026-12-22): every
  // path point from the Lenhart model at its model pose, relative to its hip centre (pelvis,
  // femur) and to tibia_proximal_r (tibia: tibia_r + 6 mm anterior, as the ankle centre above),
  // via points only.
  mus("tfl", {mm(pelvis, 30, 106, 56), mm(femur, 33, 282, 56), mm(tibia, 17, -41, 35)}, 155);
  mus("sart", {mm(pelvis, 44, 67, 34), mm(femur, 3, 44, -38), mm(tibia, -19, -40, -37), mm(tibia, -10, -60, -27),
               mm(tibia, 20, -82, -3)}, 113.5);
  mus("grac", {mm(pelvis, 11, -54, -63), mm(tibia, -13, -48, -30), mm(tibia, 8, -70, -16)}, 137.3);
  // Ankle.
  mus("soleus", {mm(tibia, -2, -92, 10), mm(foot, -45, -11, 3)}, 3586);
  mus("tibant", {mm(tibia, 22, -132, 16), mm(tibia, 29, -369, -13), mm(foot, 68, -25, -23)}, 674);
  // COMAK's cost weights each squared activation by the muscle's volume l0 Fmax / 350 kPa
  // (solver.hpp: MuscleCost::comak). Optimal fibre lengths l0 (m) of the Lenhart 2015 model
  // (data/lenhart2015/lenhart2015.osim, the `_r` muscles of the same names), with this model's
  // forces; a muscle that lumps several of the Lenhart model's has their volumes summed, its
  // bundles' forces split as above (medham: Arnold 2010's semimembranosus 1,288 N and
  // semitendinosus 410 N; the others: the Lenhart model's own bundle forces).
  const std::vector<std::pair<const char*, std::vector<std::pair<double, double>>>> bundles{
      {"vasmed", {{0.089013721845643184, 1294}}},
      {"vaslat", {{0.091523166063757183, 1871}}},
      {"vasint", {{0.091100821757700082, 1365}}},
      {"recfem", {{0.070966782608117437, 1169}}},
      {"medham", {{0.063683424195466021, 1288}, {0.17949047456539649, 410}}},
      {"bflh", {{0.090223873593504186, 705}}},
      {"bfsh", {{0.10383225913531322, 632}}},
      {"medgas", {{0.051063432460438374, 1558}}},
      {"latgas", {{0.05895434127217148, 683}}},
      {"glmax", {{0.15446898667438008, 1092.2}, {0.16298228839799664, 1561}, {0.17258995491918033, 1058.2}}},
      {"glmed_a", {{0.075963740077416547, 1762.2}, {0.068272707380353154, 720}, {0.055773390716439795, 760}}},
      {"glmed_p", {{0.076068949911587733, 1033}, {0.078254726874388864, 1404}, {0.03831493034804203, 860}}},
      {"iliopsoas", {{0.1120883185888779, 2487.6}, {0.12329696106258366, 1916}}},
      {"adductors",
       {{0.10463770501709857, 303.7}, {0.10293757599702238, 399.5}, {0.1119573343808325, 324.2},
        {0.13041476997913204, 324.2}, {0.16174126038329398, 324.2}, {0.14198799416063607, 324.2}}},
      {"soleus", {{0.04436373983187291, 3586}}},
      {"tibant", {{0.068864623420839113, 674}}},
      {"tfl", {{0.09071373110273924, 155}}},
      {"sart", {{0.38651764683799261, 113.5}}},
      {"grac", {{0.21126978228147855, 137.3}}}};
  for (Muscle& mu : m.muscles) {
    for (const auto& [name, parts] : bundles)
      if (mu.name == name)
        for (const auto& [l0, f0] : parts) mu.volume += l0 * f0 / kComakSpecificTension;
    // Without a volume the solver's automatic cost would fall back to the plain sum of squares.
    if (!(mu.volume > 0)) throw raycontact::Error("synthetic knee: muscle " + mu.name + " has no volume");
  }
  m.primary = kSyntheticPrimary;
}

/// The built-in model at `density` triangles/mm^2.
inline Model make_synthetic_model(double density = 2.6) {
  const auto knee = raycontact::make_synthetic_knee<double>(density);
  Model m;
  m.name = "synthetic knee";
  m.body_mass = 61;  // kg: the built-in subject
  m.add_solved_segments();
  m.segments.push_back({"pelvis", femur});
  m.segments.push_back({"foot", tibia});
  m.default_posture = synthetic_posture({0, 0, 0});
  m.contact_source =
      "the example's: log law, E = 5 MPa, nu = 0.45, generated thickness, window -2..8 mm";
  m.patella_offset = m.patella_default = raycontact::to_eigen(knee.patella_origin);
  const auto cfg = paper_contact_config();
  m.tf_pair = raycontact::make_contact_pair(
      raycontact::seq, knee.tibia_cartilage, knee.femur_cartilage, paper_layer(), paper_layer(), cfg,
      {knee.tibia_thickness, knee.femur_thickness, knee.tibia_region, 2});
  m.pf_pair = raycontact::make_contact_pair(raycontact::seq, knee.patella_cartilage,
                                            knee.femur_cartilage, paper_layer(), paper_layer(), cfg,
                                            {knee.patella_thickness, knee.femur_thickness, {}, 1});
  // Plateau outlines: the synthetic plateaus' ellipses (tibia frame).
  const raycontact::SyntheticKneeParams p;
  for (const auto& pl : {p.medial_plateau, p.lateral_plateau}) {
    std::vector<Vec3> ring;
    for (int i = 0; i <= 64; ++i) {
      const double a = 2 * raycontact::pi<double> * i / 64;
      const double dx = pl.half_ap * std::cos(a), dz = pl.half_ml * std::sin(a);
      ring.push_back(1e-3 * Vec3(pl.x + dx, pl.y0, pl.z + dz));
    }
    m.plateau_outline.push_back(ring);
  }
  add_synthetic_soft_tissue(m);
  return m;
}

}  // namespace gait
