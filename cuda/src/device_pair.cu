// The CUDA back end's thin API: Stream, DevicePair (upload, cache slots, per-call work replayed
// as a CUDA graph), evaluate, evaluate_batch and evaluate_pairs. The tree builder is lbvh.cu, the kernels contact_kernels.cu.
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include <raycontact/contact/pose.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/cuda/device_pair.hpp>

#include "common.cuh"
#include "contact_kernels.cuh"
#include "lbvh.cuh"

namespace raycontact::cuda {

using namespace detail;

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

bool device_available() {
  int n = 0;
  return cudaGetDeviceCount(&n) == cudaSuccess && n > 0;
}

std::string device_name() {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) return std::string("no CUDA device (") + cudaGetErrorString(e) + ")";
  if (n == 0) return "no CUDA device";
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, 0) != cudaSuccess) return "unknown CUDA device";
  return p.name;
}

Stream::Stream() {
  cudaStream_t s = nullptr;
  RC_CUDA(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking));
  stream_ = s;
}
Stream::~Stream() {
  if (stream_) cudaStreamDestroy(static_cast<cudaStream_t>(stream_));
}
void Stream::synchronize() const {
  RC_CUDA(cudaStreamSynchronize(static_cast<cudaStream_t>(stream_)));
}

namespace detail {
template <class T>
struct DevicePairImpl {
  Stream own;                      // the pair's own stream (Policy{} names it)
  cudaStream_t stream = nullptr;   // where it was uploaded: the policy's stream, else own
  /// A call's stream: the policy's, else the pair's own.
  cudaStream_t stream_of(const Policy& p) const {
    return p.stream ? static_cast<cudaStream_t>(p.stream) : static_cast<cudaStream_t>(own.native());
  }
  std::uint32_t n = 0;
  std::int32_t nreg = 1;
  DeviceTreeInfo info;
  Buffer<Vec3<T>> centroid, normal, target_normal;
  Buffer<T> area, casting_h, target_h, f_depth, f_pressure, f_thickness;
  Buffer<std::int32_t> region, cache, f_face;
  std::uint32_t cache_slots = 0;
  DeviceTree<T> tree;
  raycontact::detail::FaceKernelParams<T> k{};
  Vec3<T> moment_point{};
  std::vector<Warning> warnings;  // the pair's input checks (contact/plausibility.hpp)
  // per-call scratch
  Buffer<PairView<T>> view;
  Buffer<Job> jobs;
  Buffer<PoseRows<T>> poses;
  Buffer<Sums> partials, sums;
  Buffer<Counters> counters;
  Buffer<StiffnessSums> stiff_partials, stiff_sums;
  Pinned<StiffnessSums> h_stiff;
  Pinned<PoseRows<T>> h_poses;
  Pinned<Sums> h_sums;
  Pinned<Counters> h_counters;
  cudaGraphExec_t graph = nullptr;
  std::string graph_key;
  ~DevicePairImpl() {
    if (graph) cudaGraphExecDestroy(graph);
  }

  PairView<T> make_view() const {
    PairView<T> v;
    std::memset(static_cast<void*>(&v), 0, sizeof v);  // padding too: the bytes are the graph's key
    v.tree = {tree.nodes.p,    std::uint32_t(tree.nodes.n), tree.tris.p,
              tree.face_ids.p, tree.face_slots.p,           std::uint32_t(tree.face_ids.n)};
    v.centroid = centroid.p;
    v.normal = normal.p;
    v.area = area.p;
    v.region = region.p;
    v.nreg = nreg;
    v.n = n;
    v.blocks = std::max(1u, (n + kThreads * kFacesPerThread - 1) / (kThreads * kFacesPerThread));
    v.k = k;
    v.k.casting_h = casting_h.p;
    v.k.target_h = target_h.p;
    v.moment_point = moment_point;
    v.cache = cache.p;
    v.f_depth = f_depth.p;
    v.f_pressure = f_pressure.p;
    v.f_thickness = f_thickness.p;
    v.f_face = f_face.p;
    v.target_normal = target_normal.p;
    return v;
  }
  void ensure_cache(std::uint32_t slots, cudaStream_t s) {
    if (slots <= cache_slots) return;
    Buffer<std::int32_t> bigger;
    bigger.resize(std::size_t(slots) * n);
    RC_CUDA(cudaMemsetAsync(bigger.p, 0xff, bigger.n * sizeof(std::int32_t), s));  // -1
    if (cache.p)
      RC_CUDA(cudaMemcpyAsync(bigger.p, cache.p,
                              std::size_t(cache_slots) * n * sizeof(std::int32_t),
                              cudaMemcpyDeviceToDevice, s));
    RC_CUDA(cudaStreamSynchronize(s));  // the old buffer is freed below
    std::swap(cache.p, bigger.p);
    std::swap(cache.n, bigger.n);
    cache_slots = slots;
  }
};
}  // namespace detail

