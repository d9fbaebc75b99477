#pragma once
/// OpenSim JAM's JointMechanicsTool settings file (opensim-jam fb77705, JointMechanicsTool.h and
/// its examples' joint_mechanics_settings.xml), read as JAM reads it: paths relative to the
/// settings file's folder; `contacts`, `ligaments`, `muscles` as `all`, `none` or a list of
/// component paths; and the motion processed as JointMechanicsTool::readStatesFromFile does it:
/// degrees converted (here: kept, joint_mechanics converts), else, with a low-pass frequency, the
/// states padded by half their length and filtered (OpenSim's zero-phase IIR: JAM filters only
/// files in radians); cut to [start_time, stop_time]; resampled linearly at (stop - start) / 100
/// (normalize_to_cycle: 101 frames) or at resample_step_size. What the file asks for that is not
/// modelled is listed in JointMechanicsSettings::unsupported (the tools print each as a counted
/// warning): per-output selections (everything is written), output frames other than ground, bone
/// meshes in the VTP files, per-triangle mesh properties.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <pugixml.hpp>

#include <raycontact/core/error.hpp>

#include "model.hpp"
#include "signal.hpp"
#include "table.hpp"

namespace raycontact::opensim {

/// `all`, `none`, or named components (the last element of each path).
struct ComponentSelection {
  bool all = false;
  std::vector<std::string> names;
  [[nodiscard]] bool none() const { return !all && names.empty(); }
};

struct JointMechanicsSettings {
  std::string path;
  std::string model_file, states_file, results_directory, results_file_basename = "joint_mechanics";
  double start_time = -1, stop_time = -1;  // -1: the states file's first / last time
  double resample_step_size = -1;          // s; -1: the file's own steps
  bool normalize_to_cycle = false;         // 101 frames from start to stop
  double lowpass_filter_frequency = -1;    // Hz; -1: none
  ComponentSelection contacts{true, {}}, ligaments, muscles;
  ComponentSelection attached_geometry_bodies;  // frames whose attached Mesh geometry is written
  std::string output_frame = "ground", output_origin = "ground";  // the VTP files' frame, origin
  bool write_vtp_files = true, write_h5_file = true, force_reporter = false;
  bool h5_states_data = true;  // /States in the .h5 (JamH5Options::model)
  std::vector<std::string> unsupported;
};

namespace detail {
inline ComponentSelection selection(const pugi::xml_node& tool, const char* child, bool fallback_all) {
  std::istringstream in(tool.child_value(child));
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  ComponentSelection s;
  if (words.empty()) {
    s.all = fallback_all;
    return s;
  }
  if (words.size() == 1 && words[0] == "all") return {true, {}};
  if (words.size() == 1 && words[0] == "none") return {};
  for (const std::string& w : words) s.names.push_back(last_name(w));
  return s;
}
}  // namespace detail

/// Reads a JointMechanicsTool settings file. Throws Error naming the file and element on a
/// malformed file, a missing model or states file entry, a non-positive step or frequency, or a
/// stop time before the start time.
inline JointMechanicsSettings read_joint_mechanics_settings(const std::string& path) {
  JointMechanicsSettings s;
  s.path = path;
  pugi::xml_document doc;
  const pugi::xml_node tool =
      detail::open_document(doc, path, "JointMechanicsTool", "a JointMechanicsTool settings file");
  const detail::Reader rd{path};
  const detail::ToolElement el{tool, rd, std::filesystem::path(path).parent_path()};
  const std::string owner = "JointMechanicsTool";
  s.model_file = el.file("model_file");
  s.states_file = el.file("states_file");
  if (s.states_file.empty()) s.states_file = el.file("input_states_file");  // later JAM releases
  s.results_directory = el.file("results_directory");
  if (const std::string b = el.text("results_file_basename"); !b.empty()) s.results_file_basename = b;
  s.start_time = rd.number(tool, "start_time", -1, owner);
  s.stop_time = rd.number(tool, "stop_time", -1, owner);
  s.resample_step_size = rd.number(tool, "resample_step_size", -1, owner);
  s.lowpass_filter_frequency = rd.number(tool, "lowpass_filter_frequency", -1, owner);
  if (s.resample_step_size != -1 && !(s.resample_step_size > 0))
    rd.fail("resample_step_size must be positive (or -1: the states file's steps)");
  if (s.lowpass_filter_frequency != -1 && !(s.lowpass_filter_frequency > 0))
    rd.fail("lowpass_filter_frequency must be positive (or -1: no filter)");
  if (s.start_time != -1 && s.stop_time != -1 && !(s.stop_time > s.start_time))
    rd.fail("stop_time must be after start_time");
  s.normalize_to_cycle = el.flag("normalize_to_cycle", false);
  s.contacts = detail::selection(tool, "contacts", true);
  s.ligaments = detail::selection(tool, "ligaments", false);
  s.muscles = detail::selection(tool, "muscles", false);
  s.write_vtp_files = el.flag("write_vtp_files", true);
  s.write_h5_file = el.flag("write_h5_file", true);
  s.h5_states_data = el.flag("h5_states_data", true);
  for (const pugi::xml_node& a : tool.child("AnalysisSet").child("objects").children()) {
    if (std::string(a.name()) == "ForceReporter")
      s.force_reporter = true;
    else
      s.unsupported.push_back(std::string("AnalysisSet/") + a.name() + " " +
                              a.attribute("name").value() + " (not run)");
  }
  for (const char* outputs : {"contact_outputs", "ligament_outputs", "muscle_outputs"})
    if (const std::string v = el.text(outputs); !v.empty() && v != "all")
      s.unsupported.push_back(std::string(outputs) + " '" + v + "' (every output is written)");
  if (const std::string v = el.text("output_frame"); !v.empty()) s.output_frame = v;
  if (const std::string v = el.text("output_origin"); !v.empty()) s.output_origin = v;
  if (const std::string v = el.text("contact_mesh_properties"); !v.empty() && v != "none")
    s.unsupported.push_back("contact_mesh_properties '" + v + "' (not written)");
  s.attached_geometry_bodies = detail::selection(tool, "attached_geometry_bodies", false);
  if (s.model_file.empty()) rd.fail("no <model_file>");
  if (s.states_file.empty()) rd.fail("no <states_file>");
  return s;
}

/// The states table as JointMechanicsTool processes it (see the header comment); `warnings` gets
/// the filter JAM skips for a file in degrees. Throws Error where the time range leaves no frame.
inline Table process_states(const Table& in, const JointMechanicsSettings& s,
                            std::vector<std::string>* notes = nullptr) {
  if (in.rows.empty()) throw Error(in.path + ": no rows");
  const std::size_t nc = in.columns.size();
  std::vector<double> t;
  for (const auto& r : in.rows) t.push_back(r[0]);
  std::vector<std::vector<double>> col(nc);
  for (std::size_t c = 0; c < nc; ++c)
    for (const auto& r : in.rows) col[c].push_back(r[c]);
  const double start = s.start_time == -1 ? t.front() : s.start_time;
  const double stop = s.stop_time == -1 ? t.back() : s.stop_time;
  if (s.lowpass_filter_frequency != -1) {
    if (in.in_degrees) {
      if (notes)
        notes->push_back(in.path + ": lowpass_filter_frequency " +
                         std::to_string(s.lowpass_filter_frequency) +
                         " Hz not applied: the file is in degrees, and JointMechanicsTool filters "
                         "only files in radians (its readStatesFromFile)");
    } else {
      const std::size_t pad = t.size() / 2;
      const double dt = (t.back() - t.front()) / double(t.size() - 1);
      for (std::size_t c = 1; c < nc; ++c) {
        std::vector<double> y = lowpass_iir(pad_reflected(col[c], pad), dt, s.lowpass_filter_frequency);
        col[c].assign(y.begin() + long(pad), y.begin() + long(pad + t.size()));
      }
    }
  }
  // crop: the rows within [start, stop] (a nanosecond of slack for printed times)
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= start - 1e-9 && t[i] <= stop + 1e-9) keep.push_back(i);
  if (keep.empty())
    throw Error(in.path + ": no row between start_time " + std::to_string(start) +
                " and stop_time " + std::to_string(stop));
  std::vector<double> tc;
  for (std::size_t i : keep) tc.push_back(t[i]);
  std::vector<double> at = tc;
  if (s.normalize_to_cycle) {  // 101 frames, the ends exact
    at.assign(101, 0.0);
    for (int i = 0; i <= 100; ++i) at[std::size_t(i)] = tc.front() + (tc.back() - tc.front()) * i / 100;
    at.back() = tc.back();
  } else if (s.resample_step_size != -1)
    at = resample_times(tc.front(), tc.back(), s.resample_step_size);
  Table out;
  out.columns = in.columns;
  out.in_degrees = in.in_degrees;
  out.in_degrees_given = in.in_degrees_given;
  out.path = in.path;
  out.rows.assign(at.size(), std::vector<double>(nc, 0.0));
  for (std::size_t k = 0; k < at.size(); ++k) out.rows[k][0] = at[k];
  for (std::size_t c = 1; c < nc; ++c) {
    std::vector<double> yc;
    for (std::size_t i : keep) yc.push_back(col[c][i]);
    const std::vector<double> y = interpolate_linear(tc, yc, at);
    for (std::size_t k = 0; k < at.size(); ++k) out.rows[k][c] = y[k];
  }
  return out;
}

}  // namespace raycontact::opensim
