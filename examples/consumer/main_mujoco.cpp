// Out-of-tree consumer of raycontact::mujoco: a cap pressed 1 mm into a layer in an MJCF model;
// the generalized force MuJoCo's passive callback receives along the slider equals evaluate's force.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <raycontact/mujoco/passive_contact.hpp>
#include <raycontact/synthetic.hpp>

int main() {
  namespace rc = raycontact;
  const rc::Layer<double> layer{5e6, 0.45, 0.002};
  rc::ContactConfig<double> cfg;
  cfg.law = rc::PressureLaw::linear;
  auto make = [&] {
    return rc::make_contact_pair(
        rc::seq, rc::make_height_field<double>(-0.015, 0.015, -0.015, 0.015, 30, 30, [](double, double) { return 0.0; }),
        rc::make_sphere_cap<double>(0.03, 0.03, 0.014, 30), layer, layer, cfg);
  };
  const char* xml =
      "<mujoco><option gravity='0 0 0'/><worldbody><body name='layer'/>"
      "<body name='cap' pos='0 0 -0.001'><joint type='slide' axis='0 0 1'/>"
      "<inertial pos='0 0 0' mass='1' diaginertia='1 1 1'/></body></worldbody></mujoco>";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "cap.xml", int(std::char_traits<char>::length(xml)));
  std::memcpy(vfs.filedata[0], xml, std::char_traits<char>::length(xml));
  char error[500] = "";
  mjModel* m = mj_loadXML("cap.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!m) {
    std::printf("MuJoCo: %s\n", error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  rc::mujoco::PassiveContact<> contact(m, "layer", rc::Pose<double>::Identity(), "cap", rc::Pose<double>::Identity(),
                                       make());
  rc::mujoco::PassiveCallback::install({&contact});
  mj_forward(m, d);
  rc::mujoco::PassiveCallback::uninstall();
  rc::ContactFields<double> fields;
  rc::Pose<double> cap_in_layer = rc::Pose<double>::Identity();
  cap_in_layer.translation().z() = -0.001;
  const double f = rc::evaluate(make(), cap_in_layer.inverse(), fields).total.force.z;  // on the layer
  const double q = d->qfrc_passive[0];  // on the cap's slider: -f
  std::printf("MuJoCo passive force on the cap %.3f N, evaluate's %.3f N\n", q, -f);
  const bool ok = f < -1 && std::abs(q + f) <= 1e-9 * std::abs(f);
  mj_deleteData(d);
  mj_deleteModel(m);
  return ok ? 0 : 1;
}
