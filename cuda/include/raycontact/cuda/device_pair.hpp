#pragma once
// raycontact::cuda: the GPU back end. Host-only header (no CUDA headers): link raycontact::cuda.
// A DevicePair is a ContactPair uploaded once (casting faces, per-face data and the target tree,
// built on the GPU or copied from a host build); per evaluation only the pose(s) go up and the
// summaries come down. Kernels share the library's device-safe code: nearest_hit on the binary
// AABB tree, intersect_face for the cache, face_contact for depth and pressure.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <raycontact/contact/contact_pair.hpp>
#include <raycontact/contact/evaluate.hpp>
#include <raycontact/contact/stiffness.hpp>
#include <raycontact/tree/build.hpp>

namespace raycontact::cuda {

/// True when the CUDA runtime finds a usable device.
bool device_available();
/// Name of device 0 (e.g. "NVIDIA H100 80GB HBM3"), or the reason there is none.
std::string device_name();

/// The cuda execution policy: a CUDA stream owned by this object. Every DevicePair made with a
/// policy enqueues its work on that stream. CUDA errors surface as raycontact::Error naming the
/// call.
class Policy {
 public:
  Policy();
  ~Policy();
  Policy(const Policy&) = delete;
  Policy& operator=(const Policy&) = delete;
  void synchronize() const;
  [[nodiscard]] void* native_stream() const { return stream_; }

 private:
  void* stream_ = nullptr;
};

/// How the device's target tree is made: a linear BVH (Morton codes, Karras 2012 topology,
/// parallel AABB refit) built on the GPU, or the host's binary AABB tree (tree/build.hpp) copied.
/// Both are laid out like Tree<Aabb<T>> and traversed by the same nearest_hit.
enum class TreeBuild { device_lbvh, host_binary_aabb };

struct DeviceTreeInfo {
  std::size_t nodes = 0;
  std::uint32_t depth = 0;
  double build_ms = 0;  // device build (LBVH) or host build + upload
};

/// The plain data a DevicePair is made from (filled by the constructor template).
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
  const Tree<Aabb<T>>* host_tree = nullptr;
};

template <class T>
class DevicePair;

/// Several pairs (e.g. tibiofemoral and patellofemoral, all on one policy's stream), pair i at
/// pose i, in one launch; each pair uses its cache slot 0 when use_cache. With `stiffness`, also
/// each job's 6x6 contact stiffness (contact_stiffness's, computed on the device from the faces
/// of the same evaluation, reduced in double in a fixed order; each pair at most once per call).
template <class T>
std::vector<ContactReport<T>> evaluate_pairs(
    const std::vector<DevicePair<T>*>& pairs, const std::vector<Pose<T>>& poses,
    bool use_cache = true, std::vector<ContactStiffness<double>>* stiffness = nullptr);

template <class T>
class DevicePair {
 public:
  /// Uploads `pair` (validated first). With TreeBuild::host_binary_aabb the tree is built on the
  /// host with build<Aabb<T>> and copied; by default it is built on the device.
  template <class TreeKind>
  DevicePair(const Policy& policy, const ContactPair<T, TreeKind>& pair,
             TreeBuild how = TreeBuild::device_lbvh) {
    validate(pair);
    HostPairData<T> d;
    d.casting = &pair.casting;
    d.target = &pair.target;
    d.casting_thickness = &pair.casting_thickness;
    d.target_thickness = &pair.target_thickness;
    d.casting_region = &pair.casting_region;
    d.region_count = pair.region_count;
    d.params = ::raycontact::detail::face_kernel_params(pair);
    d.moment_point = pair.config.moment_point;
    Tree<Aabb<T>> host;
    if (how == TreeBuild::host_binary_aabb) {
      host = build<Aabb<T>>(seq, pair.target, BuildConfig{});
      d.host_tree = &host;
    }
    init(policy, d);
  }
  ~DevicePair();
  DevicePair(DevicePair&&) noexcept;
  DevicePair& operator=(DevicePair&&) noexcept;

  /// One pose, cache slot 0 (when use_cache). Per-face results are copied back only when
  /// `fields` is given; `stats` (nullable) receives the traversal counters.
  ContactReport<T> evaluate(const Pose<T>& pose, ContactFields<T>* fields = nullptr,
                            bool use_cache = true, QueryStats* stats = nullptr);
  /// Many poses in one launch; pose i uses cache slot i when use_cache (independent trajectories).
  std::vector<ContactReport<T>> evaluate_batch(const std::vector<Pose<T>>& poses,
                                               bool use_cache = false);
  /// Forgets every cached face (all slots).
  void clear_cache();

  [[nodiscard]] const DeviceTreeInfo& tree_info() const;
  [[nodiscard]] std::size_t casting_faces() const;

  struct Impl;
  struct ImplDeleter {
    void operator()(Impl* p) const;  // defined where Impl is complete
  };

 private:
  void init(const Policy& policy, const HostPairData<T>& data);
  std::unique_ptr<Impl, ImplDeleter> impl_;
  friend std::vector<ContactReport<T>> evaluate_pairs<T>(const std::vector<DevicePair<T>*>&,
                                                         const std::vector<Pose<T>>&, bool,
                                                         std::vector<ContactStiffness<double>>*);
};

}  // namespace raycontact::cuda
