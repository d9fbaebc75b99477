#pragma once
/// A frame of a gait cycle: what run_cycle solves at it and what the outputs report about it.
#include <raycontact/knee/model.hpp>

namespace raycontact::knee {

/// One frame of a gait cycle, what the solver is given (FrameLoad) with what the outputs report:
/// prescribed flexion and the external load on the tibia as
/// generalized forces of the tibiofemoral coordinates (what inverse dynamics reports, sign
/// flipped: the load the knee's tissues must balance); hip and ankle angles place the synthetic
/// leg's pelvis and foot, and their net moments are what the muscles must provide there.
struct GaitFrame {
  double percent = 0;
  double time_s = 0;  // the trial's time (real knee); percent of a kNormativeCycleSeconds cycle (synthetic: gait::kNormativeCycleSeconds)
  double flexion_deg = 0;
  bool stance = false;                                       // the foot on the ground
  double grf_vertical_bw = 0, grf_ap_bw = 0, grf_ml_bw = 0;  // on the foot, body weights
  double flexion_moment = 0;    // external flexion moment (N m/kg) = internal extensor moment
  double adduction_moment = 0;  // external adduction moment (N m/kg)
  double rotation_moment = 0;   // external internal-rotation moment (N m/kg)
  double hip_flexion_deg = 0, hip_adduction_deg = 0, ankle_dorsiflexion_deg = 0;
  double hip_flexion_demand = 0, hip_adduction_demand = 0,
         ankle_demand = 0;  // net (internal) moments, N m/kg, positive along the coordinate
  FrameLoad load;           // what the solver is given
};

}  // namespace raycontact::knee
