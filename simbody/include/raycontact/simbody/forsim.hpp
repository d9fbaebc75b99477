#pragma once
/// OpenSim JAM's forward simulation (ForsimTool, opensim-jam fb77705) on Simbody (issue 28 item 3):
/// an OpenSim model built by build_simbody_model with, as ForsimTool sets them up,
/// - every coordinate locked at its default value (frozen into the tree: build_simbody_model's
///   `frozen`) but the settings' unconstrained ones and those of the prescribed coordinates file
///   (each a SimmSpline of time through the file's rows, rotational ones in degrees;
///   opensim::CubicSpline, as a Simbody PrescribedMotion constraint);
/// - gravity, every SpringGeneralizedForce (CoordinateSprings: JAM's knee models damp each knee and
///   patella coordinate), every Blankevoort1991Ligament with JAM's damping (LigamentForce), every muscle at the
///   constant muscle control as a Millard2012 muscle (MuscleForce), every
///   Smith2018ArticularContactForce as a ContactForce between the bodies its meshes are on, the
///   external loads file's forces (ExternalLoadsForce: linear in time between the data's rows);
/// - Simbody's CPodes BDF/Newton integrator (ForsimTool's) at the settings' accuracy and step
///   limits, stepped to every report time.
/// The actuator input file's muscle controls and activations (ForsimTool's columns; a MUSCLE_force
/// column is noted and its muscle runs at control 0, as ForsimTool drops the override: run_forsim).
/// Muscles: rigid or compliant tendons and activation dynamics as ForsimTool sets each up (see
/// run_forsim; MuscleForce), the compliant fibres started in static equilibrium
/// (equilibrate_muscles). Refused by name: muscles without a control, a prescribed or
/// unconstrained coordinate the model does not have.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <raycontact/opensim/contact.hpp>
#include <raycontact/opensim/forsim_settings.hpp>
#include <raycontact/opensim/signal.hpp>
#include <raycontact/opensim/table.hpp>

#include "contact_force.hpp"
#include "coordinate_springs.hpp"
#include "external_loads_force.hpp"
#include "ligament_force.hpp"
#include "muscle_force.hpp"

namespace raycontact::simbody {

/// A CubicSpline of time as a SimTK::Function (what a PrescribedMotion constraint follows).
class TimeSpline : public SimTK::Function {
 public:
  explicit TimeSpline(opensim::CubicSpline s) : s_(std::move(s)) {}
  SimTK::Real calcValue(const SimTK::Vector& x) const override { return s_(x[0], 0); }
  SimTK::Real calcDerivative(const SimTK::Array_<int>& d, const SimTK::Vector& x) const override {
    return d.size() > 2 ? 0.0 : s_(x[0], int(d.size()));
  }
  int getArgumentSize() const override { return 1; }
  int getMaxDerivativeOrder() const override { return 2; }

 private:
  opensim::CubicSpline s_;
};

/// A forward simulation's outputs at the report times.
struct ForsimResult {
  std::vector<double> time;
  std::vector<std::vector<double>> q, u;  // [report][model coordinate], rad or m (/s)
  std::vector<std::vector<double>> muscle_force, ligament_force;  // [report][model order], N
  std::vector<std::string> contact_names;
  /// [report][contact], N: the force on the casting mesh in the casting mesh's frame (JAM's
  /// ForceReporter casting.total.contact_force)
  std::vector<std::vector<Eigen::Vector3d>> contact_force;
  /// [report][muscle]: the fibre length (m) and activation states (NaN for a muscle without).
  std::vector<std::vector<double>> muscle_fiber_length, muscle_activation;
  long steps = 0, contact_evaluations = 0;
  /// The integrator's own counts (SimTK::Integrator): steps attempted (taken + rejected), error-
  /// test failures, Newton iterations, realizations of the system.
  long steps_attempted = 0, error_test_failures = 0, newton_iterations = 0, realizations = 0;
  double seconds = 0, contact_seconds = 0;  // wall time in all, and inside the contact evaluations
  std::vector<std::string> notes;
};

namespace detail {
inline int coordinate_of(const opensim::Model& m, const std::string& label) {
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    const opensim::Coordinate& co = m.coordinates[c];
    if (label == co.name || (co.joint >= 0 && label == m.coordinate_path(co)))
      return int(c);
  }
  return -1;
}
}  // namespace detail

