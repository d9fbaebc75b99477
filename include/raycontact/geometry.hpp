#pragma once
/// Layer `geometry`: device-safe vectors, rays, bounding volumes and their ray tests.
#include "geometry/aabb.hpp"
#include "geometry/obb.hpp"
#include "geometry/ray.hpp"
#include "geometry/ray_triangle.hpp"
#include "geometry/vec3.hpp"
