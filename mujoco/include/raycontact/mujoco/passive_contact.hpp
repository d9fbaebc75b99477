#pragma once
/// Cartilage contact inside MuJoCo (issue 28 item 5): a ContactPair between two bodies of an
/// mjModel as a passive force. MuJoCo's own mesh collision works on each mesh's convex hull,
/// which cannot represent a concave cartilage surface, so give the two bodies' geoms
/// contype = conaffinity = 0 (or exclude the pair) and let this force carry the contact.
///
///   raycontact::mujoco::PassiveContact<> tf(model, "tibia", tibia_mesh_in_body,   // casting
///                                           "femur", femur_mesh_in_body, pair);   // target
///   raycontact::mujoco::PassiveCallback::install({&tf});  // MuJoCo's mjcb_passive
///   mj_step(model, data);
///
/// At each passive-force evaluation the casting mesh's pose in the target mesh's frame comes from
/// the bodies' poses (mjData::xpos, xmat: the position stage has run), `evaluate` gives the force
/// and moment on the casting body (ContactSummary: in the target mesh's frame, about
/// ContactConfig::moment_point), and `apply` adds J^T of that wrench at that point to the casting
/// body's generalized forces and of its opposite to the target body's (mj_applyFT), into
/// qfrc_passive. The temporal-coherence cache is carried across evaluations and never changes a
/// result (the hits are exact); `use_cache = false` turns it off. MuJoCo's energy has no hook for a
/// passive force's potential, so the contact's energy is not in mjData::energy. Not thread-safe:
/// one PassiveContact per mjData.
///
/// Needs MuJoCo (Debian libmujoco-dev 2.2): target raycontact::mujoco.
#include <functional>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include <raycontact/contact.hpp>
#include <raycontact/geometry/eigen_interop.hpp>

namespace raycontact::mujoco {

/// A body's frame in the world frame (mjData::xpos, xmat; row-major rotation).
inline Pose<double> body_pose(const mjData* d, int body) {
  Pose<double> p = Pose<double>::Identity();
  for (int i = 0; i < 3; ++i) {
    p.translation()[i] = d->xpos[3 * body + i];
    for (int j = 0; j < 3; ++j) p.linear()(i, j) = d->xmat[9 * body + 3 * i + j];
  }
  return p;
}

/// The wrench an evaluation applied to the casting body, in the world frame (the target body
/// receives its opposite).
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero(),
                  point = Eigen::Vector3d::Zero();
};

template <class TreeKind = WideTree<double>>
class PassiveContact {
 public:
  /// `casting_mesh_in_body` / `target_mesh_in_body`: each mesh's frame in its body's frame.
  /// Throws Error for a body `m` does not have or for one body as both sides.
  PassiveContact(const mjModel* m, const std::string& casting_body, const Pose<double>& casting_mesh_in_body,
                 const std::string& target_body, const Pose<double>& target_mesh_in_body,
                 ContactPair<double, TreeKind> pair, bool use_cache = true)
      : casting_(mj_name2id(m, mjOBJ_BODY, casting_body.c_str())),
        target_(mj_name2id(m, mjOBJ_BODY, target_body.c_str())), casting_mesh_(casting_mesh_in_body),
        target_mesh_(target_mesh_in_body), pair_(std::move(pair)), use_cache_(use_cache) {
    if (casting_ < 0) throw Error("mujoco::PassiveContact: the model has no body " + casting_body);
    if (target_ < 0) throw Error("mujoco::PassiveContact: the model has no body " + target_body);
    if (casting_ == target_) throw Error("mujoco::PassiveContact: the casting and target bodies are the same body");
  }

  /// The casting mesh's pose in the target mesh's frame at d's body poses.
  [[nodiscard]] Pose<double> casting_in_target(const mjData* d) const {
    return (body_pose(d, target_) * target_mesh_).inverse() * (body_pose(d, casting_) * casting_mesh_);
  }

  /// Evaluates the contact at d's body poses and adds its generalized force to `qfrc` (nv
  /// entries; d->qfrc_passive from the callback). Returns the wrench on the casting body.
  const Wrench& apply(const mjModel* m, mjData* d, mjtNum* qfrc) {
    const Pose<double> pose = casting_in_target(d);
    const Pose<double> target_in_world = body_pose(d, target_) * target_mesh_;
    report_ = evaluate(pair_, pose, fields_, use_cache_ ? &cache_ : nullptr);
    ++evaluations_;
    wrench_.force = target_in_world.linear() * raycontact::to_eigen(report_.total.force);
    wrench_.torque = target_in_world.linear() * raycontact::to_eigen(report_.total.moment);
    wrench_.point = target_in_world * raycontact::to_eigen(pair_.config.moment_point);
    mjtNum f[3], t[3], p[3], nf[3], nt[3];
    for (int i = 0; i < 3; ++i) {
      f[i] = wrench_.force[i], t[i] = wrench_.torque[i], p[i] = wrench_.point[i];
      nf[i] = -f[i], nt[i] = -t[i];
    }
    mj_applyFT(m, d, f, t, p, casting_, qfrc);
    mj_applyFT(m, d, nf, nt, p, target_, qfrc);
    return wrench_;
  }

  [[nodiscard]] int casting_body() const { return casting_; }
  [[nodiscard]] int target_body() const { return target_; }
  [[nodiscard]] const ContactPair<double, TreeKind>& pair() const { return pair_; }
  [[nodiscard]] const ContactReport<double>& last_report() const { return report_; }
  [[nodiscard]] const ContactFields<double>& last_fields() const { return fields_; }
  [[nodiscard]] const Wrench& last_wrench() const { return wrench_; }
  [[nodiscard]] std::size_t evaluations() const { return evaluations_; }

 private:
  int casting_, target_;
  Pose<double> casting_mesh_, target_mesh_;
  ContactPair<double, TreeKind> pair_;
  bool use_cache_;
  ContactCache cache_;
  ContactReport<double> report_;
  ContactFields<double> fields_;
  Wrench wrench_;
  std::size_t evaluations_ = 0;
};

/// MuJoCo has one passive-force callback per process (the global mjcb_passive). `install` makes
/// it apply the given contacts (replacing any installed before, and any other mjcb_passive),
/// `add` one more; `uninstall` leaves no callback. The contacts must outlive their installation.
class PassiveCallback {
 public:
  static void install(std::initializer_list<PassiveContact<>*> contacts) {
    list().clear();
    for (PassiveContact<>* c : contacts) add(*c);
  }
  /// Adds one more contact (any tree kind) to the installed ones.
  template <class TreeKind>
  static void add(PassiveContact<TreeKind>& c) {
    list().emplace_back([&c](const mjModel* m, mjData* d) { c.apply(m, d, d->qfrc_passive); });
    mjcb_passive = &PassiveCallback::callback;
  }
  static void uninstall() {
    list().clear();
    mjcb_passive = nullptr;
  }

 private:
  static std::vector<std::function<void(const mjModel*, mjData*)>>& list() {
    static std::vector<std::function<void(const mjModel*, mjData*)>> l;
    return l;
  }
  static void callback(const mjModel* m, mjData* d) {
    for (const auto& f : list()) f(m, d);
  }
};

}  // namespace raycontact::mujoco