/// Runs the forward simulation `s` describes on model `m` (see the file comment) from its start
/// to its stop time (`stop_override` > 0: to that time instead). `contact_cache` false: every
/// contact evaluation searches from the tree's root (the same answer; for timing the cache).
/// `contact_threads` > 1: each contact evaluation on that many threads (the same bits).
inline ForsimResult run_forsim(const opensim::Model& m, const opensim::ForsimSettings& s,
                               double stop_override = -1, bool contact_cache = true,
                               unsigned contact_threads = 1) {
  const std::string who = s.path + ": ";
  if (!m.muscles.empty() && s.constant_muscle_control < 0 && s.actuator_input_file.empty())
    throw Error(who + "no constant_muscle_control and no actuator_input_file: the muscles have no control");
  ForsimResult r;
  for (const std::string& u : s.unsupported) r.notes.push_back("not used: " + u);
  // Coordinates: unconstrained, prescribed (splines of time), the rest locked at their defaults.
  std::vector<int> state(m.coordinates.size(), 0);  // 0 locked, 1 free, 2 prescribed
  for (const std::string& p : s.unconstrained_coordinates) {
    const int c = detail::coordinate_of(m, p);
    if (c < 0) throw Error(who + "unconstrained coordinate " + p + " is not a coordinate of " + m.path);
    state[std::size_t(c)] = 1;
  }
  std::vector<std::unique_ptr<opensim::CubicSpline>> prescribed(m.coordinates.size());
  double t0 = s.start_time, t1 = s.stop_time;
  if (!s.prescribed_coordinates_file.empty()) {
    const opensim::Table t = opensim::read_table(s.prescribed_coordinates_file);
    std::vector<double> time;
    for (const auto& row : t.rows) time.push_back(row[0]);
    if (time.size() < 2) throw Error(s.prescribed_coordinates_file + ": fewer than 2 rows");
    if (t0 < 0) t0 = time.front();
    if (t1 < 0) t1 = time.back();
    for (std::size_t k = 1; k < t.columns.size(); ++k) {
      const int c = detail::coordinate_of(m, t.columns[k]);
      if (c < 0) {  // ForsimTool warns and goes on
        r.notes.push_back("prescribed column " + t.columns[k] + " is not a coordinate of the model: ignored");
        continue;
      }
      std::vector<double> v;
      for (const auto& row : t.rows)
        v.push_back(m.coordinates[std::size_t(c)].rotational() ? row[k] * pi<double> / 180 : row[k]);
      prescribed[std::size_t(c)] = std::make_unique<opensim::CubicSpline>(time, v);
      state[std::size_t(c)] = 2;
    }
  }
  if (t0 < 0) t0 = 0;
  if (stop_override > 0) t1 = stop_override;
  if (!(t1 > t0)) throw Error(who + "no time range (stop_time after start_time, or a prescribed coordinates file)");
  // Locked coordinates are frozen into the tree (no state, no constraint; ForsimTool locks them).
  std::vector<double> frozen(m.coordinates.size(), std::nan(""));
  for (std::size_t c = 0; c < m.coordinates.size(); ++c)
    if (state[c] == 0) frozen[c] = m.coordinates[c].default_value;
  std::unique_ptr<SimbodyModel> sm = build_simbody_model(m, frozen);
  SimTK::Force::UniformGravity gravity(sm->forces, sm->matter, to_simtk(m.gravity));
  LigamentForce ligaments(m, *sm);
  CoordinateSprings springs(m, *sm);
  std::unique_ptr<ExternalLoadsForce> external;
  if (!s.external_loads_file.empty())
    external = std::make_unique<ExternalLoadsForce>(opensim::read_external_loads(s.external_loads_file, m), *sm);
  // Muscles as ForsimTool (opensim-jam fb77705, ForsimTool::initializeActuators) sets them up:
  // those of the actuator_input_file keep the model's ignore_tendon_compliance and
  // ignore_activation_dynamics (NAME_activation: activation dynamics off, the column is the
  // activation), NAME_control / NAME_activation columns are SimmSplines of time, and a
  // NAME_force column's override is set on a state its initSystem() then replaces, so that muscle
  // runs with no controller (control 0: JAM's isometric-extension result shows vasint_r at 7-15 N
  // where the file prescribes 0-500 N), noted; every other muscle gets the settings' flags and
  // constant_muscle_control. NAME: the muscle's name or path.
  std::unique_ptr<MuscleForce> muscles;
  if (!m.muscles.empty()) {
    std::vector<MuscleMode> modes(m.muscles.size(),
                                  MuscleMode{!s.ignore_tendon_compliance, !s.ignore_activation_dynamics});
    std::vector<double> control(m.muscles.size(), std::max(s.constant_muscle_control, 0.0));
    std::vector<std::pair<std::size_t, opensim::CubicSpline>> splines;  // the file's columns
    if (!s.actuator_input_file.empty()) {
      const opensim::Table t = opensim::read_table(s.actuator_input_file);
      std::vector<double> time;
      for (const auto& row : t.rows) time.push_back(row[0]);
      for (std::size_t k = 1; k < t.columns.size(); ++k) {
        const std::string& label = t.columns[k];
        const std::size_t us = label.find_last_of('_');
        const std::string kind = us == std::string::npos ? "" : label.substr(us + 1);
        std::string name = us == std::string::npos ? label : label.substr(0, us);
        if (name.rfind("/forceset/", 0) == 0) name = name.substr(10);
        int mi = -1;
        for (std::size_t i = 0; i < m.muscles.size(); ++i)
          if (m.muscles[i].name == name) mi = int(i);
        if (mi < 0 || (kind != "control" && kind != "activation" && kind != "force"))
          throw Error(s.actuator_input_file + ": column " + label +
                      " is not MUSCLE_control, MUSCLE_activation or MUSCLE_force of a muscle of the model");
        const opensim::Muscle& mu = m.muscles[std::size_t(mi)];
        const auto i = std::size_t(mi);
        modes[i] = MuscleMode{!mu.ignore_tendon_compliance, kind != "activation" && !mu.ignore_activation_dynamics};
        control[i] = 0;
        if (kind == "force") {
          r.notes.push_back("column " + label + ": ForsimTool drops MUSCLE_force overrides (set on a state its "
                            "initSystem replaces); " + mu.name + " runs with control 0, as in JAM's results");
          continue;
        }
        std::vector<double> v;
        for (const auto& row : t.rows) v.push_back(row[k]);
        splines.emplace_back(i, opensim::CubicSpline(time, v));
      }
    }
    muscles = std::make_unique<MuscleForce>(m, *sm, std::move(control), std::move(modes));
    for (auto& [i, spline] : splines)
      muscles->impl_mut().set_control_function(i, [f = std::move(spline)](double x) { return f(x); });
  } else if (!s.actuator_input_file.empty()) {
    throw Error(who + "an actuator_input_file for a model without muscles");
  }
  std::vector<ContactForce<>> contacts;
  for (const opensim::ContactForce& cf : m.contact_forces) {
    const opensim::ContactDefinition d = opensim::contact_definition(m, cf.name);
    const opensim::Frame& fc = m.frames[std::size_t(d.casting_frame)];
    const opensim::Frame& ft = m.frames[std::size_t(d.target_frame)];
    contacts.emplace_back(sm->forces, sm->body[std::size_t(fc.body)], fc.pose * d.casting_pose,
                          sm->body[std::size_t(ft.body)], ft.pose * d.target_pose, opensim::pair_of(d), contact_cache);
    contacts.back().impl_mut().set_threads(contact_threads);
    r.contact_names.push_back(cf.name);
  }
  std::vector<double> q0 = m.default_coordinates();
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    const SimbodyModel::Slot& slot = sm->coordinate[c];
    if (slot.body < 0 || state[c] != 2) continue;
    q0[c] = (*prescribed[c])(t0);
    const SimTK::Function* f = new TimeSpline(*prescribed[c]);
    SimTK::Constraint::PrescribedMotion(sm->matter, f, sm->body[std::size_t(slot.body)].getMobilizedBodyIndex(),
                                        SimTK::MobilizerQIndex(slot.q));
  }
  SimTK::State st = sm->system.realizeTopology();
  sm->set_coordinates(st, q0);
  st.setTime(t0);
  sm->system.realize(st, SimTK::Stage::Position);
  sm->system.project(st, 1e-10);
  if (muscles && s.equilibrate_muscles) muscles->impl().equilibrate(st);

  SimTK::CPodesIntegrator integ(sm->system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(s.integrator_accuracy);
  if (s.minimum_time_step > 0) integ.setMinimumStepSize(s.minimum_time_step);
  integ.setMaximumStepSize(s.maximum_time_step);
  if (s.internal_step_limit > 0) integ.setInternalStepLimit(s.internal_step_limit);
  SimTK::TimeStepper ts(sm->system, integ);
  ts.initialize(st);
  const auto start = std::chrono::steady_clock::now();
  const int n = int(std::lround((t1 - t0) / s.report_time_step));
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + i * s.report_time_step;
    if (i > 0) ts.stepTo(t);
    // The forces at the reported state itself (the integrator's last force evaluation may have
    // been at a trial or perturbed state): a copy with its forces invalidated, realized again.
    SimTK::State a = integ.getState();
    a.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    sm->system.realize(a, SimTK::Stage::Dynamics);
    r.time.push_back(a.getTime());
    std::vector<double> q(m.coordinates.size(), 0.0), u(m.coordinates.size(), 0.0);
    for (std::size_t c = 0; c < q.size(); ++c) {
      const SimbodyModel::Slot& slot = sm->coordinate[c];
      if (slot.body < 0) {
        q[c] = std::isnan(sm->frozen[c]) ? m.coordinates[c].default_value : sm->frozen[c];
        continue;
      }
      q[c] = sm->body[std::size_t(slot.body)].getOneQ(a, slot.q);
      u[c] = sm->body[std::size_t(slot.body)].getOneU(a, SimTK::MobilizerUIndex(slot.q));
    }
    r.q.push_back(std::move(q));
    r.u.push_back(std::move(u));
    r.ligament_force.push_back(ligaments.impl().last_force());
    std::vector<double> mf, ml, ma;
    if (muscles)
      for (std::size_t mi = 0; mi < m.muscles.size(); ++mi) {
        mf.push_back(muscles->impl().last()[mi].tendon_force);
        ml.push_back(muscles->impl().fiber_length_state(a, mi));
        ma.push_back(muscles->impl().activation_state(a, mi));
      }
    r.muscle_force.push_back(std::move(mf));
    r.muscle_fiber_length.push_back(std::move(ml));
    r.muscle_activation.push_back(std::move(ma));
    std::vector<Eigen::Vector3d> cf;
    for (const ContactForce<>& c : contacts) {
      const auto& rep = c.impl().last_report();
      cf.push_back(c.impl().last_casting_in_target().linear().transpose() * raycontact::to_eigen(rep.total.force));
    }
    r.contact_force.push_back(std::move(cf));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = long(integ.getNumStepsTaken());
  r.steps_attempted = long(integ.getNumStepsAttempted());
  r.error_test_failures = long(integ.getNumErrorTestFailures());
  r.newton_iterations = long(integ.getNumIterations());
  r.realizations = long(integ.getNumRealizations());
  for (const ContactForce<>& c : contacts) {
    r.contact_evaluations += long(c.impl().evaluations());
    r.contact_seconds += c.impl().evaluation_seconds();
  }
  return r;
}

