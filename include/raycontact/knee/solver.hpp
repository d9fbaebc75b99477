#pragma once
/// Quasi-static knee equilibrium at one frame: flexion prescribed; the 11 secondary coordinates
/// (tibiofemoral adduction, rotation, 3 translations; 6 patellofemoral) solved so that contact,
/// ligaments, muscles and the external load balance; muscle activations by static optimization
/// over the whole leg, as COMAK: minimize sum a_i^2 + sum (r_j)^2 subject to the moment balance
/// of every primary coordinate (hip flexion, adduction, rotation, knee flexion, ankle, subtalar:
/// A a + R r = tau, static_optimization.hpp), a_min <= a_i <= 1. The hip and ankle rows use
/// each muscle's moment arm there (from the frame's posture) and the demanded net moments less
/// what the ligaments spanning those joints provide (paths.hpp: primary_ligament_forces); the knee
/// row uses each muscle's effective flexion generalized force with the secondary coordinates
/// following at equilibrium (a Schur complement of the Jacobian: the quadriceps extend the knee
/// only through the patella and its tendon), and its target s is found by a bracketed root
/// search on the true flexion residual at equilibrium. The secondary coordinates by a Newton
/// method with an energy line search (see inner_solve); contact Jacobian from the library's
/// analytic 6x6 contact stiffness (or finite differences, to compare), ligament and muscle
/// Jacobian by central differences (cheap: no contact).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include <raycontact/contact/stiffness.hpp>

#include <raycontact/knee/kinematics.hpp>
#include <raycontact/knee/model.hpp>
#include <raycontact/knee/paths.hpp>
#include <raycontact/knee/static_optimization.hpp>

namespace raycontact::knee {

/// The static optimization's muscle cost. comak: OpenSim JAM's COMAK (COMAKTarget::objectiveFunc,
/// opensim-jam fb77705): 1e6 V_i a_i^2 per muscle (V_i = l0 Fmax / 350 kPa, m^3) against
/// 1e3 (tau_j)^2 per reserve (JAM's reserve actuators have an optimal force of 1 N m), i.e. the
/// weights w_i = 1e3 V_i / R^2 in ours (sum w_i a_i^2 + sum r_j^2, tau_j = R r_j); unweighted:
/// sum a_i^2 + sum r_j^2; automatic: comak when every muscle has a volume, else unweighted.
enum class MuscleCost { automatic, comak, unweighted };

struct SolverOptions {
  int max_iterations = 60;         // Newton iterations per inner solve
  int max_frame_iterations = 400;  // all inner iterations of one frame
  double tolerance = 1.0;          // N on translational rows, N m / lever on rotational rows
  double lever = 0.05;             // m: scales rotations (rad) and moments (N m) to m and N
  double max_step = 1e-3;          // m (scaled): largest change of a coordinate per iterate
  double reserve_weight = 10.0;    // N m: reserve generalized force per unit "activation"
  double step_limit = 15.0;        // N m: largest change of the knee row's target per step
  double min_activation = 0.01;    // muscle tone: keeps the quadriceps-patella-tendon chain taut
  double tether_strain = 0.005;    // see Solver::ligament_forces
  bool analytic_stiffness = true;  // false: contact Jacobian by forward differences
  MuscleCost muscle_cost = MuscleCost::automatic;
  /// COMAK's secondary-coordinate damping (COMAKSecondaryCoordinate comak_damping; N s/m on
  /// translations, N m s/rad on rotations), in Solver::coord's order: each secondary coordinate
  /// gets the generalized force -c_i (q_i - q_i,prev) / dt toward the previous frame's solution
  /// (Solver::set_damping_reference). All zero: each frame's own equilibrium.
  std::array<double, 11> damping{};
};

/// The secondary damping of JAM's walking example (comak_settings.xml, in Solver::coord's order),
/// used for the synthetic knee, which has no settings file of its own.
constexpr std::array<double, 11> kComakExampleDamping{5, 5, 200, 200, 200, 0.1, 2, 2, 30, 30, 30};

/// The weights of a model's muscles in the activation QP under a cost (empty: unit weights).
inline Eigen::VectorXd muscle_cost_weights(const Model& m, const SolverOptions& opt) {
  bool all = !m.muscles.empty();
  for (const Muscle& mu : m.muscles) all = all && mu.volume > 0;
  if (opt.muscle_cost == MuscleCost::unweighted || (opt.muscle_cost == MuscleCost::automatic && !all))
    return {};
  Eigen::VectorXd w(Eigen::Index(m.muscles.size()));
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    if (!(m.muscles[i].volume > 0))
      throw raycontact::Error("gait: COMAK's muscle cost needs every muscle's volume (its optimal fibre length); " +
                              m.muscles[i].name + " has none");
    w[Eigen::Index(i)] = 1e3 * m.muscles[i].volume * m.muscles[i].cost_weight /
                         (opt.reserve_weight * opt.reserve_weight);
  }
  return w;
}

