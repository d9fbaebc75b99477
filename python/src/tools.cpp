// raycontact._core: VTP output, the synthetic knee, mesh diagnostics.
#include "bindings.hpp"

namespace raycontact_python {

void bind_tools(py::module_& m) {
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
}

}  // namespace raycontact_python
