#pragma once
/// Layer `geometry`: device-safe vectors, rays, bounding volumes and their ray tests; rotation_xyz,
/// the Vec3 <-> Eigen converters and Morton order (host).
#include "geometry/aabb.hpp"
#include "geometry/eigen_interop.hpp"
#include "geometry/morton.hpp"
#include "geometry/obb.hpp"
#include "geometry/ray.hpp"
#include "geometry/ray_triangle.hpp"
#include "geometry/rotation.hpp"
#include "geometry/vec3.hpp"