/// Everything computed at one state.
struct ForceState {
  raycontact::ContactReport<double> tf, pf;
  raycontact::ContactFields<double> tf_fields, pf_fields;  // per casting face
  Vec6 tf_wrench = Vec6::Zero(),
       pf_wrench = Vec6::Zero();  // on tibia / patella, femur frame, about its origin
  /// The contact stiffness at this state when the evaluation computed it (a ContactBackend, e.g.
  /// the GPU's); else the Jacobian computes it from the per-face fields.
  bool has_stiffness = false;
  Mat6x6 tf_stiffness = Mat6x6::Zero(), pf_stiffness = Mat6x6::Zero();
  std::vector<double> ligament_force, ligament_strain;
  std::vector<double> activation, muscle_force;
  double reserve = 0;                   // N m on the flexion coordinate
  std::vector<double> primary_reserve;  // N m at Model::primary
  Vec12 q_contact = Vec12::Zero(), q_ligament = Vec12::Zero(), q_muscle = Vec12::Zero(),
        q_external = Vec12::Zero(), q_damping = Vec12::Zero();
  Eigen::Matrix<double, 11, 1> residual;  // generalized-force balance of the secondary coordinates
  double flexion_residual = 0;            // N m: balance of the prescribed flexion coordinate
  double merit = 0;                       // max |scaled residual| (convergence test)
  double norm = 0;                        // 2-norm of the scaled residual (what the steps reduce)
};

struct FrameDiagnostics {
  int iterations = 0;
  int evaluations = 0;  // full contact evaluations (both pairs)
  double residual = 0;  // max |scaled residual| at the end
  bool converged = false;
};

struct Timers {
  double contact = 0, ligaments = 0, muscles = 0, solver = 0;
};

/// Where a Solver's contact evaluations go instead of its own pairs: e.g. a batch of variants
/// evaluated together (study/lockstep.hpp). Fills s.tf, s.pf (regions and totals) and either
/// both pairs' 6x6 contact stiffness at the poses (has_stiffness) or their per-face fields.
struct ContactBackend {
  virtual ~ContactBackend() = default;
  virtual void evaluate(const Pose& tibia, const Pose& patella, ForceState& s) = 0;
};

class Solver {
 public:
  explicit Solver(const Model& model, SolverOptions opt = {}, ContactBackend* backend = nullptr)
      : m_(model), opt_(opt), backend_(backend) {
    if (backend_ && !opt_.analytic_stiffness)
      throw raycontact::Error("gait: a contact backend needs the analytic stiffness");
    weight_ = muscle_cost_weights(m_, opt_);
    set_posture(m_.default_posture);
  }