/// ForsimTool's states file (BASENAME_states.sto): time, then each coordinate's
/// /jointset/JOINT/COORDINATE/value and /speed in the model's order (rad, m; inDegrees=no).
inline void write_forsim_states(const std::string& path, const opensim::Model& m, const ForsimResult& r) {
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  // muscles with states: /forceset/M/activation and /forceset/M/fiber_length, as OpenSim names them
  std::vector<std::pair<std::size_t, bool>> muscle_states;  // (muscle, activation?)
  if (!r.time.empty())
    for (std::size_t i = 0; i < m.muscles.size() && i < r.muscle_activation[0].size(); ++i) {
      if (!std::isnan(r.muscle_activation[0][i])) muscle_states.emplace_back(i, true);
      if (!std::isnan(r.muscle_fiber_length[0][i])) muscle_states.emplace_back(i, false);
    }
  out << "States\ninDegrees=no\nnColumns=" << 2 * m.coordinates.size() + muscle_states.size() + 1
      << "\nnRows=" << r.time.size() << "\nDataType=double\nversion=3\nendheader\ntime";
  for (const opensim::Coordinate& c : m.coordinates) {
    const std::string p = m.coordinate_path(c);
    out << '\t' << p << "/value\t" << p << "/speed";
  }
  for (const auto& [i, act] : muscle_states)
    out << "\t/forceset/" << m.muscles[i].name << (act ? "/activation" : "/fiber_length");
  out << '\n' << std::setprecision(16);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    out << r.time[k];
    for (std::size_t c = 0; c < m.coordinates.size(); ++c) out << '\t' << r.q[k][c] << '\t' << r.u[k][c];
    for (const auto& [i, act] : muscle_states)
      out << '\t' << (act ? r.muscle_activation[k][i] : r.muscle_fiber_length[k][i]);
    out << '\n';
  }
  if (!out) throw Error(path + ": write failed");
}

