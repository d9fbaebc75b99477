#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "../../core/scalar_traits.hpp"
#include "../../geometry/aabb.hpp"
#include "../../geometry/obb.hpp"
#include "../../mesh/triangle_mesh.hpp"

namespace raycontact::detail {

/// Per-face data the builders fit bounding volumes from, in double whatever the mesh scalar.
struct FaceMoments {
  Eigen::Vector3d p[3];  // vertices
  Eigen::Vector3d centroid;
  double area;
  Eigen::Matrix3d second;  // area/12 * (9 m m^T + p p^T + q q^T + r r^T) (Gottschalk et al. 1996)
};

template <class T>
std::vector<FaceMoments> face_moments(const TriangleMesh<T>& mesh) {
  std::vector<FaceMoments> out(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    FaceMoments& m = out[f];
    for (int k = 0; k < 3; ++k) {
      const auto& v = mesh.vertices()[mesh.faces()[f][std::size_t(k)]];
      m.p[k] = Eigen::Vector3d(double(v.x), double(v.y), double(v.z));
    }
    m.centroid = (m.p[0] + m.p[1] + m.p[2]) / 3.0;
    m.area = 0.5 * (m.p[1] - m.p[0]).cross(m.p[2] - m.p[0]).norm();
    if (!(m.area > 0)) m.area = 0;
    m.second =
        (m.area / 12.0) * (9.0 * m.centroid * m.centroid.transpose() + m.p[0] * m.p[0].transpose() +
                           m.p[1] * m.p[1].transpose() + m.p[2] * m.p[2].transpose());
  }
  return out;
}

/// How each bounding-volume type is fitted to a set of faces and which axes a split may use.
template <class BV>
struct BvFit;

/// Per-face data of AABB builds: the face's box and centroid (72 bytes: a build streams it per
/// level).
struct FaceBox {
  Eigen::Vector3d lo, hi, centroid;
};

template <class T>
struct BvFit<Aabb<T>> {
  using FaceData = FaceBox;
  static std::vector<FaceBox> face_data(const TriangleMesh<T>& mesh) {
    std::vector<FaceBox> out(mesh.face_count());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      Eigen::Vector3d p[3];
      for (int k = 0; k < 3; ++k) {
        const auto& v = mesh.vertices()[mesh.faces()[f][std::size_t(k)]];
        p[k] = Eigen::Vector3d(double(v.x), double(v.y), double(v.z));
      }
      out[f] = {p[0].cwiseMin(p[1]).cwiseMin(p[2]), p[0].cwiseMax(p[1]).cwiseMax(p[2]),
                (p[0] + p[1] + p[2]) / 3.0};
    }
    return out;
  }
  /// Tight box around the vertices, padded by ScalarTraits<T>::box_padding.
  static Aabb<T> fit(const std::vector<FaceBox>& fb, const std::uint32_t* prims, std::size_t n,
                     Eigen::Matrix3d& split_axes) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY),
                    hi = Eigen::Vector3d::Constant(-INFINITY);
    for (std::size_t i = 0; i < n; ++i)
      lo = lo.cwiseMin(fb[prims[i]].lo), hi = hi.cwiseMax(fb[prims[i]].hi);
    split_axes = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(
        ScalarTraits<T>::box_padding * (hi - lo).maxCoeff() + ScalarTraits<T>::box_padding_abs);
    lo -= pad, hi += pad;
    // Converting to T rounds by at most half an ulp; the padding (>= 1e-5 relative for float)
    // is far larger, so the T box still contains the triangles.
    Aabb<T> box;
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = T(lo[k] - 4 * std::numeric_limits<T>::epsilon() * std::abs(lo[k]));
      box.hi[k] = T(hi[k] + 4 * std::numeric_limits<T>::epsilon() * std::abs(hi[k]));
    }
    return box;
  }
  static Eigen::Vector3d extents(const Aabb<T>& b) {
    return Eigen::Vector3d(double(b.hi.x - b.lo.x), double(b.hi.y - b.lo.y),
                           double(b.hi.z - b.lo.z));
  }
};

