// raycontact._core: joint mechanics of an OpenSim model along a motion, COMAK's inputs and COMAK
// itself on a JAM settings file (module opensim, pugixml).
#include "bindings.hpp"

#include <limits>

#ifdef RAYCONTACT_PYTHON_OPENSIM
#include <raycontact/opensim/comak.hpp>
#endif

namespace raycontact_python {

void bind_opensim(py::module_& m) {
#ifdef RAYCONTACT_PYTHON_OPENSIM
  m.def(
      "_joint_mechanics",
      [](const std::string& model_path, const std::string& motion_path,
         const std::vector<std::string>& contacts, std::size_t first, std::size_t last,
         std::size_t step, bool target_side, const std::string& thickness_rule, bool ligaments,
         bool muscles) {
        const raycontact::opensim::Model model = raycontact::opensim::read_model(model_path);
        const raycontact::opensim::Table motion = raycontact::opensim::read_table(motion_path);
        raycontact::opensim::JointMechanicsOptions o;
        o.contacts = contacts;
        o.first = first, o.last = last, o.step = step, o.target_side = target_side;
        o.thickness_rule = thickness_rule_named(thickness_rule, "thickness_rule");
        o.ligaments = ligaments;
        o.muscles = muscles;
        raycontact::opensim::JointMechanics jm;
        {
          py::gil_scoped_release release;
          jm = raycontact::opensim::joint_mechanics(model, motion, o);
        }
        const std::vector<std::string> labels = raycontact::opensim::column_labels(
            jm, raycontact::opensim::JamLabels::v2021, false);  // no -1 placeholder columns
        py::array_t<double> table({py::ssize_t(jm.time.size()), py::ssize_t(labels.size())});
        auto t = table.mutable_unchecked<2>();
        for (std::size_t k = 0; k < jm.time.size(); ++k) {
          const std::vector<double> row = raycontact::opensim::table_row(
              jm, k, raycontact::opensim::JamLabels::v2021, false);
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
      py::arg("step"), py::arg("target_side"), py::arg("thickness_rule"), py::arg("ligaments"),
      py::arg("muscles"));
  // A COMAK settings file's trial as COMAK prepares it, and the model's inverse dynamics along it.
  m.def(
      "_comak_inputs",
      [](const std::string& settings, const std::vector<std::string>& id_coordinates) {
        namespace os = raycontact::opensim;
        const os::ComakSettings cs = os::read_comak_settings(settings);
        os::ComakInputs in;
        std::vector<int> columns;
        py::array_t<double> tau;
        {
          py::gil_scoped_release release;
          in = os::read_comak_inputs(cs);
        }
        for (const std::string& c : id_coordinates) {
          const int k = in.model.coordinate(c);
          if (k < 0) throw raycontact::Error(in.model.path + ": no coordinate " + c);
          columns.push_back(k);
        }
        const std::size_t nf = in.motion.time.size(), nc = in.model.coordinates.size();
        auto matrix = [&](const std::vector<std::vector<double>>& v) {
          py::array_t<double> a({py::ssize_t(nf), py::ssize_t(nc)});
          auto w = a.mutable_unchecked<2>();
          for (std::size_t f = 0; f < nf; ++f)
            for (std::size_t c = 0; c < nc; ++c) w(py::ssize_t(f), py::ssize_t(c)) = v[f][c];
          return a;
        };
        py::dict out;
        if (!columns.empty()) {
          if (!in.loads) throw raycontact::Error(cs.path + ": no external_loads_file for the inverse dynamics");
          std::vector<std::vector<double>> t(nf);
          {
            py::gil_scoped_release release;
            for (std::size_t f = 0; f < nf; ++f) {
              const auto poses = os::body_poses(in.model, in.motion.q[f]);
              t[f] = os::inverse_dynamics(in.model, in.motion.q[f], in.motion.u[f], in.motion.udot[f],
                                          os::external_loads_at(*in.loads, in.motion.time[f], poses), columns);
            }
          }
          py::array_t<double> a({py::ssize_t(nf), py::ssize_t(columns.size())});
          auto w = a.mutable_unchecked<2>();
          for (std::size_t f = 0; f < nf; ++f)
            for (std::size_t c = 0; c < columns.size(); ++c) w(py::ssize_t(f), py::ssize_t(c)) = t[f][c];
          out["inverse_dynamics"] = a;
        }
        std::vector<std::string> names;
        for (const auto& c : in.model.coordinates) names.push_back(c.name);
        out["time"] = in.motion.time;
        out["coordinates"] = names;
        out["q"] = matrix(in.motion.q);
        out["u"] = matrix(in.motion.u);
        out["udot"] = matrix(in.motion.udot);
        out["missing"] = in.motion.missing;
        out["model_file"] = cs.model_file;
        return out;
      },
      py::arg("settings"), py::arg("id_coordinates"));
  // COMAK on a JAM settings file (raycontact/opensim/comak.hpp): the solved cycle as arrays.
  m.def(
      "_comak",
      [](const std::string& settings, int frames, const std::string& knee) {
        namespace os = raycontact::opensim;
        namespace comak = raycontact::opensim::comak;
        const os::ComakSettings cs = os::read_comak_settings(settings);
        const std::vector<std::string> knees = comak::comak_knees(cs);
        if (knees.size() > 1 && knee.empty())
          throw raycontact::Error(settings + ": both knees are primary coordinates: pass knee='r' or knee='l' "
                                             "(the legs' problems are independent; raycontact-gait comak solves both)");
        if (!knee.empty() && std::find(knees.begin(), knees.end(), knee) == knees.end())
          throw raycontact::Error(settings + ": knee '" + knee + "' is not solved by this file (knee_flex_" + knee +
                                  " is not a primary coordinate)");
        comak::Problem p = knees.size() > 1 ? comak::make_knee_problem(os::read_model(cs.model_file), cs, knee)
                                            : comak::make_problem(cs);
        if (frames > 0) comak::set_frames(p, frames);
        p.cycle.progress = false;
        raycontact::knee::CycleResult c;
        os::Table motion;
        {
          py::gil_scoped_release release;
          c = comak::solve(p);
          motion = comak::solution_motion(*p.leg, *p.trial, *p.model, c);
        }
        const std::size_t nf = c.frames.size(), nc = motion.columns.size() - 1, nm = p.model->muscles.size();
        py::array_t<double> q({py::ssize_t(nf), py::ssize_t(nc)}), act({py::ssize_t(nf), py::ssize_t(nm)}),
            force({py::ssize_t(nf), py::ssize_t(nm)}), tf({py::ssize_t(nf), py::ssize_t(3)}),
            pf({py::ssize_t(nf), py::ssize_t(3)}), comp({py::ssize_t(nf), py::ssize_t(2)}),
            reserve({py::ssize_t(nf), py::ssize_t(comak::reserve_names(*p.model).size())});
        auto wq = q.mutable_unchecked<2>(), wa = act.mutable_unchecked<2>(), wf = force.mutable_unchecked<2>(),
             wt = tf.mutable_unchecked<2>(), wp = pf.mutable_unchecked<2>(), wc = comp.mutable_unchecked<2>(),
             wr = reserve.mutable_unchecked<2>();
        std::vector<double> time, percent, residual;
        std::vector<int> iterations;
        std::vector<bool> converged;
        for (std::size_t k = 0; k < nf; ++k) {
          const py::ssize_t i = py::ssize_t(k);
          const raycontact::knee::FrameResult& f = c.frames[k];
          time.push_back(motion.rows[k][0]);
          percent.push_back(f.input.percent);
          converged.push_back(f.diag.converged);
          iterations.push_back(f.diag.iterations);
          residual.push_back(f.diag.residual);
          for (std::size_t j = 0; j < nc; ++j) wq(i, py::ssize_t(j)) = motion.rows[k][j + 1];
          for (std::size_t j = 0; j < nm; ++j) {
            wa(i, py::ssize_t(j)) = f.state.activation[j];
            wf(i, py::ssize_t(j)) = f.state.muscle_force[j];
          }
          const auto& t = f.state.tf.total.force;
          const auto& r = f.state.pf.total.force;
          wt(i, 0) = t.x, wt(i, 1) = t.y, wt(i, 2) = t.z;
          wp(i, 0) = r.x, wp(i, 1) = r.y, wp(i, 2) = r.z;
          for (py::ssize_t s = 0; s < 2; ++s) {  // medial, lateral (NaN: a pair without compartments)
            wc(i, s) = std::numeric_limits<double>::quiet_NaN();
            if (f.state.tf.regions.size() < 2) continue;
            const auto& g = f.state.tf.regions[std::size_t(s)].force;
            wc(i, s) = std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z);
          }
          for (py::ssize_t j = 0; j < reserve.shape(1); ++j)
            wr(i, j) = comak::reserve_value(*p.model, f.state, std::size_t(j));
        }
        std::vector<std::string> muscles;
        for (const auto& mu : p.model->muscles) muscles.push_back(mu.name);
        py::dict out;
        out["time"] = time;
        out["percent"] = percent;
        out["coordinates"] = std::vector<std::string>(motion.columns.begin() + 1, motion.columns.end());
        out["q"] = q;
        out["muscles"] = muscles;
        out["activation"] = act;
        out["muscle_force"] = force;
        out["reserves"] = comak::reserve_names(*p.model);
        out["reserve"] = reserve;
        out["tf_force"] = tf;
        out["pf_force"] = pf;
        out["tf_compartment_force"] = comp;
        out["converged"] = converged;
        out["iterations"] = iterations;
        out["residual"] = residual;
        out["unconverged"] = comak::unconverged_frames(c);
        out["body_weight"] = c.body_weight;
        out["results_prefix"] = p.results_prefix;
        out["seconds"] = c.seconds;
        out["warnings"] = warning_list(p.model->warnings);
        return out;
      },
      py::arg("settings"), py::arg("frames"), py::arg("knee"));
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
