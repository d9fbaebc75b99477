// Module opensim: the .osim reader, forward kinematics and path wrapping.
#include <cmath>
#include <fstream>
#include <string>

#include <doctest/doctest.h>

#include <raycontact/opensim.hpp>

#include "helpers.hpp"

namespace os = raycontact::opensim;
using V3 = Eigen::Vector3d;

namespace {

const std::string& lenhart_osim() {
  static const std::string p = std::string(RAYCONTACT_KNEE_DIR) + "/lenhart2015.osim";
  return p;
}

/// Shortest path from p to s outside a convex surface, by brute force: a polyline of k interior
/// points relaxed towards its neighbours' midpoints (the gradient flow of the path's energy) and
/// pushed back out of the surface (`outside` moves a point onto it), started on the side `bias`.
template <class Outside>
double relaxed_path(const V3& p, const V3& s, const V3& bias, Outside outside, int k = 60) {
  std::vector<V3> x(std::size_t(k + 2));
  for (int i = 0; i <= k + 1; ++i) {
    const double t = double(i) / (k + 1);
    x[std::size_t(i)] = (1 - t) * p + t * s + 4 * t * (1 - t) * bias;
    x[std::size_t(i)] = outside(x[std::size_t(i)]);
  }
  x.front() = p;
  x.back() = s;
  for (int it = 0; it < 40000; ++it)
    for (int i = 1; i <= k; ++i)
      x[std::size_t(i)] = outside(0.5 * (x[std::size_t(i - 1)] + x[std::size_t(i + 1)]));
  double l = 0;
  for (int i = 1; i <= k + 1; ++i) l += (x[std::size_t(i)] - x[std::size_t(i - 1)]).norm();
  return l;
}

}  // namespace

TEST_CASE("opensim: the Lenhart model is read whole, and what is not understood is named") {
  REQUIRE_KNEE();
  const os::Model m = os::read_model(lenhart_osim());
  CHECK(m.bodies.size() == 26);  // ground + 25
  CHECK(m.muscles.size() == 44);
  CHECK(m.ligaments.size() == 76);
  CHECK(m.springs.size() == 12);
  REQUIRE(m.contact_forces.size() == 2);
  CHECK(m.contact_meshes.size() == 3);
  const os::ContactForce& tf = m.contact_forces[std::size_t(m.contact_force("tf_contact"))];
  CHECK(m.contact_meshes[std::size_t(tf.casting)].name == "tibia_cartilage");
  CHECK(m.contact_meshes[std::size_t(tf.target)].name == "femur_cartilage");
  CHECK(tf.linear);
  CHECK(tf.max_proximity == doctest::Approx(0.02));
  CHECK(m.contact_meshes[std::size_t(tf.casting)].elastic_modulus == doctest::Approx(1e7));
  CHECK(m.resolve_file(m.contact_meshes[0].mesh_file).find(".stl") != std::string::npos);
  // The model's whole mass (the subject's), and the wraps with their quadrants.
  CHECK(m.total_mass() == doctest::Approx(62.0).epsilon(0.02));
  const auto wrap = [&](const std::string& n) {
    for (const auto& w : m.wraps)
      if (w.name == n) return w;
    FAIL("no wrap " << n);
    return raycontact::WrapObject{};
  };
  CHECK(wrap("KnExt_at_fem_r").quadrant_axis == 0);
  CHECK(wrap("KnExt_at_fem_r").quadrant_sign == 1);
  CHECK(wrap("Gastroc_at_Shank_r").quadrant_axis == 1);
  CHECK(wrap("Gastroc_at_Shank_r").quadrant_sign == -1);
  CHECK(wrap("Capsule_r").quadrant_axis == -1);
  CHECK(m.unsupported.empty());  // every element of this model is understood
}

