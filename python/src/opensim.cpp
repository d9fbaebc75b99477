// raycontact._core: joint mechanics of an OpenSim model along a motion (module opensim, pugixml).
#include "bindings.hpp"

namespace raycontact_python {

void bind_opensim(py::module_& m) {
#ifdef RAYCONTACT_PYTHON_OPENSIM
  m.def(
      "_joint_mechanics",
      [](const std::string& model_path, const std::string& motion_path,
         const std::vector<std::string>& contacts, std::size_t first, std::size_t last,
         std::size_t step, bool target_side, const std::string& thickness_rule) {
        const raycontact::opensim::Model model = raycontact::opensim::read_model(model_path);
        const raycontact::opensim::Table motion = raycontact::opensim::read_table(motion_path);
        raycontact::opensim::JointMechanicsOptions o;
        o.contacts = contacts;
        o.first = first, o.last = last, o.step = step, o.target_side = target_side;
        o.thickness_rule = thickness_rule_named(thickness_rule, "thickness_rule");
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
        std::vector<std::string> messages, codes;
        for (const Warning& w : jm.warnings) messages.push_back(w.message), codes.push_back(w.code);
        out["warnings"] = messages;
        out["warning_codes"] = codes;
        out["seconds"] = jm.seconds;
        return out;
      },
      py::arg("model"), py::arg("motion"), py::arg("contacts"), py::arg("first"), py::arg("last"),
      py::arg("step"), py::arg("target_side"), py::arg("thickness_rule"));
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
}

}  // namespace raycontact_python
