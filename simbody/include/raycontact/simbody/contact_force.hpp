#pragma once
/// Cartilage contact inside Simbody: a SimTK::Force::Custom that applies a ContactPair's contact
/// between two mobilized bodies (issue 28, item 1).
///
///   SimTK::GeneralForceSubsystem forces(system);
///   raycontact::simbody::ContactForce contact(forces, tibia, tibia_mesh_in_body,   // casting
///                                             femur, femur_mesh_in_body, pair);    // target
///
/// At each evaluation the casting mesh's pose in the target mesh's frame comes from the bodies'
/// transforms, `evaluate` gives the force and moment on the casting body (ContactSummary: in the
/// target frame, about ContactConfig::moment_point), and the force element applies them at that
/// point in ground to the casting body and their opposites to the target body. Potential energy:
/// for the linear law sum 1/2 p d A over the casting faces (p = k d: the elastic energy of the
/// foundation, whose gradient is the applied force where the rays follow the motion, e.g. a flat
/// casting layer pressed along its normal); the log law has no closed form here and reports 0
/// (ContactForce::has_potential_energy says which).
///
/// The temporal-coherence cache (each casting face's last hit face) is carried across evaluations:
/// it changes the search's speed, never its result (the hits are exact whatever the integrator's
/// step pattern, rejected steps included), so a run with and one without it are identical; pass
/// `use_cache = false` for the second. The latest evaluation's report and per-face fields are kept
/// for output (last_report, last_fields). Not thread-safe: one force element per system, as
/// Simbody evaluates a system's forces on one thread (shouldBeParallelIfPossible is false).
///
/// Needs Simbody (Debian libsimbody-dev): target raycontact::simbody.
///
/// NDEBUG: Debian's SimTKcommon is built without NDEBUG, and its headers lay out a State's cache
/// entries differently with it (StateImpl.h's debug-only members), so a Release unit that
/// inlines State code (State::updQ, invalidateAll) corrupts the library's state. Simbody's
/// headers are therefore included here with NDEBUG undefined, then NDEBUG and <cassert> are
/// restored: include raycontact's simbody headers before <Simbody.h> in a unit built with NDEBUG.
#include <algorithm>
#include <chrono>
#include <utility>

#ifdef NDEBUG
#define RAYCONTACT_SIMBODY_RESTORE_NDEBUG
#undef NDEBUG
#endif
#include <Simbody.h>
#ifdef RAYCONTACT_SIMBODY_RESTORE_NDEBUG
#define NDEBUG
#undef RAYCONTACT_SIMBODY_RESTORE_NDEBUG
#include <cassert>  // assert as the unit asked for (cassert has no include guard, by design)
#endif

#include <raycontact/contact.hpp>
#include <raycontact/geometry/eigen_interop.hpp>

namespace raycontact::simbody {

/// Eigen -> SimTK vectors, SimTK -> raycontact poses, at the boundary.
inline SimTK::Vec3 to_simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Pose<double> to_pose(const SimTK::Transform& x) {
  Pose<double> p = Pose<double>::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.linear()(i, j) = x.R()[i][j];
    p.translation()[i] = x.p()[i];
  }
  return p;
}

