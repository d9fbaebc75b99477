// raycontact._core: Layer, ContactConfig, Cache, reports and the contact pair (single, batched, CUDA).
#include "bindings.hpp"

#include <raycontact/contact/evaluate_batch.hpp>

namespace raycontact_python {

namespace {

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

void bind_contact(py::module_& m) {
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
      .def_property_readonly("faces_facing_away",
                             [](const PyReport& r) { return r.report.faces_facing_away; })
      .def_property_readonly("_warnings", [](const PyReport& r) { return warning_list(r.report.warnings); })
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
      .def_property_readonly("_warnings", [](const PyPair& p) { return warning_list(p.pair.warnings); })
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
  m.def("cuda_available", &cuda_available,
        "True when this module has the CUDA back end and the CUDA runtime finds a device.");
  m.def("cuda_status", &cuda_status, "The device's name, or why there is none.");
  m.def(
      "simd_path", [] { return std::string(simd_path_name(simd_path())); },
      "The SIMD code path of the CPU queries now: 'sse2' (the interleaved single-ray walk), 'avx2' or "
      "'avx512' (packets of 8 rays); chosen from the CPU unless RAYCONTACT_SIMD or set_simd_path "
      "says otherwise. Results are the same on every path.");
  m.def(
      "set_simd_path", [](const std::string& name) { set_simd_path(parse_simd_path(name)); },
      py::arg("name"),
      "Selects the SIMD path for this process: 'sse2', 'avx2', 'avx512' or 'auto'; raises "
      "raycontact.Error for an unknown name or a path this CPU lacks.");
}

}  // namespace raycontact_python
