// A flat 3 mm + 3 mm cartilage layer pressed 0.5 mm into a 50 mm sphere: the README's example.
#include <cmath>
#include <cstdio>
#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic.hpp>

int main() {
  using namespace raycontact;
  // Casting mesh: a 24 mm square layer, normals +z. Target: the lower cap of a sphere touching it.
  auto layer = make_height_field<double>(-0.012, 0.012, -0.012, 0.012, 96, 96,
                                         [](double, double) { return 0.0; });
  auto sphere = make_sphere_cap<double>(0.05, 0.05, 0.012, 192);
  ContactConfig<double> cfg;  // log law (Eq. 1), lumped layers, window -10..10 mm
  const Layer<double> cartilage{10e6, 0.45, 0.003};  // E [Pa], nu, thickness [m]
  // Per-face data as in the README: two regions split by the plane x = 0 (uniform thickness here).
  PairFaceData<double> faces{
      {}, {}, plane_regions(layer, Vec3<double>{0, 0, 0}, Vec3<double>{1, 0, 0}), 2};
  const auto pair = make_contact_pair(par, layer, sphere, cartilage, cartilage, cfg, faces);

  Pose<double> pose = Pose<double>::Identity();   // casting -> target frame
  pose.translate(Eigen::Vector3d(0, 0, 0.0005));  // raise the layer 0.5 mm into the sphere
  ContactFields<double> fields;                   // per-face depth, pressure, hit face
  ContactCache cache;                             // temporal coherence: reuse across time steps
  const ContactReport<double> r = evaluate(par, pair, pose, fields, &cache);

  std::printf("contact area %.2f mm^2, force %.1f N, max pressure %.2f MPa\n",
              r.total.contact_area * 1e6, -r.total.force.z, r.total.max_pressure * 1e-6);
  const double halves = r.regions.size() == 2 ? r.regions[0].force.z + r.regions[1].force.z : 0;
  return r.total.contacting_faces > 0 && -r.total.force.z > 200 && -r.total.force.z < 300 &&
                 std::abs(halves - r.total.force.z) <= 1e-9 * std::abs(r.total.force.z)
             ? 0
             : 1;
}