TEST_CASE("opensim: forward kinematics at the default pose equals the chain composed by hand") {
  REQUIRE_KNEE();
  const os::Model m = os::read_model(lenhart_osim());
  std::vector<double> q = m.default_coordinates();
  auto at = [&](const char* b) { return os::body_poses(m, q)[std::size_t(m.body(b))]; };
  // ground -> pelvis (pelvis_ty 0.969) -> hip offset -> femur_r -> weld offset -> femur_distal_r
  // -> knee at zero -> tibia_proximal_r -> weld offset (0.006, 0, 0) -> tibia_r.
  const V3 hip(-0.06729784863619219, -0.083241463212077774, 0.092391637387735592);
  const V3 femur_distal = V3(0, 0.969, 0) + hip +
                          V3(-0.0055513564376633642, -0.37418143637169787, -0.0011706232813375212);
  CHECK((at("femur_r").translation() - (V3(0, 0.969, 0) + hip)).norm() < 1e-12);
  CHECK((at("femur_distal_r").translation() - femur_distal).norm() < 1e-12);
  CHECK((at("tibia_r").translation() - (femur_distal + V3(0.006, 0, 0))).norm() < 1e-12);
  CHECK((at("patella_r").translation() - (femur_distal + V3(0.053, 0.005, 0.004))).norm() < 1e-12);
  // The ankle offset is in tibia_r: talus at tibia_r + (-0.01008, -0.40331, 0) at zero angles.
  CHECK((at("talus_r").translation() - at("tibia_r").translation() -
         V3(-0.010082668143607483, -0.40330672574429932, 0))
            .norm() < 1e-12);

  // Joints reuse frame names: hip_l's pelvis_offset is its own (z < 0), not hip_r's.
  CHECK((at("femur_l").translation() - V3(0, 0.969, 0) - V3(hip.x(), hip.y(), -hip.z())).norm() <
        1e-12);
  CHECK(m.frame("hip_l/pelvis_offset") >= 0);
  CHECK(m.frame("pelvis_torso/pelvis_offset") >= 0);
  // The knee's spatial transform: R = Rz(-flex) Rx(add) Ry(rot), translation in the parent.
  const double flex = 0.7, add = 0.05, rot = -0.1;
  q[std::size_t(m.coordinate("knee_flex_r"))] = flex;
  q[std::size_t(m.coordinate("knee_add_r"))] = add;
  q[std::size_t(m.coordinate("knee_rot_r"))] = rot;
  q[std::size_t(m.coordinate("knee_tx_r"))] = 0.004;
  q[std::size_t(m.coordinate("knee_ty_r"))] = -0.002;
  const raycontact::Pose<double> rel = at("femur_distal_r").inverse() * at("tibia_proximal_r");
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(-flex, V3::UnitZ()) * Eigen::AngleAxisd(add, V3::UnitX()) *
       Eigen::AngleAxisd(rot, V3::UnitY()))
          .toRotationMatrix();
  CHECK((rel.linear() - r).norm() < 1e-12);
  CHECK((rel.translation() - V3(0.004, -0.002, 0)).norm() < 1e-12);
  // Hip flexion turns the femur about the pelvis' z through the hip centre.
  q = m.default_coordinates();
  q[std::size_t(m.coordinate("hip_flex_r"))] = 0.5;
  const V3 d = at("femur_distal_r").translation() - at("femur_r").translation();
  const V3 d0 = femur_distal - (V3(0, 0.969, 0) + hip);
  CHECK((d - Eigen::AngleAxisd(0.5, V3::UnitZ()) * d0).norm() < 1e-12);
}

TEST_CASE("opensim: joint_coordinates inverts a joint (the knee and patella from two bone poses)") {
  // The Lenhart knee_r and pf_r CustomJoints at a flexed, rotated, translated pose: the body poses
  // forward kinematics gives, solved back from zero, return the coordinates to 1e-10 (Gauss-Newton
  // converges quadratically; the limit is the finite-difference Jacobian's round-off on the step).
  const os::Model m = os::read_model(lenhart_osim());
  std::vector<double> q = m.default_coordinates();
  const auto set = [&](const char* n, double v) { q[std::size_t(m.coordinate(n))] = v; };
  set("knee_flex_r", 0.9), set("knee_add_r", 0.05), set("knee_rot_r", -0.12);
  set("knee_tx_r", 0.002), set("knee_ty_r", -0.001), set("knee_tz_r", 0.0015);
  set("pf_flex_r", 0.6), set("pf_rot_r", 0.04), set("pf_tilt_r", -0.07);
  set("pf_tx_r", 0.03), set("pf_ty_r", -0.02), set("pf_tz_r", 0.004);
  const std::vector<raycontact::Pose<double>> x = os::body_poses(m, q);
  for (const char* joint : {"knee_r", "pf_r"}) {
    const os::Joint& j = m.joints[std::size_t(m.joint(joint))];
    const raycontact::Pose<double> rel = x[std::size_t(j.parent_body)].inverse() * x[std::size_t(j.child_body)];
    std::vector<double> solved = m.default_coordinates();
    const double residual = os::joint_coordinates(m, m.joint(joint), rel, solved);
    double worst = 0;
    for (int c : j.coordinates) worst = std::max(worst, std::abs(solved[std::size_t(c)] - q[std::size_t(c)]));
    MESSAGE(std::string(joint), ": coordinates to ", worst, ", pose residual ", residual);
    CHECK(worst < 1e-10);
    CHECK(residual < 1e-12);
  }
  std::vector<double> w = m.default_coordinates();
  CHECK_THROWS_AS(os::joint_coordinates(m, m.joint("femur_femur_distal_r"), raycontact::Pose<double>::Identity(), w),
                  raycontact::Error);
}

