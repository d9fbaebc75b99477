// Module opensim: joint mechanics along a motion (opensim/joint_mechanics.hpp) against poses built
// by hand from the Lenhart knee's joint definition, and its bad inputs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <doctest/doctest.h>

#include <raycontact/core/constants.hpp>
#include <raycontact/opensim.hpp>
#ifdef RAYCONTACT_HAVE_HDF5
#include <raycontact/opensim/jam_h5.hpp>
#endif

#include "helpers.hpp"

namespace os = raycontact::opensim;
using raycontact::Error;

namespace {

const std::string kDir = RAYCONTACT_KNEE_DIR;
const std::string kTmp = RAYCONTACT_TEST_TMP;
constexpr double kPi = raycontact::pi<double>;

const os::Model& lenhart() {
  static const os::Model m = os::read_model(kDir + "/lenhart2015.osim");
  return m;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every occurrence of `from` in `x` replaced by `to`.
std::string replace_all(std::string x, const std::string& from, const std::string& to) {
  for (std::size_t at = x.find(from); at != std::string::npos; at = x.find(from, at + to.size()))
    x.replace(at, from.size(), to);
  return x;
}

/// The Lenhart model's text with every mesh file made absolute (so that a modified copy can live
/// in the test folder).
std::string model_text() {
  std::string x = slurp(kDir + "/lenhart2015.osim");
  for (const char* tag : {"mesh_file", "mesh_back_file"})
    x = replace_all(x, std::string("<") + tag + ">lenhart",
                    std::string("<") + tag + ">" + kDir + "/lenhart");
  return x;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = kTmp + "/" + name;
  std::ofstream(p) << text;
  return p;
}

/// A .sto of knee coordinates: one row per entry of `rows` (flex, add, rot in degrees, tx, ty, tz
/// in m), written in degrees or radians.
std::string knee_sto(const std::string& name, const std::vector<std::array<double, 6>>& rows,
                     bool degrees) {
  std::ostringstream s;
  s << "sweep\nversion=1\nnRows=" << rows.size()
    << "\nnColumns=7\ninDegrees=" << (degrees ? "yes" : "no")
    << "\nendheader\ntime\tknee_flex_r\tknee_add_r\tknee_rot_r\tknee_tx_r\tknee_ty_r\tknee_tz_r\n";
  s.precision(17);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s << 0.01 * double(i);
    for (int k = 0; k < 6; ++k) {
      const double v = rows[i][std::size_t(k)];
      s << '\t' << (k < 3 && !degrees ? v * kPi / 180 : v);
    }
    s << '\n';
  }
  return write(name, s.str());
}

/// The knee_r CustomJoint of the Lenhart model by hand: rotation Z (flexion, coefficient -1), then
/// X (adduction), then Y (rotation), body-fixed; translation along the femur's axes. Both frames
/// are the bodies themselves and the meshes sit at their bodies' origins.
raycontact::Pose<double> knee_pose(const std::array<double, 6>& q) {
  const double d = kPi / 180;
  raycontact::Pose<double> x = raycontact::Pose<double>::Identity();
  x.linear() = (Eigen::AngleAxisd(-q[0] * d, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(q[1] * d, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(q[2] * d, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  x.translation() = Eigen::Vector3d(q[3], q[4], q[5]);
  return x;
}

/// |a - b| within rel of the larger magnitude (plus a floor for zeros).
void near(double a, double b, double rel, double floor) {
  CHECK(std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + floor);
}

void near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rel, double floor) {
  CHECK((a - b).norm() <= rel * std::max(a.norm(), b.norm()) + floor);
}

void same_stats(const os::JamStats& a, const os::JamStats& b) {
  // Poses composed in a different order round differently (1e-16); a face whose depth sits on
  // the window's edge could flip, so totals are compared to 1e-9, not bit for bit.
  near(a.contact_area, b.contact_area, 1e-9, 1e-15);
  near(a.mean_pressure, b.mean_pressure, 1e-9, 1e-6);
  near(a.max_pressure, b.max_pressure, 1e-9, 1e-6);
  near(a.mean_proximity, b.mean_proximity, 1e-9, 1e-15);
  near(a.max_proximity, b.max_proximity, 1e-9, 1e-15);
  near(a.contact_force, b.contact_force, 1e-9, 1e-9);
  near(a.contact_moment, b.contact_moment, 1e-9, 1e-12);
  near(a.center_of_pressure, b.center_of_pressure, 1e-9, 1e-12);
}

}  // namespace

TEST_CASE("joint mechanics: JAM statistics by hand on a two-face mesh") {
  // Two unit right triangles in z = 0 with normals +z, one on each side of x = 0.
  const raycontact::TriangleMesh<double> mesh(
      {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {1, 3, 2}});
  const std::vector<double> prox{0.001, 0.0}, p{2e6, 0.0};
  const os::JamStats s = os::jam_stats(mesh, prox, p);
  CHECK(s.contact_area == doctest::Approx(0.5));
  CHECK(s.mean_pressure == doctest::Approx(2e6));
  CHECK(s.max_proximity == doctest::Approx(0.001));
  CHECK(s.contact_force.z() == doctest::Approx(-1e6));  // -p A n
  const Eigen::Vector3d c(-1.0 / 3, 1.0 / 3, 0);        // the first face's centroid
  CHECK((s.center_of_pressure - c).norm() < 1e-12);
  CHECK((s.contact_moment - c.cross(Eigen::Vector3d(0, 0, -1e6))).norm() < 1e-6);
  // Regions: x < 0 is region 0, x >= 0 region 1 (the second face's centroid is at x = +1/3).
  const auto r = os::jam_regions(mesh);
  CHECK(r[0] == std::vector<std::uint32_t>{0});
  CHECK(r[1] == std::vector<std::uint32_t>{1});
  // No contact: zeros, and JAM's -1 centres (never NaN).
  const os::JamStats z = os::jam_stats(mesh, {0, 0}, {0, 0});
  CHECK(z.contact_area == 0);
  CHECK(z.center_of_pressure == Eigen::Vector3d(-1, -1, -1));
  CHECK(z.mean_pressure == 0);
}

TEST_CASE("joint mechanics: a knee sweep equals evaluations at poses built by hand, deg and rad") {
  const os::Model& m = lenhart();
  const std::vector<std::array<double, 6>> rows{{0, 0, 0, 0, 0, 0},
                                                {5, 0.5, -1, 0.0005, -0.0004, 0.0002},
                                                {20, 1, 2, 0.001, -0.0012, -0.0005},
                                                {45, -1, 4, 0.002, -0.002, 0.001}};
  const os::Table deg = os::read_table(knee_sto("sweep_deg.sto", rows, true));
  const os::Table rad = os::read_table(knee_sto("sweep_rad.sto", rows, false));
  os::JointMechanicsOptions o;
  o.contacts = {"tf_contact"};
  const os::JointMechanics a = os::joint_mechanics(m, deg, o);
  const os::JointMechanics b = os::joint_mechanics(m, rad, o);
  REQUIRE(a.time.size() == rows.size());
  const os::ContactDefinition d = os::contact_definition(m, "tf_contact");
  const raycontact::ContactPair<double> pair = os::pair_of(d);
  const raycontact::ContactPair<double> swapped = os::pair_of(d, true);
  std::size_t in_contact = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const raycontact::Pose<double> x = knee_pose(rows[k]);
    raycontact::ContactFields<double> f, g;
    const auto report = raycontact::evaluate(pair, x, f);
    (void)raycontact::evaluate(swapped, raycontact::Pose<double>(x.inverse()), g);
    const os::JamStats casting = os::jam_stats(d.casting, f.depth, f.pressure);
    const os::JamStats target = os::jam_stats(d.target, g.depth, g.pressure);
    same_stats(a.contacts[0].casting[k], casting);
    same_stats(a.contacts[0].target[k], target);
    same_stats(b.contacts[0].casting[k], casting);  // radians: the same motion
    // Both frames: JAM's casting-frame force, rotated into the femur, is the library's
    // target-frame force; the target side pushes back with about the same force.
    near(x.linear() * casting.contact_force, raycontact::to_eigen(report.total.force), 1e-9, 1e-9);
    if (casting.contact_force.norm() > 100) {
      ++in_contact;
      CHECK((x.linear() * casting.contact_force + target.contact_force).norm() <
            0.2 * casting.contact_force.norm());
    }
    for (int j = 0; j < 6; ++j)
      same_stats(a.contacts[0].casting_regional[k][std::size_t(j)],
                 os::jam_stats(d.casting, f.depth, f.pressure,
                               &os::jam_regions(d.casting)[std::size_t(j)]));
  }
  CHECK(in_contact >= 2);  // the sweep is not trivially out of contact
  // The table: ForceReporter labels, one row per frame.
  const auto labels = os::column_labels(a);
  CHECK(labels[1] == "tf_contact.tibia_cartilage.total.contact_area");
  CHECK(labels.size() == 1 + 2 * (17 + 6 * 17) + 2);  // JAM: 17 total + 17 per region, per mesh
  CHECK(os::table_row(a, 2).size() == labels.size());
  // JAM 2020's columns (its ForceReporter labels at opensim-jam fb77705): the casting side only,
  // 17 totals and the six regional forces; moments F x c, the opposite of 2021's c x F.
  std::size_t loaded = 0;  // the frame with the largest force
  for (std::size_t k = 0; k < a.time.size(); ++k)
    if (a.contacts[0].casting[k].contact_force.norm() >
        a.contacts[0].casting[loaded].contact_force.norm())
      loaded = k;
  REQUIRE(a.contacts[0].casting[loaded].contact_force.norm() > 1);
  const auto l20 = os::column_labels(a, os::JamLabels::v2020);
  const auto r20 = os::table_row(a, loaded, os::JamLabels::v2020);
  const auto r21 = os::table_row(a, loaded);
  REQUIRE(l20.size() == 1 + 17 + 18);
  CHECK(r20.size() == l20.size());
  auto at = [&](const std::string& label) {
    const auto it = std::find(labels.begin(), labels.end(), label);
    REQUIRE(it != labels.end());
    return r21[std::size_t(it - labels.begin())];
  };
  CHECK(l20[13] == "tf_contact.casting.total.contact_force_y");
  CHECK(r20[13] == at("tf_contact.tibia_cartilage.total.contact_force_y"));
  CHECK(l20[15] == "tf_contact.casting.total.contact_moment_x");
  CHECK(r20[15] == -at("tf_contact.tibia_cartilage.total.contact_moment_x"));
  CHECK(r20[15] != 0);
  CHECK(l20[35] == "tf_contact.casting.regional.contact_force_5_z");
  CHECK(r20[35] == at("tf_contact.tibia_cartilage.regional.contact_force_5_z"));
  CHECK(os::jam_labels_named("2020") == os::JamLabels::v2020);
  CHECK_THROWS_WITH_AS(os::jam_labels_named("2019", "--jam-labels"),
                       "--jam-labels: '2019' is not a JAM label version (2020 or 2021)",
                       raycontact::Error);
}

TEST_CASE("joint mechanics: the default pose, state-path columns, defaults and ranges") {
  const os::Model& m = lenhart();
  // A forward-simulation style table: state paths, values and speeds, radians.
  const std::string p = write("states.sto",
                              "states\nversion=1\ninDegrees=no\nendheader\n"
                              "time\t/jointset/knee_r/knee_flex_r/value\t"
                              "/jointset/knee_r/knee_flex_r/speed\t/jointset/pf_r/pf_flex_r/value\n"
                              "0\t0\t0\t0\n0.1\t3.5\t1\t0\n");
  const os::Table t = os::read_table(p);
  const os::MotionColumns mc = os::match_motion(m, t);
  CHECK(mc.column[std::size_t(m.coordinate("knee_flex_r"))] == 1);
  CHECK(mc.column[std::size_t(m.coordinate("pf_flex_r"))] == 3);
  CHECK(mc.ignored == std::vector<std::string>{"/jointset/knee_r/knee_flex_r/speed"});
  const os::JointMechanics jm = os::joint_mechanics(m, t);
  REQUIRE(jm.contacts.size() == 2);  // tf_contact and pf_contact: every contact of the model
  // Row 0 is the default pose except knee_flex_r = 0 and pf_flex_r = 0 (the columns' values).
  std::vector<double> q = m.default_coordinates();
  q[std::size_t(m.coordinate("knee_flex_r"))] = 0;
  q[std::size_t(m.coordinate("pf_flex_r"))] = 0;
  const auto x = os::body_poses(m, q);
  const os::ContactDefinition d = os::contact_definition(m, "tf_contact");
  const raycontact::Pose<double> pose = os::mesh_in_ground(m, x, d.target_frame, d.target_pose).inverse() *
                        os::mesh_in_ground(m, x, d.casting_frame, d.casting_pose);
  std::array<double, 6> k{};
  for (int i = 0; i < 6; ++i)
    k[std::size_t(i)] = q[std::size_t(m.coordinate(std::array<const char*, 6>{
                            "knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r",
                            "knee_tz_r"}[i]))] *
                        (i < 3 ? 180 / kPi : 1);
  CHECK((pose.matrix() - knee_pose(k).matrix()).cwiseAbs().maxCoeff() < 1e-12);
  raycontact::ContactFields<double> f;
  (void)raycontact::evaluate(os::pair_of(d), knee_pose(k), f);
  same_stats(jm.contacts[0].casting[0], os::jam_stats(d.casting, f.depth, f.pressure));
  // Row 1 flexes the knee to 3.5 rad: outside knee_flex_r's range, counted.
  bool warned = false;
  for (const auto& w : jm.warnings)
    warned |= w.message.find("coordinate knee_flex_r: 1 frames outside its range") == 0;
  CHECK(warned);
  // --frames: rows 1..1.
  os::JointMechanicsOptions o;
  o.first = 1;
  o.target_side = false;
  const os::JointMechanics one = os::joint_mechanics(m, t, o);
  CHECK(one.time == std::vector<double>{0.1});
  CHECK(one.contacts[0].target.empty());
  // The table keeps the target side's columns, as -1s (JAM's positions); the Python dict drops them.
  const auto full = os::column_labels(one), some = os::column_labels(one, os::JamLabels::v2021, false);
  const std::size_t nc = one.contacts.size();  // tf and pf
  CHECK(nc == 2);
  CHECK(full.size() == 1 + nc * (2 * (17 + 6 * 17) + 2));
  CHECK(some.size() == 1 + nc * (17 + 6 * 17 + 1));
  const auto row = os::table_row(one, 0);
  REQUIRE(row.size() == full.size());
  CHECK(full[1 + 119] == "tf_contact.femur_cartilage.total.contact_area");
  CHECK(row[1 + 119] == -1.0);
  CHECK(row.back() == -1.0);
  CHECK(os::table_row(one, 0, os::JamLabels::v2021, false).size() == some.size());
}

TEST_CASE("joint mechanics: variable thickness from the back mesh equals the bone-ray thickness") {
  std::string x = model_text();
  const std::size_t at = x.find("<Smith2018ContactMesh name=\"tibia_cartilage\">");
  REQUIRE(at != std::string::npos);
  const std::size_t v = x.find("<use_variable_thickness>false", at);
  x.replace(v, std::string("<use_variable_thickness>false").size(), "<use_variable_thickness>true");
  const os::Model m = os::read_model(write("variable.osim", x));
  const os::ContactDefinition d = os::contact_definition(m, "tf_contact");
  const auto bone = raycontact::read_mesh<double>(kDir + "/lenhart2015-R-tibia-bone.stl");
  // The CLI's --casting-bone thickness (the library's defaults) where neither clamps...
  const auto cli = raycontact::bone_ray_thickness(raycontact::seq, d.casting, bone).thickness;
  const os::ContactMesh& cm = m.contact_meshes[std::size_t(m.contact_forces[0].casting)];
  std::size_t compared = 0;
  for (std::size_t f = 0; f < cli.size(); ++f) {
    const double h = d.casting_thickness[f];
    CHECK(h >= cm.min_thickness);
    CHECK(h <= cm.max_thickness);
    // (3 mm exactly is the CLI's fallback where it found no bone within its 10 mm)
    if (cli[f] > cm.min_thickness && cli[f] < std::min(cm.max_thickness, 0.008) &&
        cli[f] != 0.003) {
      CHECK(h == cli[f]);
      ++compared;
    }
  }
  CHECK(compared > cli.size() / 2);
  // ...and the uniform target layer is untouched.
  for (double h : d.target_thickness) CHECK(h == doctest::Approx(0.003));
}

TEST_CASE("joint mechanics: scale_factors scale the contact mesh files") {
  std::string x = model_text();
  const std::size_t at = x.find("<Smith2018ContactMesh name=\"tibia_cartilage\">");
  const std::size_t sf = x.find("<scale_factors>1 1 1</scale_factors>", at);
  REQUIRE(sf != std::string::npos);
  const std::string one = "<scale_factors>1 1 1</scale_factors>";
  std::string scaled = x, bad = x;
  scaled.replace(sf, one.size(), "<scale_factors>2 1 0.5</scale_factors>");
  bad.replace(sf, one.size(), "<scale_factors>0 1 1</scale_factors>");
  const os::Model m = os::read_model(write("scaled.osim", scaled));
  const os::ContactDefinition d = os::contact_definition(m, "tf_contact");
  const auto file = raycontact::read_mesh<double>(kDir + "/lenhart2015-R-tibia-cartilage.stl");
  REQUIRE(d.casting.vertex_count() == file.vertex_count());
  for (std::size_t i = 0; i < file.vertex_count(); i += 97) {
    CHECK(d.casting.vertices()[i].x == 2 * file.vertices()[i].x);
    CHECK(d.casting.vertices()[i].y == file.vertices()[i].y);
    CHECK(d.casting.vertices()[i].z == 0.5 * file.vertices()[i].z);
  }
  const auto femur = raycontact::read_mesh<double>(kDir + "/lenhart2015-R-femur-cartilage.stl");
  CHECK(d.target.vertices()[7].x == femur.vertices()[7].x);  // the femur's are 1 1 1
  try {
    (void)os::read_model(write("bad_scale.osim", bad));
    FAIL("scale_factors 0 1 1 accepted");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("scale_factors must be positive") != std::string::npos);
  }
}

TEST_CASE("joint mechanics: bad input gets a clear error or a counted warning") {
  const os::Model& m = lenhart();
  const os::Table ok =
      os::read_table(knee_sto("ok.sto", {{10, 0, 0, 0, 0, 0}, {11, 0, 0, 0, 0, 0}}, true));
  auto throws_with = [](auto&& f, const std::string& what) {
    try {
      f();
      FAIL("no error; expected one containing '" << what << "'");
    } catch (const Error& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(what) != std::string::npos);
    }
  };
  // A model without contact forces.
  {
    std::string x = model_text();
    for (const char* name : {"tf_contact", "pf_contact"}) {
      const std::size_t at =
          x.find(std::string("<Smith2018ArticularContactForce name=\"") + name + "\">");
      const std::string end = "</Smith2018ArticularContactForce>";
      REQUIRE(at != std::string::npos);
      x.erase(at, x.find(end, at) + end.size() - at);
    }
    const os::Model none = os::read_model(write("no_contact.osim", x));
    throws_with([&] { (void)os::joint_mechanics(none, ok); }, "no Smith2018ArticularContactForce");
  }
  // A contact that does not exist: the model's are listed.
  {
    os::JointMechanicsOptions o;
    o.contacts = {"knee_contact"};
    throws_with([&] { (void)os::joint_mechanics(m, ok, o); }, "tf_contact, pf_contact");
  }
  // A missing mesh file.
  {
    std::string x = model_text();
    x = replace_all(x, "lenhart2015-R-tibia-cartilage.stl", "missing.stl");
    const os::Model bad = os::read_model(write("missing_mesh.osim", x));
    throws_with([&] { (void)os::joint_mechanics(bad, ok); }, "missing.stl");
  }
  // A motion whose columns match no coordinate.
  throws_with(
      [&] {
        (void)os::joint_mechanics(
            m, os::read_table(write("nomatch.sto", "x\nendheader\ntime\tflexion\n0\t1\n1\t2\n")));
      },
      "no column names a coordinate");
  // NaN in a motion: the reader names the line.
  throws_with(
      [&] {
        (void)os::read_table(write("nan.sto", "x\nendheader\ntime\tknee_flex_r\n0\t1\n0.1\tnan\n"));
      },
      "nan.sto:5");
  // A frame where the joints give no rigid transform: a translation function that overflows.
  {
    std::string x = model_text();
    const std::size_t at =
        x.find("<TransformAxis name=\"translation1\">", x.find("<CustomJoint name=\"knee_r\">"));
    const std::size_t c = x.find("<coefficients> 1 0</coefficients>", at);
    REQUIRE(c != std::string::npos);
    x.replace(c, std::string("<coefficients> 1 0</coefficients>").size(),
              "<coefficients> 1e308 0</coefficients>");
    const os::Model bad = os::read_model(write("overflow.osim", x));
    const os::Table far = os::read_table(
        write("far.sto", "x\nendheader\ntime\tknee_flex_r\tknee_tx_r\n0\t10\t2\n0.1\t10\t2\n"));
    throws_with([&] { (void)os::joint_mechanics(bad, far); }, "do not give a rigid transform");
  }
  // An empty frame range.
  {
    os::JointMechanicsOptions o;
    o.first = 5;
    throws_with([&] { (void)os::joint_mechanics(m, ok, o); }, "frame range starts at row 5");
  }
}

