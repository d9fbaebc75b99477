#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "helpers.hpp"

using namespace raycontact;

TEST_CASE_TEMPLATE("ray-AABB slab test: hits, misses, axis-parallel rays", T, float, double) {
  const Aabb<T> box{{T(-1), T(-1), T(-1)}, {T(1), T(1), T(1)}};
  const T inf = infinity<T>();
  Interval<T> iv = intersect(box, Ray<T>{{T(-3), T(0), T(0)}, {T(1), T(0), T(0)}}, -inf, inf);
  CHECK(iv.t0 == doctest::Approx(2));
  CHECK(iv.t1 == doctest::Approx(4));
  // Axis-parallel ray outside the y slab: miss (no 0 * inf = NaN accepted as a hit).
  CHECK(intersect(box, Ray<T>{{T(-3), T(2), T(0)}, {T(1), T(0), T(0)}}, -inf, inf).empty());
  // Axis-parallel ray just inside a face plane: inside the slab (exactly on it is left open:
  // see detail/slab.hpp, safe because boxes are padded).
  CHECK_FALSE(
      intersect(box, Ray<T>{{T(-3), T(0.999), T(0)}, {T(1), T(0), T(0)}}, -inf, inf).empty());
  // Window clips: the box is behind the window.
  CHECK(intersect(box, Ray<T>{{T(-3), T(0), T(0)}, {T(1), T(0), T(0)}}, T(0), T(1)).empty());
  // Negative t: the box lies behind the origin.
  iv = intersect(box, Ray<T>{{T(3), T(0), T(0)}, {T(1), T(0), T(0)}}, -inf, inf);
  CHECK(iv.t0 == doctest::Approx(-4));
  CHECK(min_abs(iv) == doctest::Approx(2));
  // NaN rays: see "degenerate queries" (nearest_hit rejects them before any box test).
  // A zero direction from inside keeps the window; from outside it is empty.
  CHECK_FALSE(intersect(box, Ray<T>{{T(0), T(0), T(0)}, {T(0), T(0), T(0)}}, T(-1), T(1)).empty());
  CHECK(intersect(box, Ray<T>{{T(5), T(0), T(0)}, {T(0), T(0), T(0)}}, T(-1), T(1)).empty());
}

TEST_CASE_TEMPLATE("ray-OBB equals the ray-AABB test in the box frame (random rotations)", T, float,
                   double) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Matrix<double, 3, 3> R =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    Obb<T> obb;
    obb.center = {T(u(rng)), T(u(rng)), T(u(rng))};
    for (int k = 0; k < 3; ++k) obb.axis[k] = {T(R(0, k)), T(R(1, k)), T(R(2, k))};
    obb.half = {T(0.1 + std::abs(u(rng))), T(0.1 + std::abs(u(rng))), T(0.01 + std::abs(u(rng)))};
    const Ray<T> ray = test::random_ray<T>(rng, T(2));
    // Same ray in box coordinates against the axis-aligned box of the same half-extents.
    const Vec3<T> p = ray.origin - obb.center;
    const Ray<T> local{
        {dot(obb.axis[0], p), dot(obb.axis[1], p), dot(obb.axis[2], p)},
        {dot(obb.axis[0], ray.dir), dot(obb.axis[1], ray.dir), dot(obb.axis[2], ray.dir)}};
    const Aabb<T> aabb{T(-1) * obb.half, obb.half};
    const Interval<T> a = intersect(obb, ray, T(-5), T(5));
    const Interval<T> b = intersect(aabb, local, T(-5), T(5));
    REQUIRE(a.empty() == b.empty());
    if (!a.empty()) {
      CHECK(a.t0 == b.t0);
      CHECK(a.t1 == b.t1);
      // The midpoint of the interval is inside the box (tolerance: rounding of a unit-scale box).
      const Vec3<T> q = ray.origin + T(0.5) * (a.t0 + a.t1) * ray.dir - obb.center;
      for (int k = 0; k < 3; ++k) CHECK(std::abs(dot(obb.axis[k], q)) <= obb.half[k] * T(1.0001));
    }
  }
}

TEST_CASE_TEMPLATE("ray-triangle: signed t, barycentrics, parallel, window, NaN", T, float,
                   double) {
  const TriangleEdges<T> tri =
      make_triangle_edges<T>({T(0), T(0), T(0)}, {T(1), T(0), T(0)}, {T(0), T(1), T(0)});
  RayHit<T> h =
      intersect(tri, Ray<T>{{T(0.25), T(0.5), T(2)}, {T(0), T(0), T(-1)}}, T(-10), T(10), 3);
  REQUIRE(h.valid());
  CHECK(h.face == 3);
  CHECK(h.t == doctest::Approx(2));
  CHECK(h.u == doctest::Approx(0.25));
  CHECK(h.v == doctest::Approx(0.5));
  // Two-sided and signed: from below along -z the plane is behind (t = -2).
  h = intersect(tri, Ray<T>{{T(0.25), T(0.5), T(-2)}, {T(0), T(0), T(-1)}}, T(-10), T(10), 0);
  REQUIRE(h.valid());
  CHECK(h.t == doctest::Approx(-2));
  CHECK_FALSE(intersect(tri, Ray<T>{{T(0.25), T(0.5), T(-2)}, {T(0), T(0), T(-1)}}, T(0), T(10), 0)
                  .valid());
  CHECK_FALSE(intersect(tri, Ray<T>{{T(0.8), T(0.8), T(1)}, {T(0), T(0), T(-1)}}, T(-10), T(10), 0)
                  .valid());
  CHECK_FALSE(
      intersect(tri, Ray<T>{{T(0.2), T(0.2), T(1)}, {T(1), T(0), T(0)}}, T(-10), T(10), 0).valid());
  const T nan = std::numeric_limits<T>::quiet_NaN();
  CHECK_FALSE(
      intersect(tri, Ray<T>{{nan, T(0.2), T(1)}, {T(0), T(0), T(-1)}}, T(-10), T(10), 0).valid());
  const TriangleEdges<T> flat =
      make_triangle_edges<T>({T(0), T(0), T(0)}, {T(1), T(0), T(0)}, {T(2), T(0), T(0)});
  CHECK_FALSE(
      intersect(flat, Ray<T>{{T(0.5), T(0), T(1)}, {T(0), T(0), T(-1)}}, T(-10), T(10), 0).valid());
}