TEST_CASE("opensim: body transforms (JAM's measured poses) read, and bad ones refused by row and body") {
  const std::string dir = std::string(RAYCONTACT_KNEE_DIR) + "/../jam-resources/dynamic_mri";
  const os::BodyTransforms bt = os::read_body_transforms(dir + "/passive_body_transformations.sto");
  CHECK(bt.time.size() == 60);
  CHECK(bt.bodies == std::vector<std::string>{"femur_distal_r", "tibia_proximal_r", "patella_r"});
  const os::Model m = os::read_model(lenhart_osim());
  const os::MeasuredJoint tf = os::transform_coordinates(m, bt, "knee_r");
  CHECK(tf.worst_residual < 1e-9);
  CHECK(tf.jumps.empty());
  CHECK(tf.largest_step_degrees > 0.1);  // the knee moves
  CHECK_THROWS_AS(os::transform_coordinates(m, bt, "ankle_r"), raycontact::Error);  // no talus poses
  // the elastic trial's patella: a tracking failure, listed row by row
  const os::MeasuredJoint pf =
      os::transform_coordinates(m, os::read_body_transforms(dir + "/elastic_body_transformations.sto"), "pf_r");
  CHECK(pf.jumps.size() == 9);
  CHECK(pf.largest_step_degrees > 150);
  const auto write = [](const std::string& path, const std::string& row) {
    std::ofstream f(path);
    f << "endheader\ntime";
    for (int k = 0; k < 16; ++k) f << "\tb_T" << k / 4 + 1 << k % 4 + 1;
    f << "\n0\t" << row << "\n1\t" << row << "\n";  // the table reader wants two rows, in time
  };
  const std::string p = "/tmp/raycontact_bad_transforms.sto";
  write(p, "-1\t0\t0\t0\t0\t1\t0\t0\t0\t0\t1\t0\t0\t0\t0\t1");  // a mirror
  CHECK_THROWS_WITH_AS(os::read_body_transforms(p), doctest::Contains("row 1, body b: the rotation"), raycontact::Error);
  write(p, "1\t0\t0\t0\t0\t1\t0\t0\t0\t0\t1\t0\t0\t0\t0.5\t1");  // last row not 0 0 0 1
  CHECK_THROWS_WITH_AS(os::read_body_transforms(p), doctest::Contains("last row"), raycontact::Error);
  write(p, "1\t0\t0\tnan\t0\t1\t0\t0\t0\t0\t1\t0\t0\t0\t0\t1");
  CHECK_THROWS_WITH_AS(os::read_body_transforms(p), doctest::Contains("not a finite number"), raycontact::Error);
  std::remove(p.c_str());
}

TEST_CASE("opensim: functions (natural spline exact on a line, C1 at its knots, natural ends)") {
  os::Function f;
  f.kind = os::Function::spline;
  f.x = {0, 0.5, 1.2, 2};
  f.y = {1, 2, 3.4, 5};  // y = 2x + 1
  f.m.assign(4, 0.0);
  for (double x : {-0.5, 0.0, 0.3, 1.0, 1.9, 2.5}) CHECK(f.value(x) == doctest::Approx(2 * x + 1));
  // A curved spline through the knots: C1 (equal slopes either side of a knot) and natural
  // (no curvature at the ends).
  pugi::xml_document doc;
  doc.load_string("<SimmSpline><x>0 1 2 3</x><y>0 1 0 2</y></SimmSpline>");
  const std::string owner = "test";
  const os::Function g = os::detail::Reader{owner}.function(doc.first_child(), owner);
  for (int i = 0; i < 4; ++i)
    CHECK(g.value(g.x[std::size_t(i)]) == doctest::Approx(g.y[std::size_t(i)]));
  const double h = 1e-5;
  for (double x : {1.0, 2.0}) {
    const double left = (g.value(x) - g.value(x - h)) / h,
                 right = (g.value(x + h) - g.value(x)) / h;
    CHECK(left == doctest::Approx(right).epsilon(1e-3));
  }
  for (double x : {0.0, 3.0})
    CHECK(std::abs(g.value(x + h) - 2 * g.value(x) + g.value(x - h)) / (h * h) < 1e-3);
}

