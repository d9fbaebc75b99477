#pragma once
/// Module `remeshing` (opt-in, beside the core): isotropic remeshing to a target density and
/// 1-to-4 midpoint subdivision, for mesh-density studies. The core never includes it.
#include "remeshing/remesh.hpp"
#include "remeshing/subdivide.hpp"
