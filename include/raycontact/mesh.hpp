#pragma once
/// Layer `mesh`: the indexed triangle mesh, file readers and writers, diagnostics.
#include "mesh/boundary_edges.hpp"
#include "mesh/diagnostics.hpp"
#include "mesh/obj.hpp"
#include "mesh/read_mesh.hpp"
#include "mesh/read_options.hpp"
#include "mesh/require_valid.hpp"
#include "mesh/stl.hpp"
#include "mesh/triangle_mesh.hpp"
#include "mesh/unit_check.hpp"
#include "mesh/vtp.hpp"
