#pragma once
#include <cmath>

#include "../core/config.hpp"

namespace raycontact {

/// Plain 3-vector used inside kernels (trivially copyable, device-safe); Eigen is used at API
/// edges.
template <class T>
struct Vec3 {
  T x, y, z;

  RAYCONTACT_HD RAYCONTACT_INLINE T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  RAYCONTACT_HD RAYCONTACT_INLINE const T& operator[](int i) const {
    return i == 0 ? x : (i == 1 ? y : z);
  }
};

template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> operator+(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> operator-(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> operator-(const Vec3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> operator*(T s, const Vec3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> operator*(const Vec3<T>& a, T s) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T>& operator+=(Vec3<T>& a, const Vec3<T>& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE T norm(const Vec3<T>& a) {
  return std::sqrt(dot(a, a));
}
/// Unit vector along a; the zero vector stays zero (degenerate faces keep a zero normal).
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Vec3<T> normalized(const Vec3<T>& a) {
  const T n = norm(a);
  return n > T(0) ? (T(1) / n) * a : Vec3<T>{T(0), T(0), T(0)};
}
template <class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE bool is_finite(const Vec3<T>& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
template <class U, class T>
[[nodiscard]] RAYCONTACT_HD RAYCONTACT_INLINE Vec3<U> cast(const Vec3<T>& a) {
  return {U(a.x), U(a.y), U(a.z)};
}

}  // namespace raycontact
