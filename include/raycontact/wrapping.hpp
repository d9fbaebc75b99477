#pragma once
/// Module `wrapping` (beside the core, no dependency): shortest paths of ligament and muscle
/// lines over cylinders and ellipsoids, as OpenSim's wrap surfaces. The core never includes it.
#include "wrapping/wrap.hpp"
