// The installed CUDA component from an out-of-tree project: the README's example on the GPU when a
// device is present (CPU and GPU must agree), a clear message and success when there is none.
#include <cmath>
#include <cstdio>
#include <raycontact/cuda/device_pair.hpp>
#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic.hpp>

int main() {
  using namespace raycontact;
  auto layer = make_height_field<double>(-0.012, 0.012, -0.012, 0.012, 96, 96,
                                         [](double, double) { return 0.0; });
  auto sphere = make_sphere_cap<double>(0.05, 0.05, 0.012, 192);
  const Layer<double> cartilage{10e6, 0.45, 0.003};
  const auto pair =
      make_contact_pair(seq, layer, sphere, cartilage, cartilage, ContactConfig<double>{});
  Pose<double> pose = Pose<double>::Identity();
  pose.translate(Eigen::Vector3d(0, 0, 0.0005));
  ContactFields<double> fields;
  const double cpu = evaluate(pair, pose, fields).total.force.z;
  if (!cuda::device_available()) {
    std::printf("consumer_cuda: linked raycontact::cuda; %s, so only the CPU ran (force %.1f N)\n",
                cuda::device_name().c_str(), -cpu);
    return 0;
  }
  cuda::DevicePair<double> dev(cuda::device, pair);  // uploaded once, on its own stream
  const double g = evaluate(cuda::device, dev, pose).total.force.z;
  std::printf("consumer_cuda on %s: force GPU %.6f N, CPU %.6f N\n", cuda::device_name().c_str(),
              -g, -cpu);
  return std::abs(g - cpu) <= 1e-9 * std::abs(cpu) ? 0 : 1;
}
