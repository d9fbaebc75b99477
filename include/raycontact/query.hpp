#pragma once
/// Layer `query`: nearest-hit ray queries against a tree, and their brute-force reference.
#include "query/brute_force.hpp"
#include "query/facing_check.hpp"
#include "query/nearest_hit.hpp"
#include "query/nearest_hit_wide.hpp"