  /// Solves one frame in place (q.tf[0] is the prescribed flexion; the rest is the initial guess).
  /// Outer loop: the activation QP over all primary rows, the knee row's target s found by a
  /// root search on the flexion residual at equilibrium (Newton steps from the predicted slope,
  /// about 1, until bracketed, then Illinois regula falsi). Inner loop: Newton with an energy
  /// line search on the 11 secondary coordinates, activations held.
  FrameDiagnostics solve(Coordinates& q, const FrameLoad& load, ForceState& out,
                         int max_iterations = 0) {
    using clock = std::chrono::steady_clock;
    const auto t_start = clock::now();
    const double contact_before = timers_.contact, lig_before = timers_.ligaments,
                 mus_before = timers_.muscles;
    FrameDiagnostics d;
    const int iters = max_iterations > 0 ? max_iterations : opt_.max_iterations;
    const std::size_t nm = m_.muscles.size(), np = m_.primary.size();
    if (activation_.size() != nm) activation_.assign(nm, opt_.min_activation);
    if (load.demand.size() != np || load.plus.size() != np || load.minus.size() != np)
      throw raycontact::Error(
          "gait: a frame must give a demand and two postures per primary coordinate");
    set_posture(load.posture.segment.empty() ? m_.default_posture : load.posture);
    ForceState cur = evaluate_state(q, load, activation_, reserve_);
    ++d.evaluations;
    inner_solve(q, load, cur, d, iters);
    // The QP's rows: hip and ankle moment arms from the postures (knee state held), then the
    // knee row: effective flexion generalized forces with the secondary coordinates following.
    Eigen::MatrixXd A(np + 1, nm);
    const auto poses = m_.poses(q);
    for (std::size_t j = 0; j < np; ++j) {
      const std::vector<PlacedPath> hi = place_all(m_.muscles, load.plus[j]),
                                    lo = place_all(m_.muscles, load.minus[j]);
      for (std::size_t i = 0; i < nm; ++i)
        A(Eigen::Index(j), Eigen::Index(i)) =
            -m_.muscles[i].max_force * (shape(poses, hi[i]).length - shape(poses, lo[i]).length) /
            (2 * load.h);
    }
    const std::vector<double> c = effective_moment_arms(q, cur, d.evaluations);
    for (std::size_t i = 0; i < nm; ++i) A(Eigen::Index(np), Eigen::Index(i)) = c[i];
    Eigen::VectorXd tau(np + 1),
        R = Eigen::VectorXd::Constant(Eigen::Index(np + 1), opt_.reserve_weight);
    const std::vector<double> lig = primary_ligament_forces(m_, q, load);
    for (std::size_t j = 0; j < np; ++j) tau[Eigen::Index(j)] = load.demand[j] - lig[j];
    auto knee_row = [&] {  // the muscles' and the reserve's effective knee generalized force
      double sum = reserve_;
      for (std::size_t i = 0; i < nm; ++i) sum += c[i] * activation_[i];
      return sum;
    };
    Eigen::VectorXd lambda = lambda_.size() == Eigen::Index(np + 1) ? lambda_ : Eigen::VectorXd();
    std::vector<double> primary_reserve;  // of the last QP (inner_solve replaces cur)
    auto flexion_balance = [&](double target) {
      tau[Eigen::Index(np)] = target;
      const ActivationSolution so = solve_activations(A, tau, R, opt_.min_activation, 1.0, lambda, weight_);
      lambda = so.lambda;
      for (std::size_t i = 0; i < nm; ++i) activation_[i] = so.a[Eigen::Index(i)];
      reserve_ = so.r[Eigen::Index(np)];
      primary_reserve.assign(so.r.data(), so.r.data() + np);
      cur = evaluate_state(q, load, activation_, reserve_);
      ++d.evaluations;
      inner_solve(q, load, cur, d, std::min(iters, opt_.max_frame_iterations - d.iterations));
      return cur.flexion_residual;
    };
    auto done = [&] {
      return cur.merit <= opt_.tolerance &&
             std::abs(cur.flexion_residual) / opt_.lever <= opt_.tolerance;
    };
    // F(s), the flexion residual at equilibrium, increases with s with a slope near 1.
    double l0 = knee_row() - cur.flexion_residual, f0 = flexion_balance(l0);
    double la = 0, fa = 0, lb = 0, fb = 0;
    bool bracket = false;
    int side = 0;
    for (int outer = 0; outer < 40 && !done() && d.iterations < opt_.max_frame_iterations;
         ++outer) {
      const double l1 = bracket ? (la * fb - lb * fa) / (fb - fa)
                                : l0 + std::clamp(-f0, -opt_.step_limit, opt_.step_limit);
      const double f1 = flexion_balance(l1);
      if (!bracket && f1 * f0 < 0) {
        bracket = true;
        la = l0, fa = f0, lb = l1, fb = f1;
      } else if (bracket) {
        if (f1 * fb < 0) {
          la = lb, fa = fb;
          side = 0;
        } else if (++side >= 2) {
          fa *= 0.5;  // Illinois: halve the stale end
        }
        lb = l1, fb = f1;
      }
      l0 = l1, f0 = f1;
    }
    lambda_ = lambda;
    d.residual = std::max(cur.merit, std::abs(cur.flexion_residual) / opt_.lever);
    d.converged = d.residual <= opt_.tolerance;
    cur.primary_reserve = std::move(primary_reserve);
    out = std::move(cur);
    const double total = std::chrono::duration<double>(clock::now() - t_start).count();
    timers_.solver += total - (timers_.contact - contact_before) -
                      (timers_.ligaments - lig_before) - (timers_.muscles - mus_before);
    return d;
  }

