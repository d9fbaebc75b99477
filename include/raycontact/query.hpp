#pragma once
/// Layer `query`: nearest-hit ray queries against a tree (single rays, interleaved, packets),
/// their brute-force reference, the orientation check and the unpruned box census.
#include "query/box_census.hpp"
#include "query/brute_force.hpp"
#include "query/facing_check.hpp"
#include "query/nearest_hit.hpp"
#include "query/nearest_hit_packet.hpp"
#include "query/nearest_hit_wide.hpp"
