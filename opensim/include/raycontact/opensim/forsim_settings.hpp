#pragma once
/// OpenSim JAM's ForsimTool settings file (opensim-jam fb77705, src/ForsimTool.cpp), read as
/// ForsimTool reads it: the model, the results folder and basename, the time range (-1: the
/// prescribed coordinates file's), the integrator's accuracy and step limits, the report step,
/// the constant muscle control and the two ignore flags, the unconstrained coordinates (paths),
/// the prescribed coordinates file (a column per coordinate, by name or path; rotational
/// coordinates in degrees whatever the header says, as ForsimTool converts them), the actuator
/// input and external loads files. Paths are relative to the settings file's folder.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <raycontact/opensim/model.hpp>

namespace raycontact::opensim {

struct ForsimSettings {
  std::string path;  // the settings file
  std::string model_file, results_directory, results_file_basename = "forsim";
  double start_time = -1, stop_time = -1;  // -1: the prescribed coordinates file's range
  double minimum_time_step = -1, maximum_time_step = 0.01, report_time_step = 0.01;
  double integrator_accuracy = 1e-6;
  int internal_step_limit = -1;
  double constant_muscle_control = -1;  // -1: none given
  bool ignore_activation_dynamics = false, ignore_tendon_compliance = false;
  bool equilibrate_muscles = true;
  std::vector<std::string> unconstrained_coordinates;  // component paths
  std::string prescribed_coordinates_file, actuator_input_file, external_loads_file;
  std::vector<std::string> unsupported;  // analyses other than a ForceReporter, ...
};

/// Reads a ForsimTool settings file; a missing file, malformed XML or another kind of document,
/// a bad number or flag, or non-positive steps or accuracy is an Error naming the file.
inline ForsimSettings read_forsim_settings(const std::string& path) {
  ForsimSettings s;
  s.path = path;
  pugi::xml_document doc;
  const pugi::xml_node tool = detail::open_document(doc, path, "ForsimTool", "a ForsimTool settings file");
  const detail::Reader rd{path};
  const detail::ToolElement el{tool, rd, std::filesystem::path(path).parent_path()};
  const std::string owner = "ForsimTool";
  s.model_file = el.file("model_file");
  s.results_directory = el.file("results_directory");
  if (const std::string b = el.text("results_file_basename"); !b.empty()) s.results_file_basename = b;
  s.start_time = rd.number(tool, "start_time", -1, owner);
  s.stop_time = rd.number(tool, "stop_time", -1, owner);
  s.minimum_time_step = rd.number(tool, "minimum_time_step", -1, owner);
  s.maximum_time_step = rd.number(tool, "maximum_time_step", 0.01, owner);
  s.report_time_step = rd.number(tool, "report_time_step", 0.01, owner);
  s.integrator_accuracy = rd.number(tool, "integrator_accuracy", 1e-6, owner);
  s.internal_step_limit = int(rd.number(tool, "internal_step_limit", -1, owner));
  s.constant_muscle_control = rd.number(tool, "constant_muscle_control", -1, owner);
  s.ignore_activation_dynamics = el.flag("ignore_activation_dynamics", false);
  s.ignore_tendon_compliance = el.flag("ignore_tendon_compliance", false);
  s.equilibrate_muscles = el.flag("equilibrate_muscles", true);
  if (!(s.report_time_step > 0) || !(s.maximum_time_step > 0) || !(s.integrator_accuracy > 0))
    rd.fail("report_time_step, maximum_time_step and integrator_accuracy must be positive");
  if (s.start_time >= 0 && s.stop_time >= 0 && !(s.stop_time > s.start_time))
    rd.fail("stop_time must be after start_time");
  {
    std::istringstream in(tool.child_value("unconstrained_coordinates"));
    for (std::string w; in >> w;) s.unconstrained_coordinates.push_back(w);
  }
  s.prescribed_coordinates_file = el.file("prescribed_coordinates_file");
  s.actuator_input_file = el.file("actuator_input_file");
  s.external_loads_file = el.file("external_loads_file");
  for (const pugi::xml_node& a : tool.child("AnalysisSet").child("objects").children())
    if (std::string(a.name()) != "ForceReporter") s.unsupported.push_back(std::string("AnalysisSet: ") + a.name());
  if (s.model_file.empty()) rd.fail("no <model_file>");
  return s;
}

}  // namespace raycontact::opensim
