#pragma once
// The real knee (an OpenSim JAM model and its COMAK trial) is the library's OpenSim module
// (raycontact/opensim/comak.hpp): its names, in gait::, for the program and its studies.
#include <raycontact/opensim/comak.hpp>

#include "knee.hpp"

namespace gait {
using namespace raycontact::opensim::comak;  // NOLINT(google-build-using-namespace): the program's own namespace
}  // namespace gait