  /// Each ligament's line (its path's nodes, tangent points included) in the femur frame.
  [[nodiscard]] std::vector<std::vector<Vec3>> ligament_lines(const Coordinates& q) const {
    const auto poses = m_.poses(q);
    std::vector<std::vector<Vec3>> out;
    for (const PlacedPath& p : ligaments_) {
      out.emplace_back();
      for (const PathPoint& n : shape(poses, p).nodes) out.back().push_back(world(poses, n));
    }
    return out;
  }

  /// Places every ligament and muscle by a posture (see paths.hpp); solve() does it per frame.
  void set_posture(const Posture& p) {
    ligaments_ = place_all(m_.ligaments, p);
    muscles_ = place_all(m_.muscles, p);
  }

  /// The state at q with the given activations (contact with the temporal-coherence caches).
  ForceState evaluate_state(const Coordinates& q, const FrameLoad& load,
                            const std::vector<double>& activation, double reserve) {
    using clock = std::chrono::steady_clock;
    ForceState s;
    const Kinematics k = kinematics(m_, q);
    auto t0 = clock::now();
    if (backend_) {
      backend_->evaluate(k.poses[tibia], k.poses[patella], s);
    } else {
      s.tf = raycontact::evaluate(m_.tf_pair, k.poses[tibia], s.tf_fields, &tf_cache_);
      s.pf = raycontact::evaluate(m_.pf_pair, k.poses[patella], s.pf_fields, &pf_cache_);
    }
    auto t1 = clock::now();
    timers_.contact += std::chrono::duration<double>(t1 - t0).count();
    s.tf_wrench = wrench(s.tf);
    s.pf_wrench = wrench(s.pf);
    s.q_contact << k.jt.transpose() * s.tf_wrench, k.jp.transpose() * s.pf_wrench;
    s.q_ligament = ligament_forces(k, &s);
    auto t2 = clock::now();
    timers_.ligaments += std::chrono::duration<double>(t2 - t1).count();
    s.q_external.head<6>() = load.generalized + k.jt.transpose() * load.wrench;
    s.activation = activation;
    s.muscle_force.resize(activation.size());
    for (std::size_t i = 0; i < activation.size(); ++i)
      s.muscle_force[i] = activation[i] * m_.muscles[i].max_force;
    s.reserve = reserve;
    s.q_muscle = muscle_forces(k, activation);
    s.q_muscle[0] += reserve;
    timers_.muscles += std::chrono::duration<double>(clock::now() - t2).count();
    if (damping_dt_ > 0)
      for (int i = 0; i < 11; ++i)
        s.q_damping[i + 1] = -opt_.damping[std::size_t(i)] *
                             (coord(q, i) - coord(std::as_const(damping_reference_), i)) / damping_dt_;
    const Vec12 total = s.q_contact + s.q_ligament + s.q_muscle + s.q_external + s.q_damping;
    s.flexion_residual = total[0];
    s.residual = total.tail<11>();
    const Eigen::Matrix<double, 11, 1> scaled = scaled_residual(s);
    s.merit = scaled.cwiseAbs().maxCoeff();
    s.norm = scaled.norm();
    return s;
  }

  [[nodiscard]] const Timers& timers() const { return timers_; }

  /// The previous frame's solution and the time to it (s) for SolverOptions::damping; dt <= 0
  /// (the first frame) turns the damping off.
  void set_damping_reference(const Coordinates& previous, double dt) {
    damping_reference_ = previous;
    damping_dt_ = dt;
  }

