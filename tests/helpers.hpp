#pragma once
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include <doctest/doctest.h>
#include <raycontact/raycontact.hpp>
#include <raycontact/remeshing.hpp>
#include <raycontact/synthetic.hpp>

namespace test {

/// The shipped knee: RAYCONTACT_KNEE_DIR from the environment (a relocated build, e.g. on a GPU
/// machine), else the folder CMake was configured with.
inline std::string knee_dir() {
  const char* env = std::getenv("RAYCONTACT_KNEE_DIR");
  return env && *env ? env : RAYCONTACT_KNEE_DIR;
}
inline bool have_knee() {
  return std::filesystem::exists(knee_dir() + "/lenhart2015-R-femur-cartilage.stl") &&
         std::filesystem::exists(knee_dir() + "/lenhart2015.osim");
}
/// The knee ships in data/lenhart2015: a test that needs it fails (never skips) without it.
#define REQUIRE_KNEE() \
  REQUIRE_MESSAGE(test::have_knee(), "the shipped knee data is missing at " << test::knee_dir())
inline std::string tmp(const std::string& name) {
  return std::string(RAYCONTACT_TEST_TMP) + "/" + name;
}

/// A generated or remeshed mesh must be clean: no degenerate, non-manifold, inconsistently
/// oriented or duplicate faces, no unused vertices.
inline void check_clean_mesh(const raycontact::TriangleMesh<double>& m) {
  const raycontact::MeshDiagnostics d = raycontact::diagnose(m);
  CHECK(d.degenerate_faces == 0);
  CHECK(d.non_manifold_edges == 0);
  CHECK(d.inconsistent_edges == 0);
  CHECK(d.unused_vertices == 0);
  CHECK(d.duplicate_faces == 0);
}

/// The message of the raycontact::Error that f throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const raycontact::Error& e) {
    return e.what();
  }
  return "";
}

/// Bumpy, randomly rotated height field: a stand-in for a cartilage surface (metres scale).
template <class T>
raycontact::TriangleMesh<T> random_surface(unsigned seed, std::size_t n = 30, T size = T(0.04)) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a1 = u(rng), a2 = u(rng), f1 = 60 + 40 * u(rng), f2 = 60 + 40 * u(rng);
  auto mesh = raycontact::make_height_field<T>(
      -size / 2, size / 2, -size / 2, size / 2, n, n, [&](T x, T y) {
        return T(0.002 * (a1 * std::sin(f1 * double(x)) + a2 * std::cos(f2 * double(y))));
      });
  const Eigen::Matrix<T, 3, 3> R = Eigen::Quaternion<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(u(rng)))
                                       .normalized()
                                       .toRotationMatrix();
  mesh.transform(R, Eigen::Matrix<T, 3, 1>(T(0.01 * u(rng)), T(0.01 * u(rng)), T(0.01 * u(rng))));
  return mesh;
}

/// Random triangle soup in a cube (overlapping triangles, slivers of all orientations).
template <class T>
raycontact::TriangleMesh<T> random_soup(unsigned seed, std::size_t n, T size = T(0.03)) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<raycontact::Vec3<T>> v;
  std::vector<typename raycontact::TriangleMesh<T>::Face> f;
  for (std::size_t i = 0; i < n; ++i) {
    const raycontact::Vec3<T> c{T(size * u(rng)), T(size * u(rng)), T(size * u(rng))};
    for (int k = 0; k < 3; ++k)
      v.push_back(c + raycontact::Vec3<T>{T(0.004 * u(rng)), T(0.004 * u(rng)), T(0.004 * u(rng))});
    f.push_back({std::uint32_t(3 * i), std::uint32_t(3 * i + 1), std::uint32_t(3 * i + 2)});
  }
  return raycontact::TriangleMesh<T>(std::move(v), std::move(f));
}

template <class T>
raycontact::Ray<T> random_ray(std::mt19937& rng, T size = T(0.03)) {
  std::uniform_real_distribution<double> u(-1, 1);
  raycontact::Vec3<T> d{T(u(rng)), T(u(rng)), T(u(rng))};
  return {{T(size * u(rng)), T(size * u(rng)), T(size * u(rng))}, raycontact::normalized(d)};
}

/// Every SIMD path this CPU runs (execution/simd.hpp), the baseline first: tests run each one.
inline std::vector<raycontact::SimdPath> simd_paths() {
  using raycontact::SimdPath;
  std::vector<SimdPath> p;
  for (int i = 0; i <= int(raycontact::detected_simd_path()); ++i) p.push_back(SimdPath(i));
  return p;
}

/// Restores the process-wide SIMD path when a test that sets one ends.
struct SimdPathGuard {
  raycontact::SimdPath saved = raycontact::simd_path();
  ~SimdPathGuard() { raycontact::set_simd_path(saved); }
};

}  // namespace test
