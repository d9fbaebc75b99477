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
#include <raycontact/execution/policy.hpp>
#include <raycontact/tree/build.hpp>

#include "detail/host_pair_data.hpp"

namespace raycontact::cuda {

/// True when the CUDA runtime finds a usable device.
bool device_available();
/// Name of device 0 (e.g. "NVIDIA H100 80GB HBM3"), or the reason there is none.
std::string device_name();

/// A CUDA stream owned by this object (created non-blocking, destroyed with it), for a Policy to
/// name. CUDA errors surface as raycontact::Error naming the call.
class Stream {
 public:
  Stream();
  ~Stream();
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;
  void synchronize() const;
  [[nodiscard]] void* native() const { return stream_; }

 private:
  void* stream_ = nullptr;
};

/// The cuda execution policy, passed first like seq and par: a cheap value naming a stream it
/// does not own (a cudaStream_t). The default names none: each DevicePair then uses its own
/// stream. Calls return after their results are on the host.
struct Policy : ExecutionPolicy<Policy> {
  constexpr Policy() = default;
  explicit Policy(const Stream& s) : stream(s.native()) {}
  constexpr explicit Policy(void* native_stream) : stream(native_stream) {}
  void* stream = nullptr;  // cudaStream_t; nullptr: the pair's own
};

/// The default cuda policy (each pair's own stream).
inline constexpr Policy device{};

/// How the device's target tree is made: a linear BVH (Morton codes, Karras 2012 topology,
/// parallel AABB refit) built on the GPU, or the host's binary AABB tree (tree/build.hpp) copied.
/// Both are laid out like Tree<Aabb<T>> and traversed by the same nearest_hit.
enum class TreeBuild { device_lbvh, host_binary_aabb };

struct DeviceTreeInfo {
  std::size_t nodes = 0;
  std::uint32_t depth = 0;
  double build_ms = 0;  // device build (LBVH) or host build + upload
};

template <class T>
class DevicePair;

/// evaluate(policy, pair, pose, ...) as on the CPU: one pose, cache slot 0 (when use_cache; the
/// device keeps the cache). Per-face results are copied back only when `fields` is given;
/// `stats` (nullable) receives the traversal counters.
template <class T>
ContactReport<T> evaluate(const Policy& policy, DevicePair<T>& pair, const Pose<T>& pose,
                          detail::non_deduced_t<ContactFields<T>>* fields = nullptr,
                          bool use_cache = true,
                          QueryStats* stats = nullptr);
/// Many poses of one pair in one launch; pose i uses cache slot i when use_cache (independent
/// trajectories).
template <class T>
std::vector<ContactReport<T>> evaluate_batch(const Policy& policy, DevicePair<T>& pair,
                                             const std::vector<Pose<T>>& poses,
                                             bool use_cache = false);
/// Several pairs (e.g. tibiofemoral and patellofemoral), pair i at pose i, in one launch; each
/// pair uses its cache slot 0 when use_cache. With `stiffness`, also each job's 6x6 contact
/// stiffness (StiffnessAccumulator's terms on the device from the faces of the same evaluation,
/// reduced in double in a fixed order; each pair at most once per call).
template <class T>
std::vector<ContactReport<T>> evaluate_pairs(
    const Policy& policy, const std::vector<DevicePair<T>*>& pairs,
    const std::vector<Pose<T>>& poses, bool use_cache = true,
    std::vector<ContactStiffness<double>>* stiffness = nullptr);

template <class T>
class DevicePair {
 public:
  /// Uploads `pair` (validated first) on the policy's stream. With TreeBuild::host_binary_aabb
  /// the tree is built on the host with build<Aabb<T>> and copied; by default it is built on the
  /// device.
  template <class TreeKind>
  DevicePair(const Policy& policy, const ContactPair<T, TreeKind>& pair,
             TreeBuild how = TreeBuild::device_lbvh) {
    validate(pair);
    Tree<Aabb<T>> host;
    if (how == TreeBuild::host_binary_aabb) host = build<Aabb<T>>(seq, pair.target, BuildConfig{});
    init(policy, detail::host_pair_data(pair, how == TreeBuild::host_binary_aabb ? &host : nullptr));
  }
  ~DevicePair();
  DevicePair(DevicePair&&) noexcept;
  DevicePair& operator=(DevicePair&&) noexcept;

  /// Forgets every cached face (all slots); returns when done.
  void clear_cache();

  [[nodiscard]] const DeviceTreeInfo& tree_info() const;
  [[nodiscard]] std::size_t casting_faces() const;


 private:
  using Impl = detail::DevicePairImpl<T>;  // device buffers, defined in cuda/src/device_pair.cu
  struct ImplDeleter {
    void operator()(Impl* p) const;  // defined where Impl is complete
  };
  void init(const Policy& policy, const detail::HostPairData<T>& data);
  std::unique_ptr<Impl, ImplDeleter> impl_;
  friend ContactReport<T> evaluate<T>(const Policy&, DevicePair<T>&, const Pose<T>&,
                                      detail::non_deduced_t<ContactFields<T>>*, bool, QueryStats*);
  friend std::vector<ContactReport<T>> evaluate_batch<T>(const Policy&, DevicePair<T>&,
                                                         const std::vector<Pose<T>>&, bool);
  friend std::vector<ContactReport<T>> evaluate_pairs<T>(const Policy&,
                                                         const std::vector<DevicePair<T>*>&,
                                                         const std::vector<Pose<T>>&, bool,
                                                         std::vector<ContactStiffness<double>>*);
};

}  // namespace raycontact::cuda
