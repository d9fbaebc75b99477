// The Lenhart knee pressed in MuJoCo (issue 28 item 5): an MJCF model written from the shipped
// knee (the femur and tibia bone meshes as visual geoms that do not collide, MuJoCo's mesh
// collision being convex hulls), the tibia on a damped slider along the femur's long axis at the
// model's default knee pose, started 2 mm apart and pushed up by 700 N; raycontact's
// tibiofemoral contact (the .osim's tf_contact, its meshes, thickness and law) as MuJoCo's passive
// force (raycontact/mujoco/passive_contact.hpp). Prints the rest state, and exits 1 unless the
// contact force along the slider balances the load to 1 %.
//
//   raycontact_mujoco_knee [KNEE_DIR]   (default: data/lenhart2015 of the source tree)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <raycontact/mujoco/passive_contact.hpp>
#include <raycontact/opensim.hpp>

int main(int argc, char** argv) try {
  namespace rc = raycontact;
  namespace os = raycontact::opensim;
  const std::string dir = argc > 1 ? argv[1] : RAYCONTACT_KNEE_DIR;
  const os::Model model = os::read_model(dir + "/lenhart2015.osim");
  const os::ContactDefinition tf = os::contact_definition(model, "tf_contact");
  const os::Frame& cf = model.frames[std::size_t(tf.casting_frame)];  // tibia cartilage
  const os::Frame& tfr = model.frames[std::size_t(tf.target_frame)];  // femur cartilage
  const std::vector<rc::Pose<double>> x = os::body_poses(model, model.default_coordinates());
  // the femur body is the world frame; the tibia body where the default pose puts it, 2 mm lower
  rc::Pose<double> tibia = x[std::size_t(tfr.body)].inverse() * x[std::size_t(cf.body)];
  tibia.translation().y() -= 0.002;
  const Eigen::Quaterniond q(tibia.linear());
  const Eigen::Vector3d axis = tibia.linear().transpose() * Eigen::Vector3d::UnitY();  // slider, tibia frame
  const std::string path = (std::filesystem::temp_directory_path() / "raycontact_mujoco_knee.xml").string();
  {
    std::ofstream f(path);
    f.precision(17);
    f << "<mujoco model='lenhart2015 knee'>\n"
      << "  <compiler meshdir='" << std::filesystem::absolute(dir).string() << "'/>\n"
      << "  <option gravity='0 0 0' timestep='0.0005'/>\n"
      << "  <asset><mesh name='femur' file='lenhart2015-R-femur-bone.stl'/>"
      << "<mesh name='tibia' file='lenhart2015-R-tibia-bone.stl'/></asset>\n"
      << "  <worldbody>\n"
      << "    <body name='femur'><geom type='mesh' mesh='femur' contype='0' conaffinity='0'/></body>\n"
      << "    <body name='tibia' pos='" << tibia.translation().transpose() << "' quat='" << q.w() << " " << q.x()
      << " " << q.y() << " " << q.z() << "'>\n"
      << "      <joint name='press' type='slide' axis='" << axis.transpose() << "' damping='4000'/>\n"
      << "      <inertial pos='0 -0.15 0' mass='3.5' diaginertia='0.05 0.005 0.05'/>\n"
      << "      <geom type='mesh' mesh='tibia' contype='0' conaffinity='0'/>\n"
      << "    </body>\n  </worldbody>\n</mujoco>\n";
  }
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw rc::Error(path + ": MuJoCo: " + error);
  mjData* d = mj_makeData(m);
  rc::mujoco::PassiveContact<> contact(m, "tibia", cf.pose * tf.casting_pose, "femur", tfr.pose * tf.target_pose,
                                       os::pair_of(tf));
  rc::mujoco::PassiveCallback::install({&contact});
  const double load = 700;
  const int tb = contact.casting_body();
  d->xfrc_applied[6 * tb + 1] = load;  // +y of the world = the femur's: into the femur
  for (int step = 0; step < 1000; ++step) mj_step(m, d);
  mj_forward(m, d);
  rc::mujoco::PassiveCallback::uninstall();
  const rc::ContactReport<double>& r = contact.last_report();
  const double along = contact.last_wrench().force.y();
  std::printf("MuJoCo %s, the Lenhart knee pressed by %.0f N after %.2f s (%zu contact evaluations):\n"
              "  tibia moved %.3f mm up the femur; contact force on the tibia %.1f N along the slider "
              "(%.1f, %.1f, %.1f N), area %.0f mm^2, max pressure %.2f MPa, %ld faces in contact\n",
              mj_versionString(), load, d->time, contact.evaluations(), d->qpos[0] * 1e3, along,
              contact.last_wrench().force.x(), contact.last_wrench().force.y(), contact.last_wrench().force.z(),
              r.total.contact_area * 1e6, r.total.max_pressure * 1e-6, long(r.total.contacting_faces));
  const bool ok = std::abs(along + load) < 0.01 * load;
  std::printf("%s: the contact balances the load to %.2f %%\n", ok ? "PASS" : "FAIL",
              100 * std::abs(along + load) / load);
  mj_deleteData(d);
  mj_deleteModel(m);
  std::filesystem::remove(path);
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "raycontact_mujoco_knee: %s\n", e.what());
  return 2;
}