TEST_CASE("opensim: bad models are refused with the file and the reason") {
  const std::string dir = RAYCONTACT_TEST_TMP;
  CHECK_THROWS_WITH(os::read_model(dir + "/no-such.osim"), doctest::Contains("cannot open"));
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  CHECK_THROWS_WITH(os::read_model(write("trunc.osim", "<OpenSimDocument><Model><BodySet>")),
                    doctest::Contains("XML error"));
  CHECK_THROWS_WITH(os::read_model(write("nomodel.osim", "<OpenSimDocument/>")),
                    doctest::Contains("no <OpenSimDocument><Model>"));
  const std::string head =
      "<OpenSimDocument><Model><BodySet><objects><Body name=\"a\"><mass>1</mass></Body></objects>"
      "</BodySet><JointSet><objects>";
  const std::string tail = "</objects></JointSet></Model></OpenSimDocument>";
  CHECK_THROWS_WITH(os::read_model(write(
                        "frame.osim", head +
                                          "<WeldJoint name=\"j\"><socket_parent_frame>/bodyset/zz"
                                          "</socket_parent_frame><socket_child_frame>/bodyset/a"
                                          "</socket_child_frame></WeldJoint>" +
                                          tail)),
                    doctest::Contains("frame '/bodyset/zz' does not exist"));
  CHECK_THROWS_WITH(
      os::read_model(write("nan.osim",
                           "<OpenSimDocument><Model><BodySet><objects><Body name=\"a\"><mass>nan"
                           "</mass></Body></objects></BodySet></Model></OpenSimDocument>")),
      doctest::Contains("not a finite number"));
  const os::Model ok = os::read_model(write(
      "ok.osim", head +
                     "<FreeJoint name=\"j\"><socket_parent_frame>/ground</socket_parent_frame>"
                     "<socket_child_frame>/bodyset/a</socket_child_frame></FreeJoint>" +
                     tail));
  REQUIRE(ok.unsupported.size() == 1);
  CHECK(ok.unsupported[0].find("FreeJoint j") != std::string::npos);
}

TEST_CASE("opensim: cylinder wrap equals the unrolled (helical) shortest path and brute force") {
  const double r = 0.02, d = 0.05;
  const double alpha = std::acos(r / d), tangent = std::sqrt(d * d - r * r);
  for (double beta : {2.6, 3.0}) {
    for (double h : {0.0, 0.03}) {
      const V3 p(d, 0, -h / 2), s(d * std::cos(beta), d * std::sin(beta), h / 2);
      const raycontact::WrapPath w = raycontact::wrap_cylinder(p, s, r, 1.0);
      REQUIRE(w.wrapped);
      const double run = 2 * tangent + r * (beta - 2 * alpha);
      CHECK(w.length(p, s) == doctest::Approx(std::hypot(run, h)).epsilon(1e-12));
      CHECK(std::hypot(w.t1.x(), w.t1.y()) == doctest::Approx(r));
      CHECK((w.t1 - p).dot(w.t1 - V3(0, 0, w.t1.z())) ==
            doctest::Approx(0).scale(1e-3));  // tangent
      const double brute = relaxed_path(p, s, V3(0, 0, 0), [&](V3 x) {
        const double n = std::hypot(x.x(), x.y());
        if (n < r) x.head<2>() *= r / std::max(n, 1e-12);
        return x;
      });
      // The polyline's chords cut inside the surface: brute force is shorter by O(dtheta^2).
      CHECK(w.length(p, s) == doctest::Approx(brute).epsilon(2e-4));
    }
  }
  // A segment that misses the cylinder does not wrap; an end inside does not either.
  CHECK_FALSE(raycontact::wrap_cylinder(V3(0.05, 0.03, 0), V3(-0.05, 0.03, 0), r, 1.0).wrapped);
  CHECK_FALSE(raycontact::wrap_cylinder(V3(0.01, 0, 0), V3(-0.05, 0.001, 0), r, 1.0).wrapped);
  // Beyond the cylinder's length: no wrap.
  CHECK_FALSE(raycontact::wrap_cylinder(V3(0.05, 0, 2), V3(-0.05, 0.001, 2), r, 1.0).wrapped);
  // Quadrant +y forces the path around the +y side even when -y is shorter, and wraps a segment
  // that misses the cylinder on the forbidden side.
  const V3 p(0.05, -0.001, 0), s(-0.05, -0.001, 0);
  const raycontact::WrapPath free = raycontact::wrap_cylinder(p, s, r, 1.0);
  const raycontact::WrapPath plus = raycontact::wrap_cylinder(p, s, r, 1.0, 1, 1);
  REQUIRE(free.wrapped);
  REQUIRE(plus.wrapped);
  CHECK(free.t1.y() < 0);
  CHECK(plus.t1.y() > 0);
  CHECK(plus.length(p, s) > free.length(p, s));
  CHECK(raycontact::wrap_cylinder(V3(0.05, -0.03, 0), V3(-0.05, -0.03, 0), r, 1.0, 1, 1).wrapped);
  CHECK_FALSE(raycontact::wrap_cylinder(V3(0.05, 0.03, 0), V3(-0.05, 0.03, 0), r, 1.0, 1, 1).wrapped);
}

