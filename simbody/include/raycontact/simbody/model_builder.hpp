#pragma once
/// An OpenSim model (opensim::Model, as read by raycontact/opensim/model.hpp) as a Simbody
/// multibody system (issue 28 item 2, first part: the tree): every body with its mass, mass centre
/// and inertia; CustomJoint and PinJoint as MobilizedBody::FunctionBased (the spatial transform's
/// six axes and functions, as OpenSim itself builds a CustomJoint: rotations about the axes in
/// turn, translations along theirs, each function of one coordinate or constant), WeldJoint as
/// MobilizedBody::Weld; the joints' parent and child offset frames as the mobilizers' inboard and
/// outboard frames. Other joint types are refused by name. Coordinates can be frozen at a value
/// (`frozen`): their axes become constants, a joint left with no free coordinate a Weld, so a
/// locked coordinate costs neither a state nor a constraint (ForsimTool's locked coordinates:
/// the same motion as a lock constraint, exactly).
///
///   const opensim::Model m = opensim::read_model("lenhart2015.osim");
///   std::unique_ptr<simbody::SimbodyModel> s = simbody::build_simbody_model(m);
///   SimTK::State state = s->system.realizeTopology();
///   s->set_coordinates(state, q);   // per opensim::Model coordinate, rad or m
///
/// Needs the opensim module (pugixml) besides Simbody.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <raycontact/opensim/model.hpp>

#include "contact_force.hpp"

namespace raycontact::simbody {

/// An opensim::Function of one coordinate (or of none: a constant) as a SimTK::Function, with
/// its first and second derivatives.
class CoordinateFunction : public SimTK::Function {
 public:
  /// has_argument false: the constant f(at).
  CoordinateFunction(opensim::Function f, bool has_argument, double at = 0)
      : f_(std::move(f)), n_(has_argument ? 1 : 0), at_(at) {}
  SimTK::Real calcValue(const SimTK::Vector& x) const override { return f_.value(n_ ? x[0] : at_); }
  SimTK::Real calcDerivative(const SimTK::Array_<int>& components, const SimTK::Vector& x) const override {
    if (n_ == 0) return 0;
    return f_.derivative(x[0], int(components.size()));
  }
  int getArgumentSize() const override { return n_; }
  int getMaxDerivativeOrder() const override { return 2; }

 private:
  opensim::Function f_;
  int n_;
  double at_;
};

/// SimTK::Transform from a raycontact pose.
inline SimTK::Transform to_transform(const Pose<double>& p) {
  const Eigen::Matrix3d& a = p.linear();
  const SimTK::Mat33 r(a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2), a(2, 0), a(2, 1), a(2, 2));
  return SimTK::Transform(SimTK::Rotation(r, true), SimTK::Vec3(p.translation().x(), p.translation().y(),
                                                                p.translation().z()));
}

/// The Simbody system of an OpenSim model, and where each of its bodies and coordinates went.
struct SimbodyModel {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody> body;  // per opensim::Model body ([0]: ground)
  struct Slot {
    int body = -1;  // index into `body` (the joint's child), -1: no mobility carries it (frozen)
    int q = 0;      // its generalized coordinate within that mobilizer
  };
  /// Per coordinate: the value a frozen one keeps (NaN where it is a mobility).
  std::vector<double> frozen;
  std::vector<Slot> coordinate;  // per opensim::Model coordinate

  /// Sets every coordinate's value (rad or m, opensim::Model's order).
  void set_coordinates(SimTK::State& s, const std::vector<double>& q) const {
    if (q.size() != coordinate.size())
      throw Error("simbody model: " + std::to_string(q.size()) + " coordinate values for " +
                  std::to_string(coordinate.size()) + " coordinates");
    for (std::size_t c = 0; c < q.size(); ++c)
      if (coordinate[c].body >= 0) body[std::size_t(coordinate[c].body)].setOneQ(s, coordinate[c].q, q[c]);
  }
};

namespace detail {
inline SimTK::Body::Rigid rigid_body(const opensim::Body& b) {
  const Eigen::Vector3d& c = b.mass_center;
  // inertia about the body origin: about the mass centre plus m (|c|^2 1 - c c^T)
  const Eigen::Matrix3d io = b.inertia + b.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  const SimTK::Inertia inertia(SimTK::Vec3(io(0, 0), io(1, 1), io(2, 2)), SimTK::Vec3(io(0, 1), io(0, 2), io(1, 2)));
  return SimTK::Body::Rigid(SimTK::MassProperties(b.mass, SimTK::Vec3(c.x(), c.y(), c.z()), inertia));
}
}  // namespace detail