  /// Index i of the 11 secondary coordinates: tf adduction, rotation, tx, ty, tz, then pf 0..5.
  static double& coord(Coordinates& q, int i) { return i < 5 ? q.tf[i + 1] : q.pf[i - 5]; }
  static double coord(const Coordinates& q, int i) { return i < 5 ? q.tf[i + 1] : q.pf[i - 5]; }
  static bool is_rotation(int i) { return i < 2 || (i >= 5 && i < 8); }

  /// The secondary residual in scaled units: rotational rows (N m) divided by the lever.
  [[nodiscard]] Eigen::Matrix<double, 11, 1> scaled_residual(const ForceState& st) const {
    Eigen::Matrix<double, 11, 1> r;
    for (int i = 0; i < 11; ++i) r[i] = st.residual[i] / (is_rotation(i) ? opt_.lever : 1);
    return r;
  }

 private:
  static Vec6 wrench(const raycontact::ContactReport<double>& r) {
    Vec6 w;
    w << r.total.force.x, r.total.force.y, r.total.force.z, r.total.moment.x, r.total.moment.y,
        r.total.moment.z;
    return w;
  }

  /// Generalized forces of the ligaments. For the Jacobian (`tethered`), a slack ligament
  /// (strain < 0) gets the law's slope at tether_strain as a fictitious stiffness: a slack tendon
  /// then still tells Newton which way restores its length (without it a slack patellar tendon
  /// leaves the patella on the convex trochlea with no restoring direction). Residuals use the true
  /// law.
  Vec12 ligament_forces(const Kinematics& k, ForceState* s, bool tethered = false) const {
    Vec12 qf = Vec12::Zero();
    for (std::size_t i = 0; i < m_.ligaments.size(); ++i) {
      const Blankevoort& law = m_.ligaments[i].law;
      const PathShape ps = shape(k.poses, ligaments_[i]);
      const double e = ps.length / law.slack_length - 1;
      const double f = tethered && e < 0 ? blankevoort_slope(law, opt_.tether_strain) * e
                                         : blankevoort_force(law, e);
      if (tethered ? f != 0 : f > 0) qf -= f * path_gradient(k, ps);
      if (s) {
        s->ligament_force.push_back(f);
        s->ligament_strain.push_back(e);
      }
    }
    return qf;
  }

  Vec12 muscle_forces(const Kinematics& k, const std::vector<double>& a) const {
    Vec12 qf = Vec12::Zero();
    for (std::size_t i = 0; i < m_.muscles.size(); ++i)
      if (a[i] > 0 && muscles_[i].crosses_knee)
        qf -= a[i] * m_.muscles[i].max_force * path_gradient(k, shape(k.poses, muscles_[i]));
    return qf;
  }