TEST_CASE("joint mechanics: inDegrees read as OpenSim reads it (case, spaces, missing)") {
  const os::Model& m = lenhart();
  const std::string body =
      "endheader\ntime\tknee_flex_r\tknee_tx_r\n0\t30\t0.001\n0.1\t31\t0.001\n";
  for (const char* line : {"inDegrees=yes", "inDegrees=Yes", "inDegrees = yes", "inDegrees=YES\t"}) {
    CAPTURE(line);
    const os::Table t = os::read_table(write("deg.sto", std::string("x\n") + line + "\n" + body));
    CHECK(t.in_degrees);
    CHECK(t.in_degrees_given);
    const os::MotionColumns mc = os::match_motion(m, t);
    const auto q = os::coordinates_at(m, t, mc, 0);
    CHECK(q[std::size_t(m.coordinate("knee_flex_r"))] == doctest::Approx(30 * kPi / 180));
    CHECK(q[std::size_t(m.coordinate("knee_tx_r"))] == 0.001);  // translational: as written
  }
  const os::Table rad = os::read_table(write("rad.sto", "x\ninDegrees = No\n" + body));
  CHECK(!rad.in_degrees);
  CHECK(rad.in_degrees_given);
  CHECK(test::error_of([&] { (void)os::read_table(write("maybe.sto", "x\ninDegrees=maybe\n" + body)); })
            .find("maybe.sto:2: inDegrees must be yes or no") != std::string::npos);
  // No inDegrees line: radians (OpenSim's tools convert only on "yes"), with a counted warning
  // that says the values look like degrees.
  const os::Table none = os::read_table(write("none.sto", "x\n" + body));
  CHECK(!none.in_degrees);
  CHECK(!none.in_degrees_given);
  os::JointMechanicsOptions o;
  o.target_side = false;
  const os::JointMechanics jm = os::joint_mechanics(m, none, o);
  bool warned = false;
  for (const auto& w : jm.warnings)
    warned |= w.code == "in_degrees_missing" && w.message.find("look like degrees") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("joint mechanics: degrees converted by motion type, as OpenSim's CustomJoint sets it") {
  const os::Model& m = lenhart();
  auto motion = [&](const os::Model& x, const char* name) {
    return x.coordinates[std::size_t(x.coordinate(name))].motion;
  };
  CHECK(motion(m, "knee_flex_r") == os::MotionType::rotational);  // LinearFunction slope -1
  CHECK(motion(m, "knee_tx_r") == os::MotionType::translational);
  // The Lenhart model's text with the knee_r axis that names `coordinate` driven by `coordinate_as`
  // through `function` instead of its LinearFunction (slope 1).
  auto knee_axis = [](const std::string& coordinate, const std::string& coordinate_as,
                      const std::string& function) {
    std::string x = model_text();
    const std::string tag = "<coordinates>" + coordinate + "</coordinates>";
    const std::size_t at = x.find(tag, x.find("<CustomJoint name=\"knee_r\">"));
    REQUIRE(at != std::string::npos);
    x.replace(at, tag.size(), "<coordinates>" + coordinate_as + "</coordinates>");
    const std::string lin = "<LinearFunction name=\"function\">\n\t\t\t\t\t\t\t\t<coefficients> 1 0</coefficients>\n\t\t\t\t\t\t\t</LinearFunction>";
    const std::size_t f = x.find(lin, at);
    REQUIRE(f != std::string::npos);
    x.replace(f, lin.size(), function);
    return x;
  };
  // knee_rot_r through a spline only: coupled, so inDegrees does not convert it.
  {
    const os::Model c = os::read_model(write(
        "coupled.osim", knee_axis("knee_rot_r", "knee_rot_r",
                                  "<SimmSpline name=\"function\"><x> -1 0 1</x><y> -1 0 1</y></SimmSpline>")));
    CHECK(motion(c, "knee_rot_r") == os::MotionType::coupled);
    const os::Table t = os::read_table(
        write("rot.sto", "x\ninDegrees=yes\nendheader\ntime\tknee_rot_r\n0\t0.1\n1\t0.1\n"));
    const auto q = os::coordinates_at(c, t, os::match_motion(c, t), 0);
    CHECK(q[std::size_t(c.coordinate("knee_rot_r"))] == 0.1);  // stays as written
    os::JointMechanicsOptions o;
    o.target_side = false;
    bool warned = false;
    for (const auto& w : os::joint_mechanics(c, t, o).warnings)
      warned |= w.code == "coupled_not_converted" && w.message.find("knee_rot_r") != std::string::npos;
    CHECK(warned);
  }
  // knee_flex_r also drives a translation through a spline: still rotational (its linear rotation
  // axis decides), so converted; the last axis naming it no longer decides.
  {
    const os::Model c = os::read_model(write(
        "spline_tx.osim",
        knee_axis("knee_tx_r", "knee_flex_r",
                  "<SimmSpline name=\"function\"><x> 0 1 2</x><y> 0 0.001 0.003</y></SimmSpline>")));
    CHECK(motion(c, "knee_flex_r") == os::MotionType::rotational);
    CHECK(c.coordinates[std::size_t(c.coordinate("knee_flex_r"))].rotational());
  }
}

TEST_CASE("joint mechanics: unmatched columns, empty ranges, boundary round-off, deep overlap") {
  const os::Model& m = lenhart();
  os::JointMechanicsOptions o;
  o.target_side = false;
  auto code_of = [](const os::JointMechanics& jm, const std::string& code) -> const raycontact::Warning* {
    for (const auto& w : jm.warnings)
      if (w.code == code) return &w;
    return nullptr;
  };
  const double lo = m.coordinates[std::size_t(m.coordinate("knee_flex_r"))].min;
  std::ostringstream text;
  text.precision(17);
  text << "x\ninDegrees=no\nendheader\ntime\tknee_flex_r\tknee_flx_r\t/jointset/knee_r/knee_ad_r/value\n"
       << "0\t" << lo - 3.5e-8 << "\t0\t0\n0.1\t0.2\t0\t0\n";
  const os::Table t = os::read_table(write("typo.sto", text.str()));
  const os::JointMechanics jm = os::joint_mechanics(m, t, o);
  const raycontact::Warning* w = code_of(jm, "columns_unmatched");
  REQUIRE(w);
  CHECK(w->count == 2);
  CHECK(w->message.find("knee_flx_r, /jointset/knee_r/knee_ad_r/value") != std::string::npos);
  CHECK(!code_of(jm, "coordinate_range"));  // -3.5e-8 rad past the bound: round-off, not counted
  CHECK(!code_of(jm, "in_degrees_missing"));
  // Empty ranges: a clean error saying why.
  o.first = 50, o.last = 10;
  CHECK(test::error_of([&] { (void)os::joint_mechanics(m, t, o); }).find("50:10 is empty") !=
        std::string::npos);
  o.first = 300, o.last = std::numeric_limits<std::size_t>::max();
  CHECK(test::error_of([&] { (void)os::joint_mechanics(m, t, o); }).find("rows are 0 to 1") !=
        std::string::npos);
  o.first = 0;
  // The tibia pushed 8 mm into the femur in one frame of two: depth beyond the cartilage
  // thickness counted over the frames, per contact and side, with the rows.
  for (const double ty : {-0.008, 0.008}) {
    std::ostringstream deep;
    deep << "x\ninDegrees=no\nendheader\ntime\tknee_flex_r\tknee_ty_r\n0\t0.1\t" << ty
         << "\n0.1\t0.1\t0\n";
    const os::JointMechanics d =
        os::joint_mechanics(m, os::read_table(write("deep.sto", deep.str())), o);
    if (d.contacts[0].casting[0].max_proximity < 0.007) continue;  // pulled apart: the other sign
    const raycontact::Warning* b = code_of(d, "beyond_thickness");
    REQUIRE(b);
    CHECK(b->count == 1);  // one frame
    CHECK(b->message.find("tf_contact (casting side): 1 of 2 frames (rows 0-0") == 0);
    MESSAGE("deep overlap: " << b->message);
    return;
  }
  FAIL("neither sign of knee_ty_r pressed the tibia 8 mm into the femur");
}

TEST_CASE("joint mechanics: ligaments along a motion, JAM's Blankevoort law, selections") {
  const os::Model& m = lenhart();
  // A flexion sweep of the knee, degrees, through the state paths.
  std::string text = "sweep\nversion=1\ninDegrees=yes\nendheader\ntime\tknee_flex_r\n";
  for (int k = 0; k <= 8; ++k) text += std::to_string(0.01 * k) + "\t" + std::to_string(10.0 * k) + "\n";
  const os::Table t = os::read_table(write("lig_sweep.sto", text));
  os::JointMechanicsOptions o;
  o.contacts = {"none"};
  o.ligaments = true;
  const os::JointMechanics jm = os::joint_mechanics(m, t, o);
  CHECK(jm.contacts.empty());
  REQUIRE(jm.ligaments.size() == m.ligaments.size());
  std::size_t stretched = 0;
  for (std::size_t i = 0; i < jm.ligaments.size(); ++i) {
    const os::LigamentSeries& ls = jm.ligaments[i];
    const os::Ligament& l = m.ligaments[i];
    REQUIRE(ls.strain.size() == 9);
    for (std::size_t k = 0; k < 9; ++k) {
      // The length is the path through the posed points (and wraps); strain = l / l0 - 1; the
      // force is JAM's law on that strain and the finite-difference rate.
      const std::vector<double> q = os::coordinates_at(m, t, os::match_motion(m, t), k);
      CHECK(ls.length[k] == doctest::Approx(os::path_length(m, os::body_poses(m, q), l.path)).epsilon(1e-14));
      CHECK(ls.strain[k] == doctest::Approx(ls.length[k] / l.slack_length - 1).epsilon(1e-14));
      // JAM's spring law written out: k e^2 / (2 e_t) in the toe region, k (e - e_t / 2) beyond
      const double e = ls.strain[k], et = l.transition_strain, kk = l.linear_stiffness;
      const double spring = e <= 0 ? 0 : e < et ? kk * e * e / (2 * et) : kk * (e - et / 2);
      CHECK(ls.spring_force[k] == doctest::Approx(spring).epsilon(1e-12));
      CHECK(ls.total_force[k] ==
            doctest::Approx(std::max(0.0, ls.spring_force[k] + ls.damping_force[k])));
      if (ls.spring_force[k] > 0) ++stretched;
    }
    // central differences inside, one-sided at the ends
    CHECK(ls.strain_rate[4] == doctest::Approx((ls.strain[5] - ls.strain[3]) / (jm.time[5] - jm.time[3])));
    CHECK(ls.strain_rate[0] == doctest::Approx((ls.strain[1] - ls.strain[0]) / (jm.time[1] - jm.time[0])));
    CHECK(ls.lengthening_speed[4] == doctest::Approx(ls.strain_rate[4] * l.slack_length));
  }
  CHECK(stretched > 50);  // the sweep loads ligaments
  // A straight two-point ligament by hand: the distance between its posed points.
  for (std::size_t i = 0; i < m.ligaments.size(); ++i) {
    const os::Ligament& l = m.ligaments[i];
    if (l.path.points.size() != 2 || !l.path.wraps.empty()) continue;
    const std::vector<double> q = os::coordinates_at(m, t, os::match_motion(m, t), 5);
    const auto x = os::body_poses(m, q);
    auto at = [&](const os::PathPoint& p) {
      const os::Frame& f = m.frames[std::size_t(p.frame)];
      return Eigen::Vector3d(x[std::size_t(f.body)] * f.pose * p.location);
    };
    CHECK(jm.ligaments[i].length[5] ==
          doctest::Approx((at(l.path.points[1]) - at(l.path.points[0])).norm()).epsilon(1e-14));
    break;
  }
  // The table: JAM's ForceReporter labels after the (absent) contacts.
  const auto labels = os::column_labels(jm);
  CHECK(labels.size() == 1 + 7 * m.ligaments.size());
  CHECK(labels[1] == m.ligaments[0].name + ".force_spring");
  CHECK(labels[7] == m.ligaments[0].name + ".strain_rate");
  // Selections: named ligaments only; an unknown name and nothing to report are errors.
  o.ligament_names = {m.ligaments[3].name};
  CHECK(os::joint_mechanics(m, t, o).ligaments.size() == 1);
  o.ligament_names = {"ACLxx"};
  CHECK_THROWS_WITH_AS(os::joint_mechanics(m, t, o),
                       doctest::Contains("no Blankevoort1991Ligament named 'ACLxx'"), raycontact::Error);
  o.ligaments = false;
  CHECK_THROWS_WITH_AS(os::joint_mechanics(m, t, o),
                       doctest::Contains("contacts 'none' and neither ligaments nor muscles"),
                       raycontact::Error);
  o.muscles = true;
  const os::JointMechanics mu = os::joint_mechanics(m, t, o);
  REQUIRE(mu.muscles.size() == m.muscles.size());
  CHECK(mu.muscles[0].activation.empty());  // not a states file: no activation, no force
  CHECK(mu.muscles[0].actuation.empty());
  CHECK(mu.muscles[0].length[0] == doctest::Approx(os::path_length(
                                       m, os::body_poses(m, os::coordinates_at(m, t, os::match_motion(m, t), 0)),
                                       m.muscles[0].path)));
}

TEST_CASE("joint mechanics: JointMechanicsTool settings, read and processed as JAM does") {
  const std::string dir = kDir + "/joint_mechanics";
  const os::JointMechanicsSettings s = os::read_joint_mechanics_settings(dir + "/joint_mechanics_settings.xml");
  CHECK(s.model_file == (std::filesystem::path(dir) / "../lenhart2015.osim").lexically_normal().string());
  CHECK(s.states_file == dir + "/walking_states.sto");
  CHECK(s.results_file_basename == "walking");
  CHECK(s.start_time == 1.26);
  CHECK(s.stop_time == 2.32);
  CHECK(s.normalize_to_cycle);
  CHECK(s.contacts.all);
  CHECK(s.ligaments.all);
  CHECK(s.muscles.all);
  CHECK(s.write_h5_file);
  CHECK(s.force_reporter);
  CHECK(s.attached_geometry_bodies.all);
  CHECK(s.unsupported.empty());
  // JointMechanicsTool's processing: cut to 1.26-2.32 s, 101 frames, linear in between.
  const os::Table raw = os::read_table(s.states_file);
  const os::Table p = os::process_states(raw, s);
  REQUIRE(p.rows.size() == 101);
  CHECK(p.rows.front()[0] == doctest::Approx(1.26).epsilon(1e-12));
  CHECK(p.rows.back()[0] == doctest::Approx(2.32).epsilon(1e-12));
  const std::size_t c = raw.column("/jointset/knee_r/knee_flex_r/value");
  // frame 50 at 1.79 s is a row of the states file (0.01 s steps from 1.21): equal values
  std::size_t r = 0;
  while (std::abs(raw.rows[r][0] - 1.79) > 1e-9) ++r;
  CHECK(p.rows[50][c] == doctest::Approx(raw.rows[r][c]).epsilon(1e-9));
  // frame 1 at 1.2706 s: between the rows at 1.27 and 1.28
  while (std::abs(raw.rows[r][0] - 1.27) > 1e-9) --r;
  const double w = (1.2706 - 1.27) / 0.01;
  CHECK(p.rows[1][c] == doctest::Approx((1 - w) * raw.rows[r][c] + w * raw.rows[r + 1][c]).epsilon(1e-9));
  // a resample step instead; then a range with no row
  os::JointMechanicsSettings t = s;
  t.normalize_to_cycle = false;
  t.resample_step_size = 0.05;
  CHECK(os::process_states(raw, t).rows.size() == 22);  // 1.26, 1.31, ..., 2.31
  t.start_time = 5, t.stop_time = 6;
  CHECK_THROWS_WITH_AS(os::process_states(raw, t), doctest::Contains("no row between start_time"),
                       raycontact::Error);
  // a file in degrees is not filtered (JAM filters radians only): said
  os::JointMechanicsSettings f = s;
  f.lowpass_filter_frequency = 6;
  os::Table deg = raw;
  deg.in_degrees = true;
  std::vector<std::string> notes;
  const os::Table unfiltered = os::process_states(deg, f, &notes);
  CHECK(unfiltered.rows[50][c] == p.rows[50][c]);
  REQUIRE(notes.size() == 1);
  CHECK(notes[0].find("JointMechanicsTool filters only files in radians") != std::string::npos);
  const os::Table filtered = os::process_states(raw, f);
  CHECK(filtered.rows[50][c] != p.rows[50][c]);
  CHECK(std::abs(filtered.rows[50][c] - p.rows[50][c]) < 0.05);  // a 6 Hz filter of a walk
  // bad files: by element
  const std::string bad = write("bad_jm_settings.xml",
                                "<OpenSimDocument><JointMechanicsTool><model_file>m.osim</model_file>"
                                "<states_file>s.sto</states_file><resample_step_size>0</resample_step_size>"
                                "</JointMechanicsTool></OpenSimDocument>");
  CHECK_THROWS_WITH_AS(os::read_joint_mechanics_settings(bad),
                       doctest::Contains("resample_step_size must be positive"), raycontact::Error);
  const std::string none = write("no_model_jm_settings.xml",
                                 "<OpenSimDocument><JointMechanicsTool><states_file>s.sto</states_file>"
                                 "</JointMechanicsTool></OpenSimDocument>");
  CHECK_THROWS_WITH_AS(os::read_joint_mechanics_settings(none), doctest::Contains("no <model_file>"),
                       raycontact::Error);
  CHECK_THROWS_AS(os::read_joint_mechanics_settings(write("cut.xml", "<OpenSimDocument><JointMech")),
                  raycontact::Error);
}

#ifdef RAYCONTACT_HAVE_HDF5
TEST_CASE("joint mechanics: the .h5 writer refuses a path it cannot create, without HDF5's stack") {
  os::JointMechanics jm;
  jm.model_name = "m";
  CHECK_THROWS_WITH_AS(os::write_jam_h5(kTmp + "/no_such_folder/x.h5", jm),
                       doctest::Contains("cannot create the HDF5 file"), raycontact::Error);
  jm.model_name.clear();
  CHECK_THROWS_WITH_AS(os::write_jam_h5(kTmp + "/unnamed.h5", jm),
                       doctest::Contains("the model has no name"), raycontact::Error);
}
#endif

TEST_CASE("joint mechanics: the Blankevoort spring's potential energy is the integral of its force") {
  // JAM's computePotentialEnergy in closed form against l0 times the spring force integrated over
  // strain (Simpson, 20,000 steps: its error is far below 1e-10 relative for these cubics and
  // quadratics, and the toe-linear kink is a step boundary).
  const raycontact::knee::Blankevoort b{2500.0, 0.04, 0.06, 0.003};
  CHECK(raycontact::knee::blankevoort_potential_energy(b, -0.02) == 0.0);
  for (double e : {0.01, 0.03, 0.06, 0.09, 0.15}) {
    const int n = 20000;
    const auto simpson = [&](double a, double c) {
      if (c <= a) return 0.0;
      const double h = (c - a) / n;
      double s = 0;
      for (int i = 0; i <= n; ++i)
        s += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) *
             raycontact::knee::blankevoort_spring_force(b, a + i * h);
      return s * h / 3;
    };
    const double integral = b.slack_length * (simpson(0, std::min(e, 0.06)) + simpson(0.06, e));
    CHECK(raycontact::knee::blankevoort_potential_energy(b, e) ==
          doctest::Approx(integral).epsilon(1e-10));
  }
}
