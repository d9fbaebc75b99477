#pragma once
/// Lengths of an OpenSim model's GeometryPaths (ligaments, muscles) at a set of body poses: the
/// path points placed in ground, straight segments between them, and each of the path's active
/// wrap objects, in PathWrapSet order, applied to the first straight segment it wraps (the
/// shortest way round its cylinder or ellipsoid, raycontact/wrapping/wrap.hpp); the rule the knee
/// solver's paths follow (raycontact/knee/paths.hpp).
#include <vector>

#include <raycontact/wrapping/wrap.hpp>

#include "model.hpp"

namespace raycontact::opensim {

/// A path placed at body poses `x` (body_poses): its points in ground, with each wrap's two
/// tangent points inserted, and per node the arc length to the next node over a wrap surface
/// (0: a straight segment).
struct PlacedPath {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<double> arc;
  std::vector<int> body;  // per node, the body it is fixed in (a tangent point: the wrap's body)
  [[nodiscard]] double length() const {
    double l = 0;
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
      l += arc[i] > 0 ? arc[i] : (nodes[i + 1] - nodes[i]).norm();
    return l;
  }
};

inline PlacedPath place_path(const Model& m, const std::vector<Pose<double>>& x,
                             const GeometryPath& path) {
  PlacedPath pp;
  std::vector<Eigen::Vector3d>& nodes = pp.nodes;
  for (const PathPoint& p : path.points) {
    const Frame& f = m.frames[std::size_t(p.frame)];
    nodes.push_back(x[std::size_t(f.body)] * f.pose * p.location);
    pp.body.push_back(f.body);
  }
  std::vector<double>& arc = pp.arc;  // arc[i] > 0: nodes i, i + 1 joined over a surface
  arc.assign(nodes.size(), 0.0);
  for (int wi : path.wraps) {
    const WrapObject& w = m.wraps[std::size_t(wi)];
    if (!w.active) continue;
    const Pose<double> to_ground = x[std::size_t(w.body)] * w.pose;
    const Pose<double> to_surface = to_ground.inverse();
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
      if (arc[k] > 0) continue;
      const WrapPath r = wrap(w, to_surface * nodes[k], to_surface * nodes[k + 1]);
      if (!r.wrapped) continue;
      nodes.insert(nodes.begin() + long(k) + 1, {to_ground * r.t1, to_ground * r.t2});
      arc.insert(arc.begin() + long(k) + 1, {std::max(r.arc, 1e-300), 0.0});
      pp.body.insert(pp.body.begin() + long(k) + 1, {w.body, w.body});
      break;
    }
  }
  return pp;
}

/// The path's length (m) at body poses `x` (body_poses).
inline double path_length(const Model& m, const std::vector<Pose<double>>& x,
                          const GeometryPath& path) {
  return place_path(m, x, path).length();
}

}  // namespace raycontact::opensim
