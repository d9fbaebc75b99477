#pragma once
/// OpenSim's ExternalLoads file (the XML an inverse-dynamics or COMAK setup names, OpenSim 4.x):
/// ExternalForce objects, each applied to a body, its force, point and torque columns named by
/// identifier + x/y/z in one data file (the file-level <datafile>, relative to the XML's folder),
/// each expressed in a body (ground by default). `external_loads_at` evaluates them at a time
/// as forces at points and free torques, all in ground, with the bodies' poses at that instant.
#include <filesystem>
#include <string>
#include <vector>

#include <pugixml.hpp>

#include <raycontact/core/error.hpp>
#include <raycontact/geometry/rotation.hpp>

#include "model.hpp"
#include "table.hpp"

namespace raycontact::opensim {

struct ExternalForce {
  std::string name;
  std::string applied_to_body, force_expressed_in_body = "ground", point_expressed_in_body = "ground";
  std::string force_identifier, point_identifier, torque_identifier;  // column prefixes
  int body = -1, force_frame = 0, point_frame = 0;                    // model bodies (0: ground)
  std::size_t force_col = Table::npos, point_col = Table::npos, torque_col = Table::npos;  // x columns
};

struct ExternalLoads {
  std::string path, datafile;
  std::vector<ExternalForce> forces;
  Table data;
};

/// One external force at an instant, in ground: applied at `point` (ground) on `body`.
struct AppliedForce {
  int body = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero(),
                  torque = Eigen::Vector3d::Zero();
};

/// Reads an ExternalLoads XML and its data file, and binds every force to `model`'s bodies and
/// the data's columns; a missing body, column or file is an error naming it.
inline ExternalLoads read_external_loads(const std::string& path, const Model& model) {
  ExternalLoads el;
  el.path = path;
  pugi::xml_document doc;
  const pugi::xml_node root = detail::open_document(doc, path, "ExternalLoads", "an external loads file");
  auto text = [](const pugi::xml_node& n, const char* child) {
    std::string v = n.child_value(child);
    const std::size_t a = v.find_first_not_of(" \t\r\n"), b = v.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
  };
  const std::string file = text(root, "datafile");
  if (file.empty()) throw Error(path + ": no <datafile> (the forces' data file)");
  el.datafile = (std::filesystem::path(path).parent_path() / file).lexically_normal().string();
  el.data = read_table(el.datafile);
  auto body_of = [&](const std::string& name, const std::string& who) {
    if (name.empty() || name == "ground") return 0;
    const int b = model.body(name);
    if (b < 0) throw Error(path + ": " + who + ": the model has no body '" + name + "'");
    return b;
  };
  auto columns = [&](const std::string& id, const std::string& who) {
    if (id.empty()) return Table::npos;
    const std::size_t c = el.data.find(id + "x");
    if (c == Table::npos || el.data.find(id + "y") != c + 1 || el.data.find(id + "z") != c + 2)
      throw Error(path + ": " + who + ": " + el.datafile + " has no adjacent columns " + id + "x, " +
                  id + "y, " + id + "z");
    return c;
  };
  for (const pugi::xml_node& n : root.child("objects").children("ExternalForce")) {
    ExternalForce f;
    f.name = n.attribute("name").value();
    const std::string who = "ExternalForce " + f.name;
    f.applied_to_body = text(n, "applied_to_body");
    if (f.applied_to_body.empty()) throw Error(path + ": " + who + ": no applied_to_body");
    if (const std::string s = text(n, "force_expressed_in_body"); !s.empty()) f.force_expressed_in_body = s;
    if (const std::string s = text(n, "point_expressed_in_body"); !s.empty()) f.point_expressed_in_body = s;
    f.force_identifier = text(n, "force_identifier");
    f.point_identifier = text(n, "point_identifier");
    f.torque_identifier = text(n, "torque_identifier");
    if (f.force_identifier.empty() && f.torque_identifier.empty())
      throw Error(path + ": " + who + ": neither a force nor a torque identifier");
    f.body = body_of(f.applied_to_body, who);
    if (f.body == 0) throw Error(path + ": " + who + ": applied to ground");
    f.force_frame = body_of(f.force_expressed_in_body, who);
    f.point_frame = body_of(f.point_expressed_in_body, who);
    f.force_col = columns(f.force_identifier, who);
    f.point_col = columns(f.point_identifier, who);
    f.torque_col = columns(f.torque_identifier, who);
    el.forces.push_back(std::move(f));
  }
  if (el.forces.empty()) throw Error(path + ": no ExternalForce");
  return el;
}

/// The forces at time t (linear interpolation of the data, clamped to its range), in ground, with
/// `poses` the bodies' poses in ground at that instant (for forces or points expressed in a body;
/// a force without a point acts at its body's origin).
inline std::vector<AppliedForce> external_loads_at(const ExternalLoads& el, double t,
                                                   const std::vector<Pose<double>>& poses) {
  std::vector<AppliedForce> out;
  auto v3 = [&](std::size_t c) {
    return Eigen::Vector3d(el.data.at(c, t), el.data.at(c + 1, t), el.data.at(c + 2, t));
  };
  for (const ExternalForce& f : el.forces) {
    AppliedForce a;
    a.body = f.body;
    const Pose<double>& xf = poses[std::size_t(f.force_frame)];
    if (f.force_col != Table::npos) a.force = xf.linear() * v3(f.force_col);
    if (f.torque_col != Table::npos) a.torque = xf.linear() * v3(f.torque_col);
    a.point = f.point_col != Table::npos ? poses[std::size_t(f.point_frame)] * v3(f.point_col)
                                         : poses[std::size_t(f.body)].translation();
    out.push_back(a);
  }
  return out;
}

}  // namespace raycontact::opensim
