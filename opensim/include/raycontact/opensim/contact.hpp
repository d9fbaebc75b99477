#pragma once
/// The contact of an OpenSim model: one Smith2018ArticularContactForce with its two
/// Smith2018ContactMesh entries, read into what raycontact evaluates. Meshes stay in their mesh
/// frames (the file's coordinates, scale_factors applied), which is where OpenSim JAM reports a
/// mesh's contact statistics; `casting_pose` / `target_pose` place them in their model frames.
#include <algorithm>
#include <string>
#include <vector>

#include <raycontact/contact/contact_pair.hpp>
#include <raycontact/contact/thickness.hpp>
#include <raycontact/mesh/read_mesh.hpp>
#include "model.hpp"

namespace raycontact::opensim {

/// One Smith2018ArticularContactForce, ready to evaluate.
struct ContactDefinition {
  std::string force, casting_mesh, target_mesh;  // component names
  int casting_frame = 0, target_frame = 0;       // indices into Model::frames
  Pose<double> casting_pose = Pose<double>::Identity();          // mesh frame in its model frame
  Pose<double> target_pose = Pose<double>::Identity();
  TriangleMesh<double> casting, target;  // in their mesh frames
  Layer<double> casting_layer, target_layer;
  /// Per-face thickness (m): the layer's uniform value, or from rays to mesh_back_file when
  /// use_variable_thickness is set, by `thickness_rule` (ThicknessRule in contact/thickness.hpp).
  std::vector<double> casting_thickness, target_thickness;
  ContactConfig<double> config;    // law, lumped or not, proximity window (m)
  std::vector<std::string> notes;  // counted fallbacks (faces without a bone hit, clamped)
};

/// A mesh file named in the model (a contact mesh's mesh_file or mesh_back_file, an attached
/// geometry's), found beside the model or in its Geometry/ folder, read (STL, OBJ or VTP) and
/// scaled by the component's scale_factors: in its mesh frame. A mirroring scale (an odd number
/// of negative factors, as left-leg models mirror right-leg meshes) also reverses every face's
/// winding, so the mirror image of an outward-oriented surface stays outward-oriented.
inline TriangleMesh<double> read_model_mesh(const Model& m, const std::string& file,
                                            const Eigen::Vector3d& scale) {
  TriangleMesh<double> mesh = read_mesh<double>(m.resolve_file(file));
  if (scale == Eigen::Vector3d(1, 1, 1)) return mesh;
  std::vector<raycontact::Vec3<double>> v = mesh.vertices();
  for (auto& p : v) p = {p.x * scale.x(), p.y * scale.y(), p.z * scale.z()};
  TriangleMesh<double> scaled(std::move(v), mesh.faces());
  if (scale.prod() < 0) scaled.flip_orientation();
  return scaled;
}
inline TriangleMesh<double> read_contact_mesh(const Model& m, const ContactMesh& cm,
                                              const std::string& file) {
  return read_model_mesh(m, file, cm.scale);
}

namespace detail {
inline std::vector<double> contact_thickness(const Model& m, const ContactMesh& cm,
                                             const TriangleMesh<double>& mesh, ThicknessRule rule,
                                             std::vector<std::string>& notes) {
  if (!cm.use_variable_thickness) return std::vector<double>(mesh.face_count(), cm.thickness);
  if (cm.mesh_back_file.empty())
    throw Error(m.path + ": contact mesh " + cm.name +
                " uses variable thickness without a mesh_back_file");
  ThicknessConfig<double> cfg;
  cfg.min_thickness = cm.min_thickness;
  cfg.max_thickness = cm.max_thickness;
  cfg.max_distance = std::max(0.05, 2 * cm.max_thickness);
  cfg.fallback = cm.thickness;
  cfg.rule = rule;
  const ThicknessResult<double> t = bone_ray_thickness(
      seq, mesh, read_contact_mesh(m, cm, cm.mesh_back_file), cm.mesh_back_file, cfg);
  if (rule == ThicknessRule::jam) {
    if (t.missed)
      notes.push_back(cm.name + ": " + std::to_string(t.missed) +
                      " faces found no back mesh and use min_thickness (JAM's rule)");
    if (t.beyond_max)
      notes.push_back(cm.name + ": " + std::to_string(t.beyond_max) +
                      " faces' back mesh is deeper than max_thickness: min_thickness (JAM's rule)");
    if (t.clamped)
      notes.push_back(cm.name + ": " + std::to_string(t.clamped) +
                      " faces' thickness raised to min_thickness");
    return t.thickness;
  }
  if (t.missed)
    notes.push_back(cm.name + ": " + std::to_string(t.missed) +
                    " faces found no back mesh within " + std::to_string(cfg.max_distance) +
                    " m and use the uniform thickness (clamp rule)");
  if (t.clamped)
    notes.push_back(cm.name + ": " + std::to_string(t.clamped) +
                    " faces' thickness clamped to [min_thickness, max_thickness] (clamp rule)");
  return t.thickness;
}
}  // namespace detail

/// The definition of contact force `force` of the model (meshes read and scaled, thickness from
/// the back mesh where the model asks for it). Throws Error naming the model when the force does
/// not exist, a mesh file is missing or unreadable, or a property is impossible (validate).
inline ContactDefinition contact_definition(const Model& m, const std::string& force,
                                            ThicknessRule rule = ThicknessRule::jam) {
  const int fi = m.contact_force(force);
  if (fi < 0) {
    std::string have;
    for (const ContactForce& c : m.contact_forces) have += (have.empty() ? "" : ", ") + c.name;
    throw Error(m.path + ": no Smith2018ArticularContactForce '" + force + "' (the model has " +
                (have.empty() ? std::string("none") : have) + ")");
  }
  const ContactForce& cf = m.contact_forces[std::size_t(fi)];
  const ContactMesh& cc = m.contact_meshes[std::size_t(cf.casting)];
  const ContactMesh& tc = m.contact_meshes[std::size_t(cf.target)];
  ContactDefinition d;
  d.force = cf.name;
  d.casting_mesh = cc.name;
  d.target_mesh = tc.name;
  d.casting_frame = cc.frame;
  d.target_frame = tc.frame;
  d.casting_pose = cc.pose;
  d.target_pose = tc.pose;
  d.casting = read_contact_mesh(m, cc, cc.mesh_file);
  d.target = read_contact_mesh(m, tc, tc.mesh_file);
  d.casting_layer = {cc.elastic_modulus, cc.poissons_ratio, cc.thickness};
  d.target_layer = {tc.elastic_modulus, tc.poissons_ratio, tc.thickness};
  d.casting_thickness = detail::contact_thickness(m, cc, d.casting, rule, d.notes);
  d.target_thickness = detail::contact_thickness(m, tc, d.target, rule, d.notes);
  d.config.law = cf.linear ? PressureLaw::linear : PressureLaw::logarithmic;
  d.config.layers = cf.lumped ? LayerModel::lumped : LayerModel::two_layer;
  d.config.min_proximity = cf.min_proximity;
  d.config.max_proximity = cf.max_proximity;
  return d;
}

/// The contact pair of a definition in its mesh frames (casting mesh against the target), or with
/// the roles swapped (target faces cast rays into the casting mesh: the target side's pressures,
/// as OpenSim JAM's flip_meshes computes them). One region.
inline ContactPair<double> pair_of(const ContactDefinition& d, bool swapped = false) {
  if (swapped)
    return make_contact_pair(seq, d.target, d.casting, d.target_layer, d.casting_layer, d.config,
                             PairFaceData<double>{d.target_thickness, d.casting_thickness, {}, 1});
  return make_contact_pair(seq, d.casting, d.target, d.casting_layer, d.target_layer, d.config,
                           PairFaceData<double>{d.casting_thickness, d.target_thickness, {}, 1});
}

}  // namespace raycontact::opensim