template <class T>
void DevicePair<T>::ImplDeleter::operator()(Impl* p) const {
  delete p;
}
template <class T>
DevicePair<T>::~DevicePair() = default;
template <class T>
DevicePair<T>::DevicePair(DevicePair&&) noexcept = default;
template <class T>
DevicePair<T>& DevicePair<T>::operator=(DevicePair&&) noexcept = default;

template <class T>
void DevicePair<T>::init(const Policy& policy, const detail::HostPairData<T>& d) {
  impl_.reset(new Impl());
  Impl& m = *impl_;
  m.stream = m.stream_of(policy);
  const cudaStream_t s = m.stream;
  const TriangleMesh<T>& c = *d.casting;
  if (c.face_count() > 0xffffffffu / 2 || d.target->face_count() > 0x7fffffffu)
    throw Error("cuda: mesh too large");
  m.n = std::uint32_t(c.face_count());
  m.nreg = d.region_count;
  if (m.nreg > kMaxRegions)
    throw Error("cuda: at most " + std::to_string(kMaxRegions) + " regions per pair");
  m.k = d.params;
  m.moment_point = d.moment_point;
  m.warnings = d.warnings;
  m.centroid.upload(c.centroids().data(), c.face_count(), s);
  m.normal.upload(c.normals().data(), c.face_count(), s);
  m.area.upload(c.areas().data(), c.face_count(), s);
  if (!d.casting_thickness->empty())
    m.casting_h.upload(d.casting_thickness->data(), d.casting_thickness->size(), s);
  if (!d.target_thickness->empty())
    m.target_h.upload(d.target_thickness->data(), d.target_thickness->size(), s);
  if (!d.casting_region->empty())
    m.region.upload(d.casting_region->data(), d.casting_region->size(), s);
  m.f_depth.resize(m.n), m.f_pressure.resize(m.n), m.f_thickness.resize(m.n), m.f_face.resize(m.n);

  const TriangleMesh<T>& t = *d.target;
  const std::uint32_t nt = std::uint32_t(t.face_count());
  if (nt == 0 || m.n == 0) throw Error("cuda: empty casting or target mesh");
  m.target_normal.upload(t.normals().data(), nt, s);
  if (d.host_tree) {  // copy the host's binary AABB tree
    const auto t0 = std::chrono::steady_clock::now();
    const Tree<Aabb<T>>& h = *d.host_tree;
    m.tree.nodes.upload(h.nodes.data(), h.nodes.size(), s);
    m.tree.tris.upload(h.triangles.data(), h.triangles.size(), s);
    m.tree.face_ids.upload(h.face_ids.data(), h.face_ids.size(), s);
    m.tree.face_slots.upload(h.face_slots.data(), h.face_slots.size(), s);
    RC_CUDA(cudaStreamSynchronize(s));
    m.info = {h.nodes.size(), h.depth, ms_since(t0)};
    return;
  }
  m.info = build_lbvh(t, s, m.tree);
}

