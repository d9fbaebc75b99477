#pragma once
/// The knee-mechanics module: a quasi-static knee (tibiofemoral and patellofemoral coordinates,
/// ligaments, muscles, two contact pairs) solved frame by frame as OpenSim JAM's COMAK solves it
/// (static optimization of the muscles with the secondary coordinates at equilibrium).
/// model.hpp (the model), frame.hpp (a frame's inputs), solver.hpp (one frame), cycle.hpp
/// (run_cycle over a trial). Reading such a knee from an OpenSim model is the opensim module's
/// (raycontact/opensim/comak.hpp). The core never includes it.
#include "knee/cycle.hpp"
#include "knee/frame.hpp"
#include "knee/kinematics.hpp"
#include "knee/knee_joint.hpp"
#include "knee/model.hpp"
#include "knee/paths.hpp"
#include "knee/solver.hpp"
#include "knee/static_optimization.hpp"
