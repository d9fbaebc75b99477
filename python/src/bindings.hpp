#pragma once
// raycontact's Python module (pybind11): what its translation units share. The module is split by
// concept: module.cpp (the module, errors, version), mesh.cpp (Mesh), contact.cpp (Layer,
// ContactConfig, Cache, reports, the contact pair, the CUDA path), tools.cpp (VTP, synthetic knee,
// diagnostics), opensim.cpp (joint mechanics). Numpy in, numpy out, double precision.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic.hpp>
#ifdef RAYCONTACT_PYTHON_OPENSIM
#include <raycontact/opensim.hpp>
#endif
#ifdef RAYCONTACT_PYTHON_CUDA
#include <raycontact/cuda/device_pair.hpp>
#endif


namespace raycontact_python {

namespace py = pybind11;
using namespace raycontact;

using Mesh = TriangleMesh<double>;
using Pair = ContactPair<double>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// 16 row-major numbers as a pose: finite, bottom row 0 0 0 1 (evaluate checks the rotation).
inline Pose<double> pose_from_rows(const double* m, const std::string& who) {
  Pose<double> p;
  p.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m);
  if (!p.matrix().allFinite()) throw Error(who + ": the pose has NaN or Inf entries");
  if (!((p.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().sum() <= 1e-9))
    throw Error(who + ": the bottom row must be 0 0 0 1");
  return p;
}

/// A (4,4) numpy array as a pose.
inline Pose<double> to_pose(const py::handle& obj) {
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw Error("pose: expected a (4, 4) array (row-major casting-to-target transform)");
  return pose_from_rows(a.data(), "pose");
}

/// An (N,4,4) numpy array as N poses.
inline std::vector<Pose<double>> poses_from(const py::handle& obj) {
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw Error("poses: expected an (N, 4, 4) array");
  std::vector<Pose<double>> out;
  out.reserve(std::size_t(a.shape(0)));
  for (py::ssize_t n = 0; n < a.shape(0); ++n)
    out.push_back(pose_from_rows(a.data() + 16 * n, "poses[" + std::to_string(n) + "]"));
  return out;
}

inline Vec3<double> vec3_from(const py::handle& obj, const char* what) {
  const Array a = Array::ensure(obj);
  if (!a || a.size() != 3) throw Error(std::string(what) + ": expected 3 numbers");
  const double* d = a.data();
  return {d[0], d[1], d[2]};
}

inline py::array_t<double> vec(const Vec3<double>& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  m(0) = v.x, m(1) = v.y, m(2) = v.z;
  return a;
}

/// A view of `n` rows of `cols` numbers at `data`, kept alive by `owner` (no copy).
template <class X>
inline py::array view(const X* data, std::size_t n, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape{py::ssize_t(n)}, strides{py::ssize_t(cols * sizeof(X))};
  if (cols > 1) shape.push_back(py::ssize_t(cols)), strides.push_back(py::ssize_t(sizeof(X)));
  py::array a(py::dtype::of<X>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// From (n, 3) vertices and (m, 3) integer faces, through TriangleMesh::from_eigen (index checks).
inline Mesh mesh_from_numpy(const py::handle& vertices, const py::handle& faces) {
  using RowsD = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using RowsI = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Array v = Array::ensure(vertices);
  const IndexArray f = IndexArray::ensure(faces);
  if (!v || v.ndim() != 2 || v.shape(1) != 3) throw Error("vertices: expected an (n, 3) array");
  if (!f || f.ndim() != 2 || f.shape(1) != 3)
    throw Error("faces: expected an (m, 3) integer array");
  // IndexArray::ensure casts floats to integers by truncation: refuse a fractional index.
  const py::array given = py::array::ensure(faces);
  if (given && given.dtype().kind() == 'f') {
    const Array ff = Array::ensure(faces);
    for (py::ssize_t i = 0; i < ff.size(); ++i)
      if (!(std::isfinite(ff.data()[i]) && ff.data()[i] == std::floor(ff.data()[i])))
        throw Error("faces: index " + std::to_string(ff.data()[i]) + " (entry " +
                    std::to_string(i) + ") is not a whole number: faces must be integers");
  }
  for (py::ssize_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.data()[i]))
      throw Error("vertices: vertex " + std::to_string(i / 3) +
                  " has a non-finite coordinate (NaN or Inf)");
  return Mesh::from_eigen(Eigen::Map<const RowsD>(v.data(), v.shape(0), 3),
                          Eigen::Map<const RowsI>(f.data(), f.shape(0), 3));
}

inline std::vector<double> per_face(const py::handle& obj, std::size_t n, const char* what) {
  if (obj.is_none()) return {};
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 1 || std::size_t(a.shape(0)) != n)
    throw Error(std::string(what) + ": expected one value per face (" + std::to_string(n) + ")");
  return std::vector<double>(a.data(), a.data() + n);
}

/// Warnings as (code, message, count) tuples (raycontact.WarningRecord on the Python side).
inline py::list warning_list(const std::vector<Warning>& warnings) {
  py::list l;
  for (const Warning& w : warnings) l.append(py::make_tuple(w.code, w.message, w.count));
  return l;
}

void bind_mesh(py::module_& m);
void bind_contact(py::module_& m);
void bind_tools(py::module_& m);
void bind_opensim(py::module_& m);

}  // namespace raycontact_python