template <class T>
struct BvFit<Obb<T>> {
  using FaceData = FaceMoments;
  static std::vector<FaceMoments> face_data(const TriangleMesh<T>& mesh) {
    return face_moments(mesh);
  }
  /// Axes: eigenvectors of the area-weighted covariance of the triangles (Gottschalk et al. 1996,
  /// as PQP fits them; a single triangle uses its own frame); extents: from the vertices
  /// projected on those axes; padded.
  static Obb<T> fit(const std::vector<FaceMoments>& fm, const std::uint32_t* prims, std::size_t n,
                    Eigen::Matrix3d& split_axes) {
    const Eigen::Matrix3d axes = principal_axes(fm, prims, n);  // columns
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY),
                    hi = Eigen::Vector3d::Constant(-INFINITY);
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& p : fm[prims[i]].p) {
        const Eigen::Vector3d q = axes.transpose() * p;
        lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      }
    const Eigen::Vector3d center = axes * (0.5 * (lo + hi));
    const double pad =
        ScalarTraits<T>::box_padding * (hi - lo).maxCoeff() + ScalarTraits<T>::box_padding_abs;
    // Padding also covers the rounding of centre and axes to T (relative error ~ epsilon(T)).
    const double rounding =
        8.0 * double(std::numeric_limits<T>::epsilon()) * ((hi - lo).norm() + center.norm());
    Obb<T> box;
    for (int k = 0; k < 3; ++k) {
      box.center[k] = T(center[k]);
      box.axis[k] = {T(axes(0, k)), T(axes(1, k)), T(axes(2, k))};
      box.half[k] = T(0.5 * (hi[k] - lo[k]) + pad + rounding);
    }
    split_axes = axes;
    return box;
  }
  /// Box axes for faces prims[0, n): a single triangle's own frame, else the covariance's
  /// eigenvectors (largest variance first), else (degenerate input) the coordinate axes.
  static Eigen::Matrix3d principal_axes(const std::vector<FaceMoments>& fm,
                                        const std::uint32_t* prims, std::size_t n) {
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns
    if (n == 1 && fm[prims[0]].area > 0) {
      // One triangle (every leaf of the paper's tree): its longest edge, the in-plane
      // perpendicular and the normal give the tightest box; no eigen-solve needed.
      const FaceMoments& m = fm[prims[0]];
      Eigen::Vector3d e[3] = {m.p[1] - m.p[0], m.p[2] - m.p[1], m.p[0] - m.p[2]};
      int k = 0;
      if (e[1].squaredNorm() > e[k].squaredNorm()) k = 1;
      if (e[2].squaredNorm() > e[k].squaredNorm()) k = 2;
      axes.col(0) = e[k].normalized();
      axes.col(2) = e[0].cross(-e[2]).normalized();
      axes.col(1) = axes.col(2).cross(axes.col(0));
      return axes;
    }
    double area = 0;
    Eigen::Vector3d am = Eigen::Vector3d::Zero();
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const FaceMoments& m = fm[prims[i]];
      area += m.area;
      am += m.area * m.centroid;
      s += m.second;
    }
    Eigen::Matrix3d cov;
    if (area > 0) {
      const Eigen::Vector3d mean = am / area;
      cov = s / area - mean * mean.transpose();
    } else {  // all faces degenerate: unweighted vertex covariance
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < n; ++i)
        for (const auto& p : fm[prims[i]].p) mean += p;
      mean /= double(3 * n);
      cov.setZero();
      for (std::size_t i = 0; i < n; ++i)
        for (const auto& p : fm[prims[i]].p) cov += (p - mean) * (p - mean).transpose();
      cov /= double(3 * n);
    }
    if (cov.allFinite() && cov.norm() > 0) {
      // Scale to unit size first: computeDirect is accurate only for well-scaled matrices.
      const double scale = cov.cwiseAbs().maxCoeff();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(cov / scale);
      Eigen::Matrix3d v = es.eigenvectors();
      const double ortho = (v.transpose() * v - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (v.allFinite() && ortho < 1e-6) {
        axes.col(0) = v.col(2).normalized();  // largest variance first
        axes.col(1) = (v.col(1) - v.col(1).dot(axes.col(0)) * axes.col(0)).normalized();
        axes.col(2) = axes.col(0).cross(axes.col(1));
      }
    }
    return axes;
  }
  static Eigen::Vector3d extents(const Obb<T>& b) {
    return Eigen::Vector3d(double(b.half.x), double(b.half.y), double(b.half.z));
  }
};

}  // namespace raycontact::detail