/// Builds the model's tree (see the file comment). `frozen` (empty, or one entry per coordinate):
/// NaN keeps a coordinate a mobility, a value freezes it there. Throws Error naming a joint whose
/// type is not built or a body not connected to ground.
inline std::unique_ptr<SimbodyModel> build_simbody_model(const opensim::Model& m,
                                                         const std::vector<double>& frozen = {}) {
  if (!frozen.empty() && frozen.size() != m.coordinates.size())
    throw Error("simbody model: " + std::to_string(frozen.size()) + " frozen values for " +
                std::to_string(m.coordinates.size()) + " coordinates");
  auto out = std::make_unique<SimbodyModel>();
  out->body.resize(m.bodies.size());
  out->body[0] = out->matter.updGround();
  out->coordinate.assign(m.coordinates.size(), {});
  out->frozen = frozen.empty() ? std::vector<double>(m.coordinates.size(), std::nan("")) : frozen;
  std::vector<double> q_frozen = m.default_coordinates();  // the welds' and constants' values
  for (std::size_t c = 0; c < q_frozen.size(); ++c)
    if (!std::isnan(out->frozen[c])) q_frozen[c] = out->frozen[c];
  std::vector<char> done(m.bodies.size(), 0);
  done[0] = 1;
  for (std::size_t pass = 0, left = m.joints.size(); left > 0; ++pass) {
    if (pass > m.joints.size()) throw Error(m.path + ": a body is not connected to ground");
    left = 0;
    for (const opensim::Joint& j : m.joints) {
      const auto c = std::size_t(j.child_body);
      if (done[c]) continue;
      if (!done[std::size_t(j.parent_body)]) {
        ++left;
        continue;
      }
      const opensim::Frame& pf = m.frames[std::size_t(j.parent_frame)];
      const opensim::Frame& cf = m.frames[std::size_t(j.child_frame)];
      SimTK::MobilizedBody& parent = out->body[std::size_t(j.parent_body)];
      const SimTK::Transform x_pf = to_transform(pf.pose), x_bm = to_transform(cf.pose);
      const SimTK::Body::Rigid info = detail::rigid_body(m.bodies[c]);
      std::vector<int> mobile;  // the joint's coordinates that stay mobilities
      for (int k : j.coordinates)
        if (std::isnan(out->frozen[std::size_t(k)])) mobile.push_back(k);
      const bool custom = j.type == "CustomJoint" || j.type == "PinJoint";
      if (j.type == "WeldJoint" || (custom && mobile.empty())) {
        // a CustomJoint without (free) coordinates is its constant transform, welded
        const SimTK::Transform x_fm = to_transform(j.transform(q_frozen));
        out->body[c] = SimTK::MobilizedBody::Weld(parent, x_pf * x_fm, info, x_bm);
      } else if (custom) {
        std::vector<const SimTK::Function*> functions;
        std::vector<std::vector<int>> inputs;
        std::vector<SimTK::Vec3> axes;
        for (const opensim::TransformAxis& a : j.axes) {
          int local = -1;
          for (std::size_t k = 0; k < mobile.size(); ++k)
            if (mobile[k] == a.coordinate) local = int(k);
          const double at = a.coordinate >= 0 ? q_frozen[std::size_t(a.coordinate)] : 0.0;
          functions.push_back(new CoordinateFunction(a.function, local >= 0, at));
          inputs.push_back(local >= 0 ? std::vector<int>{local} : std::vector<int>{});
          axes.push_back(SimTK::Vec3(a.axis.x(), a.axis.y(), a.axis.z()));
        }
        out->body[c] = SimTK::MobilizedBody::FunctionBased(parent, x_pf, info, x_bm, int(mobile.size()),
                                                           functions, inputs, axes);
        for (std::size_t k = 0; k < mobile.size(); ++k) out->coordinate[std::size_t(mobile[k])] = {int(c), int(k)};
      } else {
        throw Error(m.path + ": joint " + j.name + " is a " + j.type +
                    ", which the Simbody builder does not build (CustomJoint, PinJoint, WeldJoint)");
      }
      done[c] = 1;
    }
  }
  for (std::size_t b = 1; b < m.bodies.size(); ++b)
    if (!done[b]) throw Error(m.path + ": body " + m.bodies[b].name + " has no joint to ground");
  return out;
}

}  // namespace raycontact::simbody
