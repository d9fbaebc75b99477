#pragma once
// The LBVH builder of the CUDA back end (Karras 2012): Morton codes, radix-tree topology,
// bottom-up AABB refit, then the pre-order layout of Tree<Aabb<T>>, all on the device.
#include <cstdint>

#include <raycontact/cuda/device_pair.hpp>
#include <raycontact/mesh/triangle_mesh.hpp>
#include <raycontact/tree/tree.hpp>

#include "common.cuh"

namespace raycontact::cuda::detail {

/// A binary AABB tree in device memory, laid out exactly like Tree<Aabb<T>>.
template <class T>
struct DeviceTree {
  Buffer<Node<Aabb<T>>> nodes;
  Buffer<TriangleEdges<T>> tris;
  Buffer<std::uint32_t> face_ids, face_slots;
};

/// Builds the LBVH of `target` on stream `s` into `out` and waits for it; throws Error when the
/// tree would be deeper than the traversal supports.
template <class T>
DeviceTreeInfo build_lbvh(const TriangleMesh<T>& target, cudaStream_t s, DeviceTree<T>& out);

}  // namespace raycontact::cuda::detail