TEST_CASE("opensim: ellipsoid wrap: exact on a sphere, near brute force on an ellipsoid") {
  // Sphere: tangent lengths plus the great-circle arc.
  const double r = 0.02, d = 0.05, beta = 2.8;
  const V3 p(d, 0, 0), s(d * std::cos(beta), d * std::sin(beta), 0);
  const raycontact::WrapPath w = raycontact::wrap_ellipsoid(p, s, V3(r, r, r));
  REQUIRE(w.wrapped);
  const double alpha = std::acos(r / d);
  CHECK(w.length(p, s) ==
        doctest::Approx(2 * std::sqrt(d * d - r * r) + r * (beta - 2 * alpha)).epsilon(1e-10));
  // Ellipsoids like the model's (condyles, 2:1 and 5:1): the planar path is within 1 % of the
  // brute-force shortest path and never shorter than it (beyond the polyline's chord error).
  for (const V3& semi : {V3(0.03, 0.018, 0.012), V3(0.0278, 0.0231, 0.1388)}) {
    const V3 a(0.06, 0.01, 0.02), b(-0.05, 0.015, -0.01);
    const raycontact::WrapPath e = raycontact::wrap_ellipsoid(a, b, semi);
    REQUIRE(e.wrapped);
    double brute = 1e300;  // the shortest of the relaxed paths started on four sides
    for (const V3& bias : {V3(0, 0.02, 0), V3(0, -0.02, 0), V3(0, 0, 0.02), V3(0, 0, -0.02)})
      brute =
          std::min(brute, relaxed_path(a, b, bias, [&](V3 x) {
                     // Onto the surface along its normal (Newton on |x / semi|^2 = 1): a
                     // radial push would bias the path on elongated surfaces.
                     for (int it = 0; it < 6 && x.cwiseQuotient(semi).squaredNorm() < 1; ++it) {
                       const V3 g = 2 * x.cwiseQuotient(semi.cwiseAbs2());
                       x -= (x.cwiseQuotient(semi).squaredNorm() - 1 - 1e-12) / g.squaredNorm() * g;
                     }
                     return x;
                   }));
    MESSAGE("ellipsoid " << semi.transpose() << ": planar " << e.length(a, b) << " brute "
                         << brute);
    CHECK(e.length(a, b) >= brute * (1 - 2e-4));
    CHECK(e.length(a, b) <= brute * 1.01);
    CHECK(e.t1.cwiseQuotient(semi).norm() == doctest::Approx(1));
    CHECK(e.t2.cwiseQuotient(semi).norm() == doctest::Approx(1));
  }
  CHECK_FALSE(raycontact::wrap_ellipsoid(V3(0.05, 0.03, 0), V3(-0.05, 0.03, 0), V3(r, r, r)).wrapped);
}