/// ForceReporter's columns of what the simulation applied (BASENAME_ForceReporter_forces.sto):
/// each muscle's force (NAME), each ligament's NAME.force_total, each contact's
/// FORCE.casting.total.contact_force_x/_y/_z (on the casting mesh, in its frame, as JAM), in N.
inline void write_forsim_forces(const std::string& path, const opensim::Model& m, const ForsimResult& r) {
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  const std::size_t n = m.muscles.size() + m.ligaments.size() + 3 * r.contact_names.size();
  out << "ModelForces\nversion=1\nnRows=" << r.time.size() << "\nnColumns=" << n + 1
      << "\ninDegrees=no\nendheader\ntime";
  for (const opensim::Muscle& mu : m.muscles) out << '\t' << mu.name;
  for (const opensim::Ligament& l : m.ligaments) out << '\t' << l.name << ".force_total";
  for (const std::string& c : r.contact_names)
    for (const char* a : {"x", "y", "z"}) out << '\t' << c << ".casting.total.contact_force_" << a;
  out << '\n' << std::setprecision(10);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    out << r.time[k];
    for (std::size_t i = 0; i < m.muscles.size(); ++i)
      out << '\t' << (i < r.muscle_force[k].size() ? r.muscle_force[k][i] : 0.0);
    for (std::size_t i = 0; i < m.ligaments.size(); ++i) out << '\t' << r.ligament_force[k][i];
    for (const Eigen::Vector3d& f : r.contact_force[k]) out << '\t' << f.x() << '\t' << f.y() << '\t' << f.z();
    out << '\n';
  }
  if (!out) throw Error(path + ": write failed");
}

}  // namespace raycontact::simbody