TEST_CASE_TEMPLATE("Eq. 2 depth equals -t for the ray's hit point", T, float, double) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Ray<T> ray = test::random_ray<T>(rng, T(1));
    Vec3<T> nt = normalized(Vec3<T>{T(0.1), T(0.2), T(-1)});
    if (dot(nt, ray.dir) > T(0)) nt = -nt;
    if (std::abs(dot(nt, ray.dir)) < T(0.2)) continue;
    const T t = T(0.01) * T(i % 7 - 3);
    const Vec3<T> p = ray.origin + t * ray.dir;
    CHECK(penetration_depth(p, ray.origin, nt, ray.dir) ==
          doctest::Approx(double(-t)).epsilon(1e-4).scale(1));
  }
}

TEST_CASE_TEMPLATE("pressure laws: zero at zero depth, positive, monotone, exact values", T, float,
                   double) {
  const T k = aggregate_modulus(T(10e6), T(0.45));
  CHECK(double(k) == doctest::Approx(0.55 * 10e6 / (1.45 * 0.1)).epsilon(1e-6));
  CHECK(double(aggregate_modulus(T(5e6), T(0))) == doctest::Approx(5e6).epsilon(1e-6));
  const T h = T(0.006), lim = T(0.95);
  for (PressureLaw law : {PressureLaw::linear, PressureLaw::logarithmic}) {
    CHECK(single_layer_pressure(law, T(0), h, k, lim).pressure == T(0));
    CHECK(single_layer_pressure(law, T(-0.001), h, k, lim).pressure == T(0));
    CHECK(single_layer_pressure(law, std::numeric_limits<T>::quiet_NaN(), h, k, lim).pressure ==
          T(0));
    T prev = T(0);
    for (int i = 1; i <= 200; ++i) {  // through and past d = h
      const T d = h * T(1.3) * T(i) / T(200);
      const PressureResult<T> p = single_layer_pressure(law, d, h, k, lim);
      CHECK(std::isfinite(p.pressure));
      CHECK(p.pressure > prev);
      CHECK(p.beyond_thickness == (d >= h));
      prev = p.pressure;
      const PressureResult<T> q = two_layer_pressure(law, d, T(0.002), k, T(0.004), T(2) * k, lim);
      CHECK(std::isfinite(q.pressure));
      CHECK(q.pressure > T(0));
    }
  }
  const T d = T(0.0012);
  CHECK(double(single_layer_pressure(PressureLaw::linear, d, h, k, lim).pressure) ==
        doctest::Approx(double(k * d / h)));
  CHECK(double(single_layer_pressure(PressureLaw::logarithmic, d, h, k, lim).pressure) ==
        doctest::Approx(-double(k) * std::log(1.0 - 0.2)).epsilon(1e-5));
  // The tangent continuation is continuous at d = log_limit * h.
  const T ds = lim * h;
  const T below =
      single_layer_pressure(PressureLaw::logarithmic, ds * (T(1) - T(1e-4)), h, k, lim).pressure;
  const PressureResult<T> above =
      single_layer_pressure(PressureLaw::logarithmic, ds * (T(1) + T(1e-4)), h, k, lim);
  CHECK(above.extrapolated);
  CHECK(double(above.pressure) == doctest::Approx(double(below)).epsilon(1e-2));
}

TEST_CASE_TEMPLATE(
    "two-layer series law: equal halves equal one layer; residual of the Newton solve", T, float,
    double) {
  const T k = aggregate_modulus(T(10e6), T(0.45)), h = T(0.006), lim = T(0.95);
  for (PressureLaw law : {PressureLaw::linear, PressureLaw::logarithmic})
    for (T d : {T(0.0001), T(0.001), T(0.003), T(0.005)}) {
      const T one = single_layer_pressure(law, d, h, k, lim).pressure;
      const T two = two_layer_pressure(law, d, h / 2, k, h / 2, k, lim).pressure;
      CHECK(double(two) ==
            doctest::Approx(double(one)).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-10));
    }
  // Unequal layers: each layer's own law, evaluated at the solved pressure, adds up to d.
  const T hc = T(0.002), ht = T(0.004), kc = k, kt = T(3) * k;
  for (T d : {T(0.0002), T(0.002), T(0.004), T(0.0056)}) {
    const T p = two_layer_pressure(PressureLaw::logarithmic, d, hc, kc, ht, kt, lim).pressure;
    const double dc = double(hc) * (1 - std::exp(-double(p) / double(kc)));
    const double dt = double(ht) * (1 - std::exp(-double(p) / double(kt)));
    CHECK(dc + dt == doctest::Approx(double(d)).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-10));
  }
}