  /// Newton on the 11 secondary coordinates, activations held, treating the residual as the
  /// negative gradient of the potential energy (quasi-static equilibrium is an energy minimum):
  /// the stiffness H = -dR/dy is shifted by mu I until the step does positive work (R . step > 0,
  /// energy decreases), and the line search brackets the energy minimum along the step by the
  /// sign of R(alpha) . step (a secant search). A slack patellar tendon then lets the quadriceps
  /// pull the patella up the trochlea instead of leaving it balanced on the convex groove, where a
  /// plain least-squares step stalls. Scaled variables: rotations x lever, moments / lever.
  void inner_solve(Coordinates& q, const FrameLoad& load, ForceState& cur, FrameDiagnostics& d,
                   int iters) {
    using V11 = Eigen::Matrix<double, 11, 1>;
    using M11 = Eigen::Matrix<double, 11, 11>;
    auto moved = [&](const Coordinates& from, const V11& step) {
      Coordinates t = from;
      for (int i = 0; i < 11; ++i) coord(t, i) += step[i] / (is_rotation(i) ? opt_.lever : 1);
      return t;
    };
    double mu = 0;
    for (int it = 0; it < iters && cur.merit > opt_.tolerance; ++it, ++d.iterations) {
      const M11 jac = jacobian(q, cur, d.evaluations).bottomRows<11>();
      M11 h;
      for (int r = 0; r < 11; ++r)
        for (int c = 0; c < 11; ++c)
          h(r, c) =
              -jac(r, c) / (is_rotation(r) ? opt_.lever : 1) / (is_rotation(c) ? opt_.lever : 1);
      const V11 r0 = scaled_residual(cur);
      const double scale = h.diagonal().cwiseAbs().maxCoeff() + 1e-12;
      V11 step = V11::Zero();
      for (int tries = 0; tries < 30; ++tries) {
        step = (h + mu * scale * M11::Identity()).partialPivLu().solve(r0);
        if (step.allFinite() && r0.dot(step) > 0) break;
        mu = mu > 0 ? mu * 4 : 1e-6;
      }
      mu *= 0.25;
      if (mu < 1e-8) mu = 0;
      const double big = step.cwiseAbs().maxCoeff();
      if (!(big > 0) || !std::isfinite(big)) break;
      if (big > opt_.max_step) step *= opt_.max_step / big;
      // Secant search on g(alpha) = R(alpha) . step: g(0) > 0; find a point with g ~ 0 or accept
      // alpha = 1 while the energy still falls (g(1) > 0).
      const double g0 = r0.dot(step);
      double a_lo = 0, g_lo = g0, a_hi = 1;
      ForceState best = evaluate_state(moved(q, step), load, activation_, reserve_);
      ++d.evaluations;
      double g_hi = scaled_residual(best).dot(step), a_best = 1;
      // The full Newton step is taken whenever it reduces the residual (local quadratic
      // convergence); the energy bracket only steers the steps that do not.
      const bool newton_ok = best.norm < 0.9 * cur.norm;
      for (int ls = 0; ls < 6 && !newton_ok && g_hi < -0.5 * g0; ++ls) {
        const double a = std::clamp(a_lo + (a_hi - a_lo) * g_lo / (g_lo - g_hi),
                                    a_lo + 0.1 * (a_hi - a_lo), a_hi - 0.1 * (a_hi - a_lo));
        ForceState t = evaluate_state(moved(q, a * step), load, activation_, reserve_);
        ++d.evaluations;
        const double g = scaled_residual(t).dot(step);
        best = std::move(t);
        a_best = a;
        if (g > 0) {
          a_lo = a, g_lo = g;
          if (g < 0.5 * g0) break;
        } else {
          a_hi = a, g_hi = g;
        }
      }
      q = moved(q, a_best * step);
      cur = std::move(best);
    }
  }