namespace {
/// Runs jobs over one or more pairs on stream `s` (the graph and scratch are `lead`'s) and
/// returns one report per job.
template <class T>
std::vector<ContactReport<T>> run_jobs(cudaStream_t s, detail::DevicePairImpl<T>& lead,
                                       const std::vector<detail::DevicePairImpl<T>*>& pairs,
                                       const std::vector<Job>& jobs,
                                       const std::vector<Pose<T>>& poses, QueryStats* stats,
                                       std::vector<ContactStiffness<double>>* stiffness = nullptr) {
  std::int32_t slots = 1;
  std::uint32_t blocks = 1;
  std::vector<PairView<T>> views;
  for (auto* p : pairs) {
    slots = std::max(slots, p->nreg + 1);
    views.push_back(p->make_view());
    blocks = std::max(blocks, views.back().blocks);
  }
  const std::uint32_t nj = std::uint32_t(jobs.size());
  // The per-call work (pose copy, two kernels, sums copy) is one CUDA graph, captured again only
  // when what it reads changes (pairs' device pointers, jobs, sizes): a replay costs one launch.
  std::string key(reinterpret_cast<const char*>(views.data()), views.size() * sizeof(PairView<T>));
  key.append(reinterpret_cast<const char*>(jobs.data()), jobs.size() * sizeof(Job));
  key += std::to_string(poses.size()) + (stats ? "s" : "-") + (stiffness ? "k" : "-");
  lead.h_poses.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    check_pose(poses[i], "cuda evaluate");
    lead.h_poses.p[i] = pose_rows(poses[i]);
  }
  if (key != lead.graph_key || !lead.graph) {
    if (lead.graph) cudaGraphExecDestroy(lead.graph), lead.graph = nullptr;
    lead.graph_key.clear();
    lead.view.upload(views.data(), views.size(), s);
    lead.jobs.upload(jobs.data(), jobs.size(), s);
    lead.poses.resize(poses.size());
    lead.partials.resize(std::size_t(nj) * blocks * slots);
    lead.sums.resize(std::size_t(nj) * slots);
    lead.h_sums.reserve(std::size_t(nj) * slots);
    lead.counters.resize(1);
    lead.h_counters.reserve(1);
    if (stiffness) {
      lead.stiff_partials.resize(std::size_t(nj) * blocks);
      lead.stiff_sums.resize(nj);
      lead.h_stiff.reserve(nj);
    }
    RC_CUDA(cudaStreamSynchronize(s));  // the uploads above read pageable memory
    cudaGraph_t graph = nullptr;
    RC_CUDA(cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal));
    RC_CUDA(cudaMemcpyAsync(lead.poses.p, lead.h_poses.p, poses.size() * sizeof(PoseRows<T>),
                            cudaMemcpyHostToDevice, s));
    if (stats) RC_CUDA(cudaMemsetAsync(lead.counters.p, 0, sizeof(Counters), s));
    launch_contact<T>(lead.view.p, lead.jobs.p, nj, blocks, lead.poses.p, lead.partials.p, slots,
                      stats ? lead.counters.p : nullptr, lead.sums.p, s);
    RC_CUDA(cudaMemcpyAsync(lead.h_sums.p, lead.sums.p, std::size_t(nj) * slots * sizeof(Sums),
                            cudaMemcpyDeviceToHost, s));
    if (stiffness) {
      launch_stiffness<T>(lead.view.p, lead.jobs.p, nj, blocks, lead.poses.p,
                          lead.stiff_partials.p, lead.stiff_sums.p, s);
      RC_CUDA(cudaMemcpyAsync(lead.h_stiff.p, lead.stiff_sums.p, nj * sizeof(StiffnessSums),
                              cudaMemcpyDeviceToHost, s));
    }
    if (stats)
      RC_CUDA(cudaMemcpyAsync(lead.h_counters.p, lead.counters.p, sizeof(Counters),
                              cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaStreamEndCapture(s, &graph));
    RC_LAUNCH("contact_kernel / reduce_kernel capture");
    const cudaError_t e = cudaGraphInstantiate(&lead.graph, graph, 0);
    cudaGraphDestroy(graph);
    check(e, "cudaGraphInstantiate");
    lead.graph_key = key;
  }
  RC_CUDA(cudaGraphLaunch(lead.graph, s));
  RC_CUDA(cudaStreamSynchronize(s));
  if (stats) {
    const Counters& hc = *lead.h_counters.p;
    stats->boxes_tested += hc.boxes_tested, stats->boxes_hit += hc.boxes_hit,
        stats->triangles_tested += hc.triangles_tested;
    stats->triangles_exact +=
        hc.triangles_tested;  // binary tree: every tested triangle is an exact test
  }
  if (stiffness) {
    stiffness->assign(nj, ContactStiffness<double>{});
    for (std::uint32_t j = 0; j < nj; ++j) {
      const StiffnessSums& k = lead.h_stiff.p[j];
      ContactStiffness<double>& o = (*stiffness)[j];
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) o.matrix(r, c) = k(r, c);
      o.faces = std::size_t(k.faces);
      o.grazing_faces = std::size_t(k.grazing);
    }
  }
  std::vector<ContactReport<T>> out(nj);
  for (std::uint32_t j = 0; j < nj; ++j) {
    const auto* p = pairs[jobs[j].pair];
    const Sums& tot = lead.h_sums.p[std::size_t(j) * slots + p->nreg];
    ContactReport<T>& r = out[j];
    r.total = tot.template summary<T>();
    tot.report_counters(r);
    for (std::int32_t g = 0; g < p->nreg; ++g)
      r.regions.push_back(lead.h_sums.p[std::size_t(j) * slots + g].template summary<T>());
    finish_report_warnings(p->warnings, r);  // faces_facing_away stays 0 on the GPU
  }
  return out;
}
}  // namespace

