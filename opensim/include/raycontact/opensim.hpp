#pragma once
/// Module `opensim` (opt-in, beside the core; needs pugixml): OpenSim models (.osim) and tables
/// (.mot/.sto), forward kinematics, and muscle and ligament path wrapping over the models'
/// cylinders and ellipsoids, the models' Smith2018 contacts and their joint mechanics along a
/// motion (OpenSim JAM's conventions), JointMechanicsTool's settings files. The core never
/// includes it. Not in this umbrella: opensim/comak.hpp (the knee solver on a JAM model) and
/// opensim/jam_h5.hpp (the .h5 writer: needs HDF5).
#include "opensim/body_transforms.hpp"
#include "opensim/comak_inputs.hpp"
#include "opensim/comak_settings.hpp"
#include "opensim/contact.hpp"
#include "opensim/external_loads.hpp"
#include "opensim/inverse_dynamics.hpp"
#include "opensim/joint_mechanics.hpp"
#include "opensim/joint_mechanics_settings.hpp"
#include "opensim/kinematics.hpp"
#include "opensim/model.hpp"
#include "opensim/paths.hpp"
#include "opensim/signal.hpp"
#include "opensim/table.hpp"