  /// Each muscle's flexion generalized force at full activation with the secondary coordinates
  /// at equilibrium: g_0 - J_0 J_s^-1 g_s (a Schur complement of the Jacobian; the quadriceps
  /// extend the knee only through the patella and its tendon).
  std::vector<double> effective_moment_arms(const Coordinates& q, const ForceState& cur,
                                            int& evaluations) {
    const Eigen::Matrix<double, 12, 11> jac = jacobian(q, cur, evaluations);
    const Eigen::Matrix<double, 11, 11> j11 = jac.bottomRows<11>();
    const auto qr = j11.colPivHouseholderQr();
    const Kinematics k = kinematics(m_, q);
    std::vector<double> c(m_.muscles.size(), 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!muscles_[i].crosses_knee) continue;
      const Vec12 g = -m_.muscles[i].max_force * path_gradient(k, shape(k.poses, muscles_[i]));
      const Eigen::Matrix<double, 11, 1> dy = qr.solve(Eigen::Matrix<double, 11, 1>(g.tail<11>()));
      c[i] = g[0] - jac.row(0).dot(dy);
    }
    return c;
  }

  /// d(all 12 generalized forces)/d(secondary coordinates), 12 x 11, at the current state.
  Eigen::Matrix<double, 12, 11> jacobian(const Coordinates& q, const ForceState& s,
                                         int& evaluations) {
    using clock = std::chrono::steady_clock;
    Eigen::Matrix<double, 12, 11> j = Eigen::Matrix<double, 12, 11>::Zero();
    const Kinematics k = kinematics(m_, q);
    auto t0 = clock::now();
    if (opt_.analytic_stiffness) {
      const Mat6x6 kt =
          s.has_stiffness
              ? s.tf_stiffness
              : raycontact::contact_stiffness(m_.tf_pair, k.poses[tibia], s.tf_fields).matrix;
      const Mat6x6 kp =
          s.has_stiffness
              ? s.pf_stiffness
              : raycontact::contact_stiffness(m_.pf_pair, k.poses[patella], s.pf_fields).matrix;
      const Mat6x6 dt = k.jt.transpose() * kt * k.jt, dp = k.jp.transpose() * kp * k.jp;
      j.block<6, 5>(0, 0) = dt.block<6, 5>(0, 1);
      j.block<6, 6>(6, 5) = dp;
      // The joint's twist basis turns with the coordinates: d(J^T)/dq W, W held (no contact call).
      for (int c = 0; c < 11; ++c) {
        const double h = 1e-7;
        Coordinates a = q, b = q;
        coord(a, c) += h;
        coord(b, c) -= h;
        if (c < 5)
          j.block<6, 1>(0, c) +=
              (joint_twists(a.tf, Vec3::Zero(), m_.tf_axes) -
               joint_twists(b.tf, Vec3::Zero(), m_.tf_axes))
                  .transpose() *
              s.tf_wrench / (2 * h);
        else
          j.block<6, 1>(6, c) +=
              (joint_twists(a.pf, m_.patella_offset, m_.pf_axes) -
               joint_twists(b.pf, m_.patella_offset, m_.pf_axes))
                  .transpose() *
              s.pf_wrench / (2 * h);
      }
    } else {
      const double h = 1e-6;
      for (int c = 0; c < 11; ++c) {
        Coordinates qq = q;
        coord(qq, c) += h;
        const Kinematics kk = kinematics(m_, qq);
        Vec12 qc = s.q_contact;
        if (c < 5)
          qc.head<6>() =
              kk.jt.transpose() *
              wrench(raycontact::evaluate(m_.tf_pair, kk.poses[tibia], scratch_, &tf_cache_));
        else
          qc.tail<6>() =
              kk.jp.transpose() *
              wrench(raycontact::evaluate(m_.pf_pair, kk.poses[patella], scratch_, &pf_cache_));
        ++evaluations;
        j.col(c) += (qc - s.q_contact) / h;
      }
    }
    auto t1 = clock::now();
    timers_.contact += std::chrono::duration<double>(t1 - t0).count();
    // Ligaments and muscles (activations held): central differences, no contact involved.
    for (int c = 0; c < 11; ++c) {
      const double h = 1e-7;
      Coordinates a = q, b = q;
      coord(a, c) += h;
      coord(b, c) -= h;
      auto side = [&](const Coordinates& x) {
        const Kinematics kx = kinematics(m_, x);
        return Vec12(ligament_forces(kx, nullptr, true) + muscle_forces(kx, s.activation));
      };
      j.col(c) += (side(a) - side(b)) / (2 * h);
    }
    if (damping_dt_ > 0)  // the damping's own derivative: -c_i / dt on its coordinate
      for (int c = 0; c < 11; ++c) j(c + 1, c) -= opt_.damping[std::size_t(c)] / damping_dt_;
    timers_.ligaments += std::chrono::duration<double>(clock::now() - t1).count();
    return j;
  }

  const Model& m_;
  SolverOptions opt_;
  Eigen::VectorXd weight_;  // the muscles' cost weights (empty: unit)
  Coordinates damping_reference_;
  double damping_dt_ = 0;
  ContactBackend* backend_ = nullptr;
  raycontact::ContactCache tf_cache_, pf_cache_;
  raycontact::ContactFields<double> scratch_;
  template <class Line>  // Ligament or Muscle
  std::vector<PlacedPath> place_all(const std::vector<Line>& lines, const Posture& p) const {
    std::vector<PlacedPath> out;
    for (const Line& l : lines) out.push_back(place(m_, p, l.path));
    return out;
  }

  std::vector<PlacedPath> ligaments_, muscles_;  // placed by the frame's posture
  std::vector<double> activation_;               // warm start: the previous frame's
  double reserve_ = 0;
  Eigen::VectorXd lambda_;  // the QP's multipliers at the previous frame (warm start)
  Timers timers_;
};

}  // namespace raycontact::knee
