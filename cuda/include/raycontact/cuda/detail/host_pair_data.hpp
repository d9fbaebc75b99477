#pragma once
// Internal to raycontact::cuda: the plain host data a DevicePair is uploaded from (made by its
// constructor template, read by cuda/src/device_pair.cu), and the device side's forward
// declaration. Never included by users.
#include <cstdint>
#include <vector>

#include <raycontact/contact/contact_pair.hpp>
#include <raycontact/contact/detail/face_kernel.hpp>
#include <raycontact/tree/tree.hpp>

namespace raycontact::cuda::detail {

template <class T>
struct HostPairData {
  const TriangleMesh<T>* casting = nullptr;
  const TriangleMesh<T>* target = nullptr;
  const std::vector<T>* casting_thickness = nullptr;
  const std::vector<T>* target_thickness = nullptr;
  const std::vector<std::int32_t>* casting_region = nullptr;
  std::int32_t region_count = 1;
  ::raycontact::detail::FaceKernelParams<T> params{};
  Vec3<T> moment_point{T(0), T(0), T(0)};
  const Tree<Aabb<T>>* host_tree = nullptr;  // copied instead of an LBVH build when given
  std::vector<Warning> warnings;              // the pair's input checks, copied into each report
};

template <class T, class TreeKind>
HostPairData<T> host_pair_data(const ContactPair<T, TreeKind>& pair, const Tree<Aabb<T>>* host_tree) {
  HostPairData<T> d;
  d.casting = &pair.casting;
  d.target = &pair.target;
  d.casting_thickness = &pair.casting_thickness;
  d.target_thickness = &pair.target_thickness;
  d.casting_region = &pair.casting_region;
  d.region_count = pair.region_count;
  d.params = ::raycontact::detail::face_kernel_params(pair);
  d.moment_point = pair.config.moment_point;
  d.host_tree = host_tree;
  d.warnings = pair.warnings;  // what the CPU evaluate copies too (set by make_contact_pair)
  return d;
}

template <class T>
struct DevicePairImpl;  // cuda/src/device_pair.cu

/// T in a non-deduced context (std::type_identity_t of C++20): lets `nullptr` stand for fields.
template <class T>
struct NonDeduced {
  using type = T;
};
template <class T>
using non_deduced_t = typename NonDeduced<T>::type;

}  // namespace raycontact::cuda::detail
