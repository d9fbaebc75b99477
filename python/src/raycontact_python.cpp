// raycontact's Python module (pybind11): numpy in, numpy out. Double precision, the default wide
// tree. Errors from the library arrive as raycontact.Error with its message; the GIL is released
// while C++ computes. The pure-Python layer (python/raycontact/__init__.py) adds keyword-only
// conveniences and documentation; the type stubs are python/raycontact/_core.pyi.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <raycontact/raycontact.hpp>
#include <raycontact/synthetic.hpp>
#ifdef RAYCONTACT_PYTHON_OPENSIM
#include <raycontact/opensim.hpp>
#endif
#ifdef RAYCONTACT_PYTHON_CUDA
#include <raycontact/cuda/device_pair.hpp>
#endif

namespace py = pybind11;
using namespace raycontact;

namespace {

using Mesh = TriangleMesh<double>;
using Pair = ContactPair<double>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// 16 row-major numbers as a pose: finite, bottom row 0 0 0 1 (evaluate checks the rotation).
Pose<double> pose_from_rows(const double* m, const std::string& who) {
  Pose<double> p;
  p.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m);
  if (!p.matrix().allFinite()) throw Error(who + ": the pose has NaN or Inf entries");
  if (!((p.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().sum() <= 1e-9))
    throw Error(who + ": the bottom row must be 0 0 0 1");
  return p;
}

/// A (4,4) numpy array as a pose.
Pose<double> to_pose(const py::handle& obj) {
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw Error("pose: expected a (4, 4) array (row-major casting-to-target transform)");
  return pose_from_rows(a.data(), "pose");
}

/// An (N,4,4) numpy array as N poses.
std::vector<Pose<double>> poses_from(const py::handle& obj) {
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw Error("poses: expected an (N, 4, 4) array");
  std::vector<Pose<double>> out;
  out.reserve(std::size_t(a.shape(0)));
  for (py::ssize_t n = 0; n < a.shape(0); ++n)
    out.push_back(pose_from_rows(a.data() + 16 * n, "poses[" + std::to_string(n) + "]"));
  return out;
}

Vec3<double> vec3_from(const py::handle& obj, const char* what) {
  const Array a = Array::ensure(obj);
  if (!a || a.size() != 3) throw Error(std::string(what) + ": expected 3 numbers");
  const double* d = a.data();
  return {d[0], d[1], d[2]};
}

py::array_t<double> vec(const Vec3<double>& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  m(0) = v.x, m(1) = v.y, m(2) = v.z;
  return a;
}

/// A view of `n` rows of `cols` numbers at `data`, kept alive by `owner` (no copy).
template <class X>
py::array view(const X* data, std::size_t n, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape{py::ssize_t(n)}, strides{py::ssize_t(cols * sizeof(X))};
  if (cols > 1) shape.push_back(py::ssize_t(cols)), strides.push_back(py::ssize_t(sizeof(X)));
  py::array a(py::dtype::of<X>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// From (n, 3) vertices and (m, 3) integer faces, through TriangleMesh::from_eigen (index checks).
Mesh mesh_from_numpy(const py::handle& vertices, const py::handle& faces) {
  using RowsD = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using RowsI = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Array v = Array::ensure(vertices);
  const IndexArray f = IndexArray::ensure(faces);
  if (!v || v.ndim() != 2 || v.shape(1) != 3) throw Error("vertices: expected an (n, 3) array");
  if (!f || f.ndim() != 2 || f.shape(1) != 3)
    throw Error("faces: expected an (m, 3) integer array");
  return Mesh::from_eigen(Eigen::Map<const RowsD>(v.data(), v.shape(0), 3),
                          Eigen::Map<const RowsI>(f.data(), f.shape(0), 3));
}

std::vector<double> per_face(const py::handle& obj, std::size_t n, const char* what) {
  if (obj.is_none()) return {};
  const Array a = Array::ensure(obj);
  if (!a || a.ndim() != 1 || std::size_t(a.shape(0)) != n)
    throw Error(std::string(what) + ": expected one value per face (" + std::to_string(n) + ")");
  return std::vector<double>(a.data(), a.data() + n);
}

/// One evaluation: the report and, optionally, its per-face fields.
struct PyReport {
  ContactReport<double> report;
  ContactFields<double> fields;
  bool has_fields = false;
};

struct PyPair {
  Pair pair;
  ThicknessResult<double> casting_th, target_th;
#ifdef RAYCONTACT_PYTHON_CUDA
  std::unique_ptr<cuda::DevicePair<double>> device;
#endif
};

bool cuda_available() {
#ifdef RAYCONTACT_PYTHON_CUDA
  return cuda::device_available();
#else
  return false;
#endif
}

std::string cuda_status() {
#ifdef RAYCONTACT_PYTHON_CUDA
  return cuda::device_name();
#else
  return "this raycontact module was built without the CUDA back end";
#endif
}

/// Many poses in one GPU launch (summaries only, no cache): the CUDA back end's evaluate_batch.
std::vector<PyReport> evaluate_poses_gpu(PyPair& p, const std::vector<Pose<double>>& poses) {
  if (!cuda_available()) throw Error("device='cuda': " + cuda_status());
  std::vector<PyReport> out(poses.size());
#ifdef RAYCONTACT_PYTHON_CUDA
  if (!p.device) {
    p.device = std::make_unique<cuda::DevicePair<double>>(cuda::device, p.pair);
  }
  const std::vector<ContactReport<double>> r = cuda::evaluate_batch(cuda::device, *p.device, poses, false);
  for (std::size_t i = 0; i < r.size(); ++i) out[i].report = r[i];
#else
  (void)p;
#endif
  return out;
}

struct PyCache {
  ContactCache cache;
};

py::dict summary_dict(const ContactSummary<double>& s) {
  py::dict d;
  d["contacting_faces"] = s.contacting_faces;
  d["contact_area"] = s.contact_area;
  d["force"] = vec(s.force);
  d["moment"] = vec(s.moment);
  d["center_of_pressure"] = s.contacting_faces ? py::object(vec(s.center_of_pressure)) : py::none();
  d["mean_pressure_area_weighted"] = s.mean_pressure_area_weighted;
  d["mean_pressure_per_face"] = s.mean_pressure_per_face;
  d["max_pressure"] = s.max_pressure;
  d["max_depth"] = s.max_depth;
  d["faces_beyond_thickness"] = s.faces_beyond_thickness;
  d["faces_extrapolated"] = s.faces_extrapolated;
  return d;
}

ParallelPolicy threads_policy(int threads) {
  if (threads < 0) throw Error("threads must be >= 0 (0: all cores)");
  return ParallelPolicy(unsigned(threads));
}

PyReport evaluate_one(const PyPair& p, const Pose<double>& pose, ContactCache* cache, int threads,
                      bool fields) {
  PyReport r;  // one thread: the policy runs on the calling thread, as seq
  r.report = evaluate(threads_policy(threads), p.pair, pose, r.fields, cache);
  r.has_fields = fields;
  if (!fields) r.fields = {};
  return r;
}

/// Poses spread over `threads` host threads (the library's evaluate_batch: each pose evaluated
/// sequentially, in its own fields); results are identical to a loop of single evaluations.
std::vector<PyReport> evaluate_poses(const PyPair& p, const std::vector<Pose<double>>& poses,
                                     int threads, bool fields) {
  std::vector<ContactFields<double>> per_pose;
  const std::vector<ContactReport<double>> r =
      evaluate_batch(threads_policy(threads), p.pair, poses, fields ? &per_pose : nullptr);
  std::vector<PyReport> out(poses.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    out[i].report = r[i];
    out[i].has_fields = fields;
    if (fields) out[i].fields = std::move(per_pose[i]);
  }
  return out;
}

double median_seconds(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "raycontact: ray-cast OBB/BVH collision detection and elastic-foundation cartilage contact";
  m.attr("__version__") = RAYCONTACT_VERSION;  // include/raycontact/core/version.hpp
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<Mesh>(m, "Mesh", "An indexed triangle mesh in metres (double precision).")
      .def(py::init(&mesh_from_numpy), py::arg("vertices"), py::arg("faces"),
           "From an (n, 3) float array of vertices (m) and an (m, 3) integer array of faces.")
      .def_static(
          "read",
          [](const std::string& path, double scale) {
            py::gil_scoped_release nogil;
            return read_mesh<double>(path, ReadOptions{scale});
          },
          py::arg("path"), py::arg("scale") = 1.0,
          "Reads STL (binary or ASCII), OBJ or VTP; scale=1e-3 for files in millimetres.")
      .def_property_readonly("vertices",
                             [](py::object self) {
                               const Mesh& me = self.cast<const Mesh&>();
                               return view(&me.vertices().data()->x, me.vertex_count(), 3, self);
                             })
      .def_property_readonly(
          "faces",
          [](const Mesh& me) {
            py::array_t<std::int64_t> f({py::ssize_t(me.face_count()), py::ssize_t(3)});
            auto w = f.mutable_unchecked<2>();
            for (std::size_t i = 0; i < me.face_count(); ++i)
              for (int k = 0; k < 3; ++k) w(py::ssize_t(i), k) = me.faces()[i][std::size_t(k)];
            return f;
          })
      .def_property_readonly("centroids",
                             [](py::object self) {
                               const Mesh& me = self.cast<const Mesh&>();
                               return view(&me.centroids().data()->x, me.face_count(), 3, self);
                             })
      .def_property_readonly("normals",
                             [](py::object self) {
                               const Mesh& me = self.cast<const Mesh&>();
                               return view(&me.normals().data()->x, me.face_count(), 3, self);
                             })
      .def_property_readonly("areas",
                             [](py::object self) {
                               const Mesh& me = self.cast<const Mesh&>();
                               return view(me.areas().data(), me.face_count(), 1, self);
                             })
      .def_property_readonly("face_count", &Mesh::face_count)
      .def_property_readonly("vertex_count", &Mesh::vertex_count)
      .def("__repr__", [](const Mesh& me) {
        return "<raycontact.Mesh " + std::to_string(me.vertex_count()) + " vertices, " +
               std::to_string(me.face_count()) + " faces>";
      });

  py::class_<Layer<double>>(m, "Layer",
                            "A cartilage layer: E (Pa), Poisson's ratio, thickness (m).")
      .def(py::init([](double E, double nu, double h) {
             Layer<double> l{E, nu, h};
             validate(l, "layer");
             return l;
           }),
           // The library's defaults (Layer's members), not copies of them.
           py::arg("youngs_modulus") = Layer<double>{}.youngs_modulus,
           py::arg("poissons_ratio") = Layer<double>{}.poissons_ratio,
           py::arg("thickness") = Layer<double>{}.thickness)
      .def_readonly("youngs_modulus", &Layer<double>::youngs_modulus)
      .def_readonly("poissons_ratio", &Layer<double>::poissons_ratio)
      .def_readonly("thickness", &Layer<double>::thickness);

  py::class_<ContactConfig<double>>(m, "ContactConfig", "Settings of a contact evaluation.")
      .def(py::init([](const std::string& law, const std::string& layers, double min_proximity,
                       double max_proximity, double log_limit, bool facing_only,
                       py::object moment_point) {
             ContactConfig<double> c;
             c.law = pressure_law_named(law);
             c.layers = layer_model_named(layers);
             c.min_proximity = min_proximity;
             c.max_proximity = max_proximity;
             c.log_limit = log_limit;
             c.facing_only = facing_only;
             c.moment_point = vec3_from(moment_point, "moment_point");
             return c;
           }),
           // The library's defaults and spellings (ContactConfig, law_names.hpp).
           py::kw_only(), py::arg("law") = std::string(name_of(ContactConfig<double>{}.law)),
           py::arg("layers") = std::string(name_of(ContactConfig<double>{}.layers)),
           py::arg("min_proximity") = ContactConfig<double>{}.min_proximity,
           py::arg("max_proximity") = ContactConfig<double>{}.max_proximity,
           py::arg("log_limit") = ContactConfig<double>{}.log_limit,
           py::arg("facing_only") = ContactConfig<double>{}.facing_only,
           py::arg("moment_point") = vec(ContactConfig<double>{}.moment_point))
      .def_property_readonly("law",
                             [](const ContactConfig<double>& c) {
                               return name_of(c.law);
                             })
      .def_property_readonly("layers",
                             [](const ContactConfig<double>& c) {
                               return name_of(c.layers);
                             })
      .def_readonly("min_proximity", &ContactConfig<double>::min_proximity)
      .def_readonly("max_proximity", &ContactConfig<double>::max_proximity)
      .def_readonly("log_limit", &ContactConfig<double>::log_limit)
      .def_readonly("facing_only", &ContactConfig<double>::facing_only)
      .def_property_readonly("moment_point",
                             [](const ContactConfig<double>& c) { return vec(c.moment_point); });

  py::class_<PyCache>(m, "Cache",
                      "Temporal-coherence cache of one trajectory: changes speed, never results.")
      .def(py::init<>())
      .def("clear", [](PyCache& c) { c.cache.clear(); });

  py::class_<PyReport>(m, "_Report")
      .def_property_readonly("_total",
                             [](const PyReport& r) { return summary_dict(r.report.total); })
      .def_property_readonly("_regions",
                             [](const PyReport& r) {
                               py::list l;
                               for (const auto& s : r.report.regions) l.append(summary_dict(s));
                               return l;
                             })
      .def_property_readonly("faces_with_hit",
                             [](const PyReport& r) { return r.report.faces_with_hit; })
      .def_property_readonly("degenerate_faces_skipped",
                             [](const PyReport& r) { return r.report.degenerate_faces_skipped; })
      .def_property_readonly("cache_seeds", [](const PyReport& r) { return r.report.cache_seeds; })
      .def_property_readonly("has_fields", [](const PyReport& r) { return r.has_fields; })
      .def_property_readonly("depth",
                             [](py::object self) {
                               const PyReport& r = self.cast<const PyReport&>();
                               return view(r.fields.depth.data(), r.fields.depth.size(), 1, self);
                             })
      .def_property_readonly("pressure",
                             [](py::object self) {
                               const PyReport& r = self.cast<const PyReport&>();
                               return view(r.fields.pressure.data(), r.fields.pressure.size(), 1,
                                           self);
                             })
      .def_property_readonly("thickness",
                             [](py::object self) {
                               const PyReport& r = self.cast<const PyReport&>();
                               return view(r.fields.thickness.data(), r.fields.thickness.size(), 1,
                                           self);
                             })
      .def_property_readonly("target_face", [](py::object self) {
        const PyReport& r = self.cast<const PyReport&>();
        return view(r.fields.target_face.data(), r.fields.target_face.size(), 1, self);
      });

  py::class_<PyPair>(m, "_ContactPair")
      .def(py::init([](const Mesh& casting, const Mesh& target, const Layer<double>& cl,
                       const Layer<double>& tl, const ContactConfig<double>& cfg,
                       std::optional<Mesh> casting_bone, std::optional<Mesh> target_bone,
                       py::object casting_thickness, py::object target_thickness,
                       py::object regions, int region_count, int threads) {
             PairFaceData<double> fd;
             fd.casting_thickness =
                 per_face(casting_thickness, casting.face_count(), "casting_thickness");
             fd.target_thickness =
                 per_face(target_thickness, target.face_count(), "target_thickness");
             if (!regions.is_none()) {
               const IndexArray a = IndexArray::ensure(regions);
               if (!a || a.ndim() != 1 || std::size_t(a.shape(0)) != casting.face_count())
                 throw Error("regions: expected one label per casting face (" +
                             std::to_string(casting.face_count()) + ")");
               for (py::ssize_t i = 0; i < a.shape(0); ++i)
                 fd.casting_region.push_back(std::int32_t(a.data()[i]));
               fd.region_count = region_count > 0 ? region_count
                                                  : 1 + *std::max_element(fd.casting_region.begin(),
                                                                          fd.casting_region.end());
             }
             auto p = std::make_unique<PyPair>();
             {
               py::gil_scoped_release nogil;
               const ParallelPolicy pol = threads_policy(threads);
               require_valid(casting, "casting mesh");
               require_valid(target, "target mesh");
               if (casting_bone) {
                 if (!fd.casting_thickness.empty())
                   throw Error("give casting_bone or casting_thickness, not both");
                 p->casting_th = bone_ray_thickness(pol, casting, *casting_bone, "casting bone");
                 fd.casting_thickness = p->casting_th.thickness;
               }
               if (target_bone) {
                 if (!fd.target_thickness.empty())
                   throw Error("give target_bone or target_thickness, not both");
                 p->target_th = bone_ray_thickness(pol, target, *target_bone, "target bone");
                 fd.target_thickness = p->target_th.thickness;
               }
               p->pair = make_contact_pair(pol, casting, target, cl, tl, cfg, std::move(fd));
             }
             return p;
           }),
           py::arg("casting"), py::arg("target"), py::arg("casting_layer"), py::arg("target_layer"),
           py::arg("config"), py::arg("casting_bone"), py::arg("target_bone"),
           py::arg("casting_thickness"), py::arg("target_thickness"), py::arg("regions"),
           py::arg("region_count"), py::arg("threads"))
      .def(
          "_evaluate",
          [](const PyPair& p, py::object pose, PyCache* cache, int threads, bool fields) {
            const Pose<double> ps = to_pose(pose);
            py::gil_scoped_release nogil;
            return evaluate_one(p, ps, cache ? &cache->cache : nullptr, threads, fields);
          },
          py::arg("pose"), py::arg("cache"), py::arg("threads"), py::arg("fields"))
      .def(
          "_evaluate_many",
          [](PyPair& p, py::object poses, int threads, bool fields, const std::string& device) {
            const std::vector<Pose<double>> ps = poses_from(poses);
            if (device != "cpu" && device != "cuda")
              throw Error("device must be 'cpu' or 'cuda', not '" + device + "'");
            if (device == "cuda" && fields)
              throw Error("device='cuda' returns summaries only (fields=False)");
            py::gil_scoped_release nogil;
            return device == "cuda" ? evaluate_poses_gpu(p, ps)
                                    : evaluate_poses(p, ps, threads, fields);
          },
          py::arg("poses"), py::arg("threads"), py::arg("fields"), py::arg("device"))
      .def(
          "_stiffness",
          [](const PyPair& p, py::object pose) {
            const Pose<double> ps = to_pose(pose);
            ContactStiffness<double> k;
            {
              py::gil_scoped_release nogil;
              ContactFields<double> f;
              (void)evaluate(seq, p.pair, ps, f);
              k = contact_stiffness(p.pair, ps, f);
            }
            py::array_t<double> out({6, 6});
            auto w = out.mutable_unchecked<2>();
            for (int i = 0; i < 6; ++i)
              for (int j = 0; j < 6; ++j) w(i, j) = k.matrix(i, j);
            return out;
          },
          py::arg("pose"))
      .def_property_readonly("casting", [](const PyPair& p) { return p.pair.casting; })
      .def_property_readonly("target", [](const PyPair& p) { return p.pair.target; })
      .def_property_readonly("region_count", [](const PyPair& p) { return p.pair.region_count; })
      .def_property_readonly("casting_thickness",
                             [](py::object self) {
                               const PyPair& p = self.cast<const PyPair&>();
                               return view(p.pair.casting_thickness.data(),
                                           p.pair.casting_thickness.size(), 1, self);
                             })
      .def_property_readonly("target_thickness",
                             [](py::object self) {
                               const PyPair& p = self.cast<const PyPair&>();
                               return view(p.pair.target_thickness.data(),
                                           p.pair.target_thickness.size(), 1, self);
                             })
      .def_property_readonly(
          "thickness_rays",
          [](const PyPair& p) {
            py::dict d;
            d["casting_missed"] = p.casting_th.missed, d["casting_clamped"] = p.casting_th.clamped;
            d["target_missed"] = p.target_th.missed, d["target_clamped"] = p.target_th.clamped;
            return d;
          })
      // Timings for the overhead benchmark (python/bench_overhead.py): the same work timed in C++.
      .def("_cpp_evaluate_seconds",
           [](const PyPair& p, py::object pose, int repeats) {
             const Pose<double> ps = to_pose(pose);
             py::gil_scoped_release nogil;
             std::vector<double> t;
             ContactFields<double> f;
             for (int i = 0; i < std::max(1, repeats); ++i) {
               const auto t0 = std::chrono::steady_clock::now();
               (void)evaluate(seq, p.pair, ps, f);
               t.push_back(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
             }
             return median_seconds(t);
           })
      .def("_cpp_par_loop_seconds", [](const PyPair& p, py::object poses, int threads) {
        const std::vector<Pose<double>> ps = poses_from(poses);
        py::gil_scoped_release nogil;
        const ParallelPolicy pol = threads_policy(threads);
        ContactFields<double> f;
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& x : ps) (void)evaluate(pol, p.pair, x, f);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });

  m.def(
      "_write_vtp",
      [](const std::string& path, const Mesh& mesh, py::object pose, py::dict arrays) {
        Mesh placed = mesh;
        if (!pose.is_none()) {
          const Pose<double> p = to_pose(pose);
          check_pose(p, "write_vtp");
          placed.transform(p.linear(), p.translation());
        }
        std::vector<VtpCellArray> cells;
        for (auto item : arrays) {
          const Array a = Array::ensure(item.second);
          if (!a)
            throw Error("write_vtp: array '" + py::str(item.first).cast<std::string>() +
                        "' is not numeric");
          const int comps = a.ndim() == 2 ? int(a.shape(1)) : 1;
          cells.push_back({py::str(item.first).cast<std::string>(),
                           std::vector<double>(a.data(), a.data() + a.size()), comps});
        }
        py::gil_scoped_release nogil;
        write_vtp(path, placed, cells);
      },
      py::arg("path"), py::arg("mesh"), py::arg("pose"), py::arg("cell_arrays"));

  m.def(
      "_synthetic_knee",
      [](double density) {
        SyntheticKnee<double> k;
        {
          py::gil_scoped_release nogil;
          k = make_synthetic_knee<double>(density);
        }
        auto arr = [](const auto& v) { return py::array(py::cast(v)); };
        py::dict d;
        d["femur_cartilage"] = k.femur_cartilage, d["femur_bone"] = k.femur_bone;
        d["tibia_cartilage"] = k.tibia_cartilage, d["tibia_bone"] = k.tibia_bone;
        d["patella_cartilage"] = k.patella_cartilage, d["patella_bone"] = k.patella_bone;
        d["femur_thickness"] = arr(k.femur_thickness),
        d["tibia_thickness"] = arr(k.tibia_thickness);
        d["patella_thickness"] = arr(k.patella_thickness);
        d["tibia_region"] = arr(k.tibia_region), d["femur_region"] = arr(k.femur_region);
        d["patella_origin"] = vec(k.patella_origin);
        return d;
      },
      py::arg("density"));

  m.def(
      "_diagnose",
      [](const Mesh& mesh) {
        const MeshDiagnostics d = diagnose(mesh);
        py::dict o;
        o["vertices"] = d.vertices, o["faces"] = d.faces, o["area"] = d.area;
        o["density_per_mm2"] = d.density_per_mm2;
        o["edge_min"] = d.edge_min, o["edge_mean"] = d.edge_mean, o["edge_max"] = d.edge_max;
        o["edge_cv"] = d.edge_cv, o["q_min"] = d.q_min, o["q_p05"] = d.q_p05,
        o["q_median"] = d.q_median;
        o["min_angle_deg"] = d.min_angle_deg, o["bbox_diagonal"] = d.bbox_diagonal;
        o["degenerate_faces"] = d.degenerate_faces,
        o["non_finite_vertices"] = d.non_finite_vertices;
        o["unused_vertices"] = d.unused_vertices, o["boundary_edges"] = d.boundary_edges;
        o["non_manifold_edges"] = d.non_manifold_edges,
        o["inconsistent_edges"] = d.inconsistent_edges;
        o["duplicate_faces"] = d.duplicate_faces, o["warnings"] = d.warnings;
        return o;
      },
      py::arg("mesh"));

#ifdef RAYCONTACT_PYTHON_OPENSIM
  m.def(
      "_joint_mechanics",
      [](const std::string& model_path, const std::string& motion_path,
         const std::vector<std::string>& contacts, std::size_t first, std::size_t last,
         std::size_t step, bool target_side) {
        const raycontact::opensim::Model model = raycontact::opensim::read_model(model_path);
        const raycontact::opensim::Table motion = raycontact::opensim::read_table(motion_path);
        raycontact::opensim::JointMechanicsOptions o;
        o.contacts = contacts;
        o.first = first, o.last = last, o.step = step, o.target_side = target_side;
        raycontact::opensim::JointMechanics jm;
        {
          py::gil_scoped_release release;
          jm = raycontact::opensim::joint_mechanics(model, motion, o);
        }
        const std::vector<std::string> labels = raycontact::opensim::column_labels(jm);
        py::array_t<double> table({py::ssize_t(jm.time.size()), py::ssize_t(labels.size())});
        auto t = table.mutable_unchecked<2>();
        for (std::size_t k = 0; k < jm.time.size(); ++k) {
          const std::vector<double> row = raycontact::opensim::table_row(jm, k);
          for (std::size_t c = 0; c < row.size(); ++c) t(py::ssize_t(k), py::ssize_t(c)) = row[c];
        }
        py::dict out;
        out["columns"] = labels;
        out["table"] = table;
        out["rows"] = jm.row;
        out["warnings"] = jm.warnings;
        out["seconds"] = jm.seconds;
        return out;
      },
      py::arg("model"), py::arg("motion"), py::arg("contacts"), py::arg("first"), py::arg("last"),
      py::arg("step"), py::arg("target_side"));
#endif
  m.def(
      "opensim_available",
      [] {
#ifdef RAYCONTACT_PYTHON_OPENSIM
        return true;
#else
        return false;
#endif
      },
      "True when this module was built with the OpenSim component (pugixml): joint_mechanics.");
  m.def("cuda_available", &cuda_available,
        "True when this module has the CUDA back end and the CUDA runtime finds a device.");
  m.def("cuda_status", &cuda_status, "The device's name, or why there is none.");
}
