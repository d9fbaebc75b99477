// raycontact's Python module (pybind11): numpy in, numpy out. Double precision, the default wide
// tree. Errors from the library arrive as raycontact.Error with its message; the GIL is released
// while C++ computes. The pure-Python layer (python/raycontact/__init__.py) adds keyword-only
// conveniences and documentation; the type stubs are python/raycontact/_core.pyi. The bindings are
// split by concept (bindings.hpp).
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace raycontact_python;
  m.doc() =
      "raycontact: ray-cast OBB/BVH collision detection and elastic-foundation cartilage contact";
  m.attr("__version__") = RAYCONTACT_VERSION;  // include/raycontact/core/version.hpp
  static py::exception<raycontact::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const raycontact::Error& e) {
      error(e.what());
    }
  });
  bind_mesh(m);
  bind_contact(m);
  bind_tools(m);
  bind_opensim(m);
}