/// The force element's implementation; use ContactForce to add it to a force subsystem.
template <class TreeKind = WideTree<double>>
class ContactForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  /// `casting_mesh_in_body` / `target_mesh_in_body`: each mesh's frame in its body's frame.
  ContactForceImpl(const SimTK::MobilizedBody& casting, const Pose<double>& casting_mesh_in_body,
                   const SimTK::MobilizedBody& target, const Pose<double>& target_mesh_in_body,
                   ContactPair<double, TreeKind> pair, bool use_cache)
      : casting_(casting), target_(target), casting_mesh_(casting_mesh_in_body),
        target_mesh_(target_mesh_in_body), pair_(std::move(pair)), use_cache_(use_cache) {
    if (casting.getMobilizedBodyIndex() == target.getMobilizedBodyIndex())
      throw Error("simbody::ContactForce: the casting and target bodies are the same body");
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const Evaluated& e = evaluate_at(s);
    const SimTK::Vec3 force = to_simtk(e.target_in_ground.linear() * raycontact::to_eigen(e.report.total.force));
    const SimTK::Vec3 torque =
        to_simtk(e.target_in_ground.linear() * raycontact::to_eigen(e.report.total.moment));
    const Eigen::Vector3d point_g = e.target_in_ground * raycontact::to_eigen(pair_.config.moment_point);
    const SimTK::Transform& xc = casting_.getBodyTransform(s);
    const SimTK::Transform& xt = target_.getBodyTransform(s);
    const SimTK::Vec3 p = to_simtk(point_g);
    casting_.applyForceToBodyPoint(s, ~xc * p, force, body_forces);
    casting_.applyBodyTorque(s, torque, body_forces);
    target_.applyForceToBodyPoint(s, ~xt * p, -force, body_forces);
    target_.applyBodyTorque(s, -torque, body_forces);
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    if (!has_potential_energy()) return 0;
    const Evaluated& e = evaluate_at(s);
    double energy = 0;
    const auto& a = pair_.casting.areas();
    for (std::size_t i = 0; i < a.size(); ++i)
      if (e.fields.pressure[i] > 0) energy += 0.5 * e.fields.pressure[i] * e.fields.depth[i] * a[i];
    return energy;
  }

  bool dependsOnlyOnPositions() const override { return true; }

  [[nodiscard]] bool has_potential_energy() const { return pair_.config.law == PressureLaw::linear; }
  [[nodiscard]] const ContactPair<double, TreeKind>& pair() const { return pair_; }
  [[nodiscard]] const ContactReport<double>& last_report() const { return last_.report; }
  [[nodiscard]] const ContactFields<double>& last_fields() const { return last_.fields; }
  /// The casting mesh's pose in the target mesh's frame at the latest evaluation.
  [[nodiscard]] const Pose<double>& last_casting_in_target() const { return last_.pose; }
  /// The casting mesh's pose in the target mesh's frame at state `s` (what `evaluate` is given).
  [[nodiscard]] Pose<double> casting_in_target(const SimTK::State& s) const {
    return (to_pose(target_.getBodyTransform(s)) * target_mesh_).inverse() *
           (to_pose(casting_.getBodyTransform(s)) * casting_mesh_);
  }
  [[nodiscard]] std::size_t evaluations() const { return evaluations_; }
  /// Threads each evaluation uses (1: the calling thread only; the faces are independent and summed
  /// in face order, so any count gives the same bits).
  void set_threads(unsigned threads) { threads_ = std::max(1u, threads); }
  /// Wall time spent inside `evaluate` over all evaluations (s).
  [[nodiscard]] double evaluation_seconds() const { return seconds_; }

 private:
  struct Evaluated {
    bool valid = false;
    Pose<double> pose = Pose<double>::Identity(), target_in_ground = Pose<double>::Identity();
    ContactReport<double> report;
    ContactFields<double> fields;
  };
  /// One evaluation per relative pose: the force and the energy at the same state share it, and
  /// so do states where both bodies moved together (the target's ground pose is refreshed).
  const Evaluated& evaluate_at(const SimTK::State& s) const {
    const Pose<double> pose = casting_in_target(s);
    last_.target_in_ground = to_pose(target_.getBodyTransform(s)) * target_mesh_;
    if (last_.valid && last_.pose.matrix() == pose.matrix()) return last_;
    const auto t0 = std::chrono::steady_clock::now();
    last_.report = threads_ > 1
                       ? evaluate(ParallelPolicy(threads_), pair_, pose, last_.fields, use_cache_ ? &cache_ : nullptr)
                       : evaluate(pair_, pose, last_.fields, use_cache_ ? &cache_ : nullptr);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    last_.pose = pose;
    last_.valid = true;
    ++evaluations_;
    return last_;
  }

  SimTK::MobilizedBody casting_, target_;
  Pose<double> casting_mesh_, target_mesh_;
  ContactPair<double, TreeKind> pair_;
  bool use_cache_;
  mutable ContactCache cache_;
  mutable Evaluated last_;
  mutable std::size_t evaluations_ = 0;
  mutable double seconds_ = 0;
  unsigned threads_ = 1;
};

/// The contact of `pair` between two bodies as a Simbody force element (see the file comment).
template <class TreeKind = WideTree<double>>
class ContactForce : public SimTK::Force::Custom {
 public:
  ContactForce(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& casting,
               const Pose<double>& casting_mesh_in_body, const SimTK::MobilizedBody& target,
               const Pose<double>& target_mesh_in_body, ContactPair<double, TreeKind> pair,
               bool use_cache = true)
      : SimTK::Force::Custom(forces, new ContactForceImpl<TreeKind>(casting, casting_mesh_in_body, target,
                                                                    target_mesh_in_body, std::move(pair),
                                                                    use_cache)) {}
  [[nodiscard]] const ContactForceImpl<TreeKind>& impl() const {
    return static_cast<const ContactForceImpl<TreeKind>&>(getImplementation());
  }
  [[nodiscard]] ContactForceImpl<TreeKind>& impl_mut() {
    return static_cast<ContactForceImpl<TreeKind>&>(updImplementation());
  }
};

}  // namespace raycontact::simbody