TEST_CASE("opensim: JAM's COMAK settings file (the walking example) is read as JAM reads it") {
  REQUIRE_KNEE();
  const std::string file = test::knee_dir() + "/comak/comak_settings.xml";
  const os::ComakSettings s = os::read_comak_settings(file);
  // The values as written in JAM's examples/walking/inputs/comak_settings.xml (fb77705).
  CHECK(s.start_time == 1.21);
  CHECK(s.stop_time == 2.32);
  CHECK(s.time_step == 0.01);
  CHECK(s.lowpass_filter_frequency == 6);
  CHECK(s.results_prefix == "walking");
  CHECK(s.contact_energy_weight == 0);
  CHECK(s.max_iterations == 25);
  CHECK(s.settle_at_start);
  REQUIRE(s.primary_coordinates.size() == 5);
  CHECK(s.primary_coordinates[3] == "/jointset/knee_r/knee_flex_r");
  CHECK(os::ComakSettings::name_of(s.primary_coordinates[4]) == "ankle_flex_r");
  REQUIRE(s.secondary.size() == 11);
  const os::ComakSecondaryCoordinate* rot = s.find_secondary("knee_rot_r");
  REQUIRE(rot != nullptr);
  CHECK(rot->coordinate == "/jointset/knee_r/knee_rot_r");  // the file's trailing space trimmed
  CHECK(rot->damping == 5);
  CHECK(rot->max_change == 0.05);
  CHECK(s.find_secondary("knee_ty_r")->damping == 200);
  CHECK(s.find_secondary("pf_flex_r")->damping == 0.1);
  CHECK(s.find_secondary("pf_tz_r")->damping == 30);
  CHECK(s.find_secondary("knee_flex_r") == nullptr);
  CHECK(s.cost.empty());
  CHECK(s.unsupported.empty());
  // Paths relative to the settings file's folder, as JAM resolves them.
  CHECK(s.model_file.find("..") == std::string::npos);  // normalized
  CHECK(std::filesystem::equivalent(s.model_file, test::knee_dir() + "/lenhart2015.osim"));  // the shipped layout
  CHECK(s.results_directory.find("results/comak") != std::string::npos);

  const std::string dir = RAYCONTACT_TEST_TMP;
  auto write = [&](const std::string& name, const std::string& body) {
    std::ofstream(dir + "/" + name) << "<OpenSimDocument Version=\"40000\"><COMAKTool>" << body
                                    << "</COMAKTool></OpenSimDocument>";
    return dir + "/" + name;
  };
  CHECK_THROWS_WITH(os::read_comak_settings(dir + "/no-such.xml"), doctest::Contains("cannot open (missing file?)"));
  {
    std::ofstream(dir + "/notcomak.xml") << "<OpenSimDocument><JointMechanicsTool/></OpenSimDocument>";
    CHECK_THROWS_WITH(os::read_comak_settings(dir + "/notcomak.xml"), doctest::Contains("no <OpenSimDocument><COMAKTool> element"));
  }
  CHECK_THROWS_WITH(os::read_comak_settings(write("step.xml", "<time_step>0</time_step>")),
                    doctest::Contains("time_step must be positive"));
  CHECK_THROWS_WITH(os::read_comak_settings(write("range.xml", "<start_time>2</start_time><stop_time>1</stop_time>")),
                    doctest::Contains("stop_time must be after start_time"));
  CHECK_THROWS_WITH(os::read_comak_settings(write("nan.xml", "<time_step>nan</time_step>")),
                    doctest::Contains("not a finite number"));
  CHECK_THROWS_WITH(os::read_comak_settings(write("flag.xml", "<settle_secondary_coordinates_at_start>yes"
                                                              "</settle_secondary_coordinates_at_start>")),
                    doctest::Contains("neither true nor false"));
  CHECK_THROWS_WITH(
      os::read_comak_settings(write("damp.xml", "<COMAKSecondaryCoordinateSet><objects><COMAKSecondaryCoordinate "
                                                "name=\"r\"><coordinate>/jointset/knee_r/knee_rot_r</coordinate>"
                                                "<comak_damping>-1</comak_damping></COMAKSecondaryCoordinate>"
                                                "</objects></COMAKSecondaryCoordinateSet>")),
      doctest::Contains("negative comak_damping"));
  const os::ComakSettings w = os::read_comak_settings(write(
      "weights.xml",
      "<COMAKCostFunctionParameterSet><objects><COMAKCostFunctionParameter name=\"vl\"><actuator>"
      "/forceset/vaslat_r</actuator><weight><Constant><value>2.5</value></Constant></weight>"
      "</COMAKCostFunctionParameter><COMAKCostFunctionParameter name=\"vm\"><actuator>/forceset/vasmed_r"
      "</actuator><weight><PiecewiseLinearFunction/></weight></COMAKCostFunctionParameter></objects>"
      "</COMAKCostFunctionParameterSet>"));
  REQUIRE(w.cost.size() == 2);
  CHECK(w.cost[0].actuator == "/forceset/vaslat_r");
  CHECK(w.cost[0].weight == 2.5);
  REQUIRE(w.unsupported.size() == 1);
  CHECK(w.unsupported[0].find("PiecewiseLinearFunction") != std::string::npos);
  // JAM's own muscle-weights example writes the function as <Constant name="weight"> (OpenSim's
  // form for a Function property); its 14 weights as written, its typo'd actuator kept verbatim.
  const os::ComakSettings jw = os::read_comak_settings(
      test::knee_dir() + "/comak/muscle_weights/comak_settings_muscle_weights.xml");
  REQUIRE(jw.cost.size() == 14);
  auto weight = [&](const std::string& a) {
    for (const os::ComakCostParameter& p : jw.cost)
      if (p.actuator == a) return p.weight;
    return -1.0;
  };
  CHECK(weight("/forceset/gasmed_r") == 4);
  CHECK(weight("/forceset/gaslat_r") == 7);
  CHECK(weight("/forceset/soleus_r") == 0.9);
  CHECK(weight("/forceset/recfem_r") == 3);
  CHECK(weight("/forceset/\"bflh_r") > 0);
  CHECK(jw.unsupported.empty());
}

