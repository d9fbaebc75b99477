#pragma once
/// The Blankevoort & Huiskes (1991) ligament law, as OpenSim JAM's Blankevoort1991Ligament
/// computes it (opensim-jam fb77705, src/Blankevoort1991Ligament.cpp): strain e = l / l0 - 1;
/// spring force zero in compression, k e^2 / (2 e_t) in the toe region up to the transition strain
/// e_t, k (e - e_t / 2) beyond (value and slope continuous at e_t); damping force c de/dt while
/// stretched and lengthening, phased in over 0 < e < 0.01 by Simbody's smooth step (c in N s: JAM
/// multiplies the strain rate by the damping coefficient alone, not by k; checked against JAM's
/// walking .h5, where total - spring is c de/dt to 4e-3 N); total force max(0, spring + damping).
/// k in N (force per unit strain).
#include <algorithm>

namespace raycontact::knee {

struct Blankevoort {
  double stiffness = 0;     // k, N
  double slack_length = 0;  // m
  double transition_strain = 0.06;
  double damping = 0.003;  // c, N s (JAM's damping_coefficient)
};

inline double blankevoort_spring_force(const Blankevoort& b, double strain) {
  if (!(strain > 0)) return 0;
  const double e_t = b.transition_strain;
  return strain < e_t ? b.stiffness * strain * strain / (2 * e_t)
                      : b.stiffness * (strain - 0.5 * e_t);
}

/// Simbody's Function::Step(0, 1, 0, 0.01) at the strain: x^3 (10 - 15 x + 6 x^2), x = e / 0.01.
inline double blankevoort_damping_force(const Blankevoort& b, double strain, double strain_rate) {
  if (!(strain > 0 && strain_rate > 0)) return 0;
  const double x = std::min(strain / 0.01, 1.0);
  return b.damping * strain_rate * x * x * x * (10 + x * (6 * x - 15));
}

/// The total force; the quasi-static solver passes strain_rate = 0 (no damping).
inline double blankevoort_force(const Blankevoort& b, double strain, double strain_rate = 0) {
  return std::max(0.0, blankevoort_spring_force(b, strain) +
                           blankevoort_damping_force(b, strain, strain_rate));
}

/// The spring's potential energy (J): l0 times the integral of the spring force over strain,
/// k l0 e^3 / (6 e_t) in the toe region, k l0 (e_t^2 / 6 + e (e - e_t) / 2) beyond (JAM's
/// computePotentialEnergy), 0 in compression.
inline double blankevoort_potential_energy(const Blankevoort& b, double strain) {
  if (!(strain > 0)) return 0;
  const double e_t = b.transition_strain, kl = b.stiffness * b.slack_length;
  return strain < e_t ? kl * strain * strain * strain / (6 * e_t)
                      : kl * (e_t * e_t / 6 + 0.5 * strain * (strain - e_t));
}

/// df/de of the spring force.
inline double blankevoort_slope(const Blankevoort& b, double strain) {
  if (!(strain > 0)) return 0;
  return strain < b.transition_strain ? b.stiffness * strain / b.transition_strain : b.stiffness;
}

}  // namespace raycontact::knee
