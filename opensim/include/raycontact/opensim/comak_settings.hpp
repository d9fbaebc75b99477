#pragma once
/// OpenSim JAM's COMAKTool settings file (the XML a JAM user writes for `comak`; opensim-jam
/// fb77705, COMAKTool.h), read as JAM reads it: file paths relative to the settings file's folder,
/// coordinate lists as whitespace-separated paths, each COMAKSecondaryCoordinate with its
/// coordinate, comak_damping and max_change, COMAKCostFunctionParameter weights. What a caller
/// does not support it refuses by name (ComakSettings::unsupported lists what this reader saw
/// but does not model: a non-constant weight function, analyses).
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <pugixml.hpp>

#include <raycontact/core/error.hpp>

#include "model.hpp"

namespace raycontact::opensim {

struct ComakSecondaryCoordinate {
  std::string name;        // the object's name
  std::string coordinate;  // its path, e.g. /jointset/knee_r/knee_rot_r
  double damping = 0;      // comak_damping: N s/m or N m s/rad
  double max_change = 0;   // largest change per COMAK iteration (a solver setting)
};

struct ComakCostParameter {
  std::string actuator;  // path, e.g. /forceset/vaslat_r
  double weight = 1;     // a Constant weight (other functions are refused)
  double desired_activation = 0;
};

struct ComakSettings {
  std::string path;  // the settings file
  std::string model_file, coordinates_file, external_loads_file, results_directory,
      results_prefix = "comak", force_set_file;  // paths resolved against the file's folder
  double start_time = -1, stop_time = -1, time_step = -1;  // -1: the coordinates file's
  double lowpass_filter_frequency = -1;  // Hz; <= 0: none
  std::vector<std::string> prescribed_coordinates, primary_coordinates;
  std::vector<ComakSecondaryCoordinate> secondary;
  bool settle_at_start = true;
  double settle_threshold = 1e-4, contact_energy_weight = 0;
  int max_iterations = 25;
  double udot_tolerance = 1, udot_worse_case_tolerance = 50;
  std::vector<ComakCostParameter> cost;
  std::vector<std::string> unsupported;

  /// The last path element ("/jointset/knee_r/knee_rot_r" -> "knee_rot_r").
  static std::string name_of(const std::string& p) { return detail::last_name(p); }
  /// The secondary coordinate named `coordinate` (last path element), or nullptr.
  [[nodiscard]] const ComakSecondaryCoordinate* find_secondary(const std::string& coordinate) const {
    for (const ComakSecondaryCoordinate& s : secondary)
      if (name_of(s.coordinate) == coordinate) return &s;
    return nullptr;
  }
};

inline ComakSettings read_comak_settings(const std::string& path) {
  ComakSettings s;
  s.path = path;
  pugi::xml_document doc;
  const pugi::xml_node tool = detail::open_document(doc, path, "COMAKTool", "a COMAK settings file");
  const detail::Reader rd{path};
  const detail::ToolElement el{tool, rd, std::filesystem::path(path).parent_path()};
  auto list = [&](const char* child) {
    std::istringstream in(tool.child_value(child));
    std::vector<std::string> v;
    for (std::string w; in >> w;) v.push_back(w);
    return v;
  };
  s.model_file = el.file("model_file");
  s.coordinates_file = el.file("coordinates_file");
  s.external_loads_file = el.file("external_loads_file");
  s.results_directory = el.file("results_directory");
  s.force_set_file = el.file("force_set_file");
  if (const std::string p = el.text("results_prefix"); !p.empty()) s.results_prefix = p;
  const std::string owner = "COMAKTool";
  s.start_time = rd.number(tool, "start_time", -1, owner);
  s.stop_time = rd.number(tool, "stop_time", -1, owner);
  s.time_step = rd.number(tool, "time_step", -1, owner);
  if (!(s.time_step > 0) && s.time_step != -1) rd.fail("time_step must be positive (or -1: the coordinates file's)");
  if (s.start_time >= 0 && s.stop_time >= 0 && !(s.stop_time > s.start_time))
    rd.fail("stop_time must be after start_time");
  s.lowpass_filter_frequency = rd.number(tool, "lowpass_filter_frequency", -1, owner);
  s.prescribed_coordinates = list("prescribed_coordinates");
  s.primary_coordinates = list("primary_coordinates");
  for (const pugi::xml_node& c : tool.child("COMAKSecondaryCoordinateSet").child("objects").children()) {
    if (std::string(c.name()) != "COMAKSecondaryCoordinate")
      rd.fail(std::string("COMAKSecondaryCoordinateSet: unexpected <") + c.name() + ">");
    ComakSecondaryCoordinate sc;
    sc.name = c.attribute("name").value();
    std::istringstream in(c.child_value("coordinate"));
    in >> sc.coordinate;
    if (sc.coordinate.empty()) rd.fail("COMAKSecondaryCoordinate " + sc.name + ": no coordinate");
    sc.damping = rd.number(c, "comak_damping", 0, "COMAKSecondaryCoordinate " + sc.name);
    sc.max_change = rd.number(c, "max_change", 0.05, "COMAKSecondaryCoordinate " + sc.name);
    if (sc.damping < 0) rd.fail("COMAKSecondaryCoordinate " + sc.name + ": negative comak_damping");
    s.secondary.push_back(sc);
  }
  s.settle_at_start = el.flag("settle_secondary_coordinates_at_start", true);
  s.settle_threshold = rd.number(tool, "settle_threshold", 1e-4, owner);
  s.max_iterations = int(rd.number(tool, "max_iterations", 25, owner));
  s.udot_tolerance = rd.number(tool, "udot_tolerance", 1, owner);
  s.udot_worse_case_tolerance = rd.number(tool, "udot_worse_case_tolerance", 50, owner);
  s.contact_energy_weight = rd.number(tool, "contact_energy_weight", 0, owner);
  for (const pugi::xml_node& c : tool.child("COMAKCostFunctionParameterSet").child("objects").children()) {
    ComakCostParameter p;
    const std::string who = std::string(c.name()) + " " + c.attribute("name").value();
    std::istringstream in(c.child_value("actuator"));
    in >> p.actuator;
    if (p.actuator.empty()) rd.fail(who + ": no actuator");
    // The weight is a Function property named "weight": OpenSim writes it as the function's
    // element with name="weight" (JAM's files: <Constant name="weight">), or wrapped in <weight>.
    pugi::xml_node f;
    for (const pugi::xml_node& k : c.children())
      if (std::string(k.attribute("name").value()) == "weight") f = k;
    if (!f && c.child("weight")) f = c.child("weight").first_child();
    if (f) {
      if (std::string(f.name()) == "Constant")
        p.weight = rd.number(f, "value", 1, who + " weight");
      else
        s.unsupported.push_back(who + ": weight function " + f.name() + " (only Constant)");
    }
    if (!(p.weight >= 0)) rd.fail(who + ": negative weight");
    p.desired_activation = rd.number(c, "desired_activation", 0, who);
    s.cost.push_back(p);
  }
  for (const pugi::xml_node& a : tool.child("AnalysisSet").child("objects").children())
    s.unsupported.push_back(std::string("AnalysisSet: ") + a.name());
  return s;
}

}  // namespace raycontact::opensim