TEST_CASE("opensim signal: the zero-phase Butterworth, the odd-reflection pad, the SimmSpline") {
  // A sine at the cut-off comes out at half its amplitude (third order, run twice), in phase; one
  // an octave below passes nearly whole (|H|^2 = 1 / (1 + 2^-6)); both after the start-up.
  const double T = 0.01, fc = 6;
  for (const std::pair<double, double>& fg : {std::pair{6.0, 0.5}, std::pair{3.0, 1 / (1 + std::pow(0.5, 6))}}) {
    const double f = fg.first, gain = fg.second;  // (clang 14 cannot capture a structured binding)
    std::vector<double> y;
    for (int i = 0; i < 2000; ++i) y.push_back(std::sin(2 * raycontact::pi<double> * f * i * T));
    const std::vector<double> out = os::lowpass_iir(y, T, fc);
    double worst = 0;
    for (int i = 500; i < 1500; ++i) worst = std::max(worst, std::abs(out[std::size_t(i)] - gain * y[std::size_t(i)]));
    INFO("f " << f << " Hz");
    CHECK(worst < 2e-3);  // the bilinear transform's warping is exact at fc; 1e-3 of start-up
  }
  CHECK_THROWS_WITH(os::lowpass_iir({1, 2, 3}, T, fc), doctest::Contains("fewer than 4"));
  CHECK_THROWS(os::lowpass_iir({1, 2, 3, 4}, 0, fc));
  // Padding continues value and slope: a line stays a line.
  const std::vector<double> p = os::pad_reflected({1, 3, 5, 7}, 3);
  CHECK(p == std::vector<double>{-5, -3, -1, 1, 3, 5, 7, 9, 11, 13});
  CHECK_THROWS(os::pad_reflected({1, 2}, 2));
  // The spline reproduces a cubic exactly (its end conditions fit the end samples' cubic), and
  // its derivatives, on uneven abscissae; outside it continues linearly.
  const std::vector<double> x{0, 0.3, 0.5, 1.1, 1.4, 2.0, 2.2};
  std::vector<double> yc;
  auto cubic = [](double t) { return 2 - t + 0.5 * t * t - 0.7 * t * t * t; };
  for (double t : x) yc.push_back(cubic(t));
  const os::CubicSpline s(x, yc);
  for (double t : {0.1, 0.5, 0.77, 1.3, 2.19}) {
    CHECK(s(t) == doctest::Approx(cubic(t)).epsilon(1e-12));
    CHECK(s(t, 1) == doctest::Approx(-1 + t - 2.1 * t * t).epsilon(1e-10));
    CHECK(s(t, 2) == doctest::Approx(1 - 4.2 * t).epsilon(1e-9));
  }
  CHECK(s(2.5) == doctest::Approx(cubic(2.2) + 0.3 * s(2.2, 1)));
  CHECK_THROWS_WITH(os::CubicSpline({0, 1, 1}, {0, 1, 2}), doctest::Contains("increase"));
}

