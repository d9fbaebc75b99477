// Compiles the device-safe leaf kernels (ray-OBB, ray-AABB, ray-triangle, nearest-hit traversal,
// depth, pressure laws, the per-face kernel) as device code, for float and double.
#include <raycontact/contact/depth.hpp>
#include <raycontact/contact/layer.hpp>
#include <raycontact/contact/pressure_law.hpp>
#include <raycontact/geometry.hpp>
#include <raycontact/query/nearest_hit.hpp>
#include <raycontact/query/nearest_hit_wide.hpp>

namespace raycontact::cuda_check {

template <class T>
__global__ void leaf_kernels(const TreeView<Obb<T>> obb, const TreeView<Aabb<T>> aabb,
                             const WideTreeView<T> wide, const Ray<T>* rays, T* out, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const RayHit<T> a = nearest_hit(obb, rays[i], T(-0.01), T(0.01));
  const RayHit<T> b = nearest_hit(aabb, rays[i], T(-0.01), T(0.01));
  const RayHit<T> c = nearest_hit(wide, rays[i], T(-0.01), T(0.01));
  const T k = aggregate_modulus(T(10e6), T(0.45));
  const PressureResult<T> p =
      single_layer_pressure(PressureLaw::logarithmic, -a.t, T(0.006), k, T(0.95));
  const PressureResult<T> q =
      two_layer_pressure(PressureLaw::logarithmic, -b.t, T(0.003), k, T(0.003), k, T(0.95));
  out[i] = p.pressure + q.pressure + c.t +
           penetration_depth(rays[i].origin, rays[i].origin, rays[i].dir, rays[i].dir);
}

template __global__ void leaf_kernels<float>(TreeView<Obb<float>>, TreeView<Aabb<float>>,
                                             WideTreeView<float>, const Ray<float>*, float*, int);
template __global__ void leaf_kernels<double>(TreeView<Obb<double>>, TreeView<Aabb<double>>,
                                              WideTreeView<double>, const Ray<double>*, double*,
                                              int);

}  // namespace raycontact::cuda_check