template <class T>
ContactReport<T> evaluate(const Policy& policy, DevicePair<T>& pair, const Pose<T>& pose,
                          detail::non_deduced_t<ContactFields<T>>* fields, bool use_cache,
                          QueryStats* stats) {
  detail::DevicePairImpl<T>& m = *pair.impl_;
  const cudaStream_t s = m.stream_of(policy);
  if (use_cache) m.ensure_cache(1, s);
  const std::vector<Job> jobs{{0u, 0u, use_cache ? 0u : ~0u, fields ? 1u : 0u}};
  auto r = run_jobs<T>(s, m, {&m}, jobs, {pose}, stats);
  if (fields) {
    fields->depth.resize(m.n), fields->pressure.resize(m.n), fields->thickness.resize(m.n),
        fields->target_face.resize(m.n);
    RC_CUDA(cudaMemcpyAsync(fields->depth.data(), m.f_depth.p, m.n * sizeof(T),
                            cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaMemcpyAsync(fields->pressure.data(), m.f_pressure.p, m.n * sizeof(T),
                            cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaMemcpyAsync(fields->thickness.data(), m.f_thickness.p, m.n * sizeof(T),
                            cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaMemcpyAsync(fields->target_face.data(), m.f_face.p, m.n * sizeof(std::int32_t),
                            cudaMemcpyDeviceToHost, s));
    RC_CUDA(cudaStreamSynchronize(s));
  }
  return r[0];
}

template <class T>
std::vector<ContactReport<T>> evaluate_batch(const Policy& policy, DevicePair<T>& pair,
                                             const std::vector<Pose<T>>& poses, bool use_cache) {
  detail::DevicePairImpl<T>& m = *pair.impl_;
  if (poses.empty()) return {};
  const cudaStream_t s = m.stream_of(policy);
  if (use_cache) m.ensure_cache(std::uint32_t(poses.size()), s);
  std::vector<Job> jobs;
  for (std::uint32_t i = 0; i < poses.size(); ++i) jobs.push_back({0u, i, use_cache ? i : ~0u, 0u});
  return run_jobs<T>(s, m, {&m}, jobs, poses, nullptr);
}

template <class T>
void DevicePair<T>::clear_cache() {
  Impl& m = *impl_;
  if (!m.cache.p) return;
  RC_CUDA(cudaMemsetAsync(m.cache.p, 0xff, m.cache.n * sizeof(std::int32_t), m.stream));
  RC_CUDA(cudaStreamSynchronize(m.stream));  // later calls may run on another stream
}

template <class T>
const DeviceTreeInfo& DevicePair<T>::tree_info() const {
  return impl_->info;
}
template <class T>
std::size_t DevicePair<T>::casting_faces() const {
  return impl_->n;
}

template <class T>
std::vector<ContactReport<T>> evaluate_pairs(const Policy& policy,
                                             const std::vector<DevicePair<T>*>& pairs,
                                             const std::vector<Pose<T>>& poses, bool use_cache,
                                             std::vector<ContactStiffness<double>>* stiffness) {
  if (pairs.size() != poses.size()) throw Error("cuda evaluate_pairs: one pose per pair");
  if (pairs.empty()) return {};
  const cudaStream_t s = pairs[0]->impl_->stream_of(policy);
  std::vector<detail::DevicePairImpl<T>*> impls;
  std::vector<Job> jobs;
  for (std::uint32_t i = 0; i < pairs.size(); ++i) {
    impls.push_back(pairs[i]->impl_.get());
    for (std::uint32_t k = 0; k < i && stiffness; ++k)
      if (pairs[k] == pairs[i])
        throw Error("cuda evaluate_pairs: with the stiffness, each pair at most once per call");
    if (use_cache) impls.back()->ensure_cache(1, s);
    jobs.push_back({i, i, use_cache ? 0u : ~0u, stiffness ? 1u : 0u});
  }
  return run_jobs<T>(s, *impls[0], impls, jobs, poses, nullptr, stiffness);
}

template class DevicePair<float>;
template class DevicePair<double>;
#define RAYCONTACT_CUDA_INSTANTIATE(T)                                                         \
  template ContactReport<T> evaluate(const Policy&, DevicePair<T>&, const Pose<T>&,             \
                                     non_deduced_t<ContactFields<T>>*, bool, QueryStats*);      \
  template std::vector<ContactReport<T>> evaluate_batch(const Policy&, DevicePair<T>&,          \
                                                        const std::vector<Pose<T>>&, bool);     \
  template std::vector<ContactReport<T>> evaluate_pairs(                                        \
      const Policy&, const std::vector<DevicePair<T>*>&, const std::vector<Pose<T>>&, bool,     \
      std::vector<ContactStiffness<double>>*);
RAYCONTACT_CUDA_INSTANTIATE(float)
RAYCONTACT_CUDA_INSTANTIATE(double)
#undef RAYCONTACT_CUDA_INSTANTIATE

}  // namespace raycontact::cuda