TEST_CASE("opensim: COMAK's processed kinematics reproduced (values, speeds, accelerations)") {
  REQUIRE_KNEE();
  // JAM's walking run (fb77705) printed the kinematics it solved along: the prescribed and
  // primary coordinates are its processed input (IK resampled at 0.01 s, padded, 6 Hz low-pass,
  // SimmSpline derivatives). Ours from the same settings must give the same numbers.
  const os::ComakSettings cs = os::read_comak_settings(test::knee_dir() + "/comak/comak_settings.xml");
  const os::ComakInputs in = os::read_comak_inputs(cs);
  REQUIRE(in.motion.time.size() == 112);
  CHECK(in.motion.missing.empty());
  REQUIRE(in.loads);
  CHECK(in.loads->forces.size() == 3);
  const os::Table ref = os::read_table(test::knee_dir() + "/comak/walking_kinematics.sto");
  REQUIRE(ref.rows.size() == 112);
  for (std::size_t col = 1; col + 2 < ref.columns.size(); col += 3) {
    const std::string path = ref.columns[col].substr(0, ref.columns[col].size() - 6);  // "/value"
    const std::string name = path.substr(path.rfind('/') + 1);
    const int c = in.model.coordinate(name);
    REQUIRE(c >= 0);
    const double k = in.model.coordinates[std::size_t(c)].rotational() ? 180 / raycontact::pi<double> : 1;
    double eq = 0, eu = 0, ea = 0, ma = 0;
    for (std::size_t f = 0; f < 112; ++f) {
      CHECK(in.motion.time[f] == doctest::Approx(ref.rows[f][0]).epsilon(1e-12));
      eq = std::max(eq, std::abs(in.motion.q[f][std::size_t(c)] * k - ref.rows[f][col]));
      eu = std::max(eu, std::abs(in.motion.u[f][std::size_t(c)] * k - ref.rows[f][col + 1]));
      ea = std::max(ea, std::abs(in.motion.udot[f][std::size_t(c)] * k - ref.rows[f][col + 2]));
      ma = std::max(ma, std::abs(ref.rows[f][col + 2]));
    }
    MESSAGE(name << ": largest difference to COMAK's value " << eq << ", speed " << eu
                 << ", acceleration " << ea << " (of " << ma << ")");
    CHECK(eq < 1e-9);  // printed to 16 digits: the same arithmetic
    CHECK(eu < 1e-2);  // deg/s or m/s; 1e-11 but for the pelvis tilt and subtalar (<= 4e-3)
    // COMAK prints the accelerations its optimization reached, within its udot_tolerance of
    // the spline's: within 1 % of their range here.
    CHECK(ea < 0.01 * ma);
  }
}

TEST_CASE("opensim: external loads bound to the model; bad files refused by name") {
  REQUIRE_KNEE();
  const os::Model m = os::read_model(test::knee_dir() + "/lenhart2015.osim");
  const std::string file = test::knee_dir() + "/walking/overground_17_ext_loads.xml";
  const os::ExternalLoads el = os::read_external_loads(file, m);
  REQUIRE(el.forces.size() == 3);
  CHECK(el.forces[1].applied_to_body == "calcn_r");
  CHECK(el.forces[1].body == m.body("calcn_r"));
  // At 1.5 s (mid-stance of the right foot) the force equals the data file's columns, at its point.
  const std::vector<raycontact::Pose<double>> x = os::body_poses(m, m.default_coordinates());
  const std::vector<os::AppliedForce> f = os::external_loads_at(el, 1.5, x);
  CHECK(f[1].force.y() == doctest::Approx(el.data.at(el.data.column("ground_force_2_vy"), 1.5)));
  CHECK(f[1].point.x() == doctest::Approx(el.data.at(el.data.column("ground_force_2_px"), 1.5)));
  CHECK(f[1].force.y() > 400);
  auto write = [&](const std::string& name, const std::string& body) {
    std::ofstream(test::tmp(name)) << "<OpenSimDocument><ExternalLoads><objects>" << body
                                    << "</objects><datafile>" << test::knee_dir()
                                    << "/walking/overground_17_grf.mot</datafile></ExternalLoads></OpenSimDocument>";
    return test::tmp(name);
  };
  const std::string ok = "<force_identifier>ground_force_2_v</force_identifier>";
  CHECK_THROWS_WITH(os::read_external_loads(write("body.xml", "<ExternalForce name=\"F\"><applied_to_body>calcn_x</applied_to_body>" + ok + "</ExternalForce>"), m),
                    doctest::Contains("no body 'calcn_x'"));
  CHECK_THROWS_WITH(os::read_external_loads(write("col.xml", "<ExternalForce name=\"F\"><applied_to_body>calcn_r</applied_to_body><force_identifier>ground_force_9_v</force_identifier></ExternalForce>"), m),
                    doctest::Contains("ground_force_9_vx"));
  CHECK_THROWS_WITH(os::read_external_loads(write("none.xml", ""), m), doctest::Contains("no ExternalForce"));
  CHECK_THROWS_WITH(os::read_external_loads(test::tmp("missing_loads.xml"), m), doctest::Contains("cannot open"));
}
