// raycontact._core: Mesh (numpy vertices and faces, readers, per-face views).
#include "bindings.hpp"

namespace raycontact_python {

void bind_mesh(py::module_& m) {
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
}

}  // namespace raycontact_python
