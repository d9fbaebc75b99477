#pragma once
/// Lines of action at one frame: each ligament's and muscle's points and wrap surfaces placed on
/// the solved bodies by the frame's posture (place), then the path at a set of body poses:
/// straight segments, and over each wrap surface the shortest way round (raycontact/opensim/
/// wrap.hpp), recomputed at every evaluation (shape).
#include <array>
#include <vector>

#include <raycontact/knee/model.hpp>

namespace raycontact::knee {

struct PlacedWrap {
  Body body;
  Pose pose;  // surface frame in the body
  const raycontact::WrapObject* surface;
};

struct PlacedPath {
  std::vector<PathPoint> points;
  std::vector<PlacedWrap> wraps;
  bool crosses_knee =
      false;  // points on more than one solved body (else no knee generalized force)
};

inline PlacedPath place(const Model& m, const Posture& posture, const LinePath& path) {
  PlacedPath out;
  for (const SegmentPoint& p : path.points) {
    const auto s = std::size_t(p.segment);
    out.points.push_back({m.segments[s].body, posture.segment[s] * p.local});
  }
  for (int w : path.wraps) {
    const WrapSurface& ws = m.wraps[std::size_t(w)];
    const auto s = std::size_t(ws.segment);
    out.wraps.push_back({m.segments[s].body, posture.segment[s] * ws.surface.pose, &ws.surface});
  }
  for (const PathPoint& p : out.points)
    if (p.body != out.points.front().body) out.crosses_knee = true;
  return out;
}

/// A path at one set of body poses: nodes (the points and the wraps' tangent points, each fixed
/// in a body), arc[i] > 0 where nodes i and i+1 are joined over a surface (else straight).
struct PathShape {
  std::vector<PathPoint> nodes;
  std::vector<double> arc;
  double length = 0;
};

/// Each wrap, in order, applies to the first straight segment it wraps (OpenSim's PathWrapSet
/// order; a wrap's point range is not used by the Lenhart model).
inline PathShape shape(const std::array<Pose, 3>& poses, const PlacedPath& p) {
  PathShape s;
  s.nodes = p.points;
  s.arc.assign(s.nodes.size(), 0.0);
  for (const PlacedWrap& w : p.wraps) {
    const Pose x = poses[w.body] * w.pose, xi = x.inverse();
    for (std::size_t k = 0; k + 1 < s.nodes.size(); ++k) {
      if (s.arc[k] > 0) continue;
      const Vec3 a = xi * world(poses, s.nodes[k]), b = xi * world(poses, s.nodes[k + 1]);
      const raycontact::WrapPath r = raycontact::wrap(*w.surface, a, b);
      if (!r.wrapped) continue;
      s.nodes.insert(s.nodes.begin() + long(k) + 1,
                     {PathPoint{w.body, w.pose * r.t1}, PathPoint{w.body, w.pose * r.t2}});
      s.arc.insert(s.arc.begin() + long(k) + 1, {std::max(r.arc, 1e-300), 0.0});
      break;
    }
  }
  for (std::size_t i = 0; i + 1 < s.nodes.size(); ++i)
    s.length +=
        s.arc[i] > 0 ? s.arc[i] : (world(poses, s.nodes[i + 1]) - world(poses, s.nodes[i])).norm();
  return s;
}

/// Length of a line at coordinates q and a posture.
inline double line_length(const Model& m, const Posture& posture, const Coordinates& q,
                          const LinePath& path) {
  return shape(m.poses(q), place(m, posture, path)).length;
}

/// Sets each ligament's slack length from its reference strain at the model pose (all
/// coordinates zero): slack = length / (1 + reference strain).
inline void set_slack_from_reference(Model& m, const std::vector<double>& reference_strain) {
  for (std::size_t i = 0; i < m.ligaments.size(); ++i)
    m.ligaments[i].law.slack_length =
        line_length(m, m.default_posture, Coordinates{}, m.ligaments[i].path) /
        (1 + reference_strain[i]);
}

/// The ligaments' generalized forces at the primary coordinates of a frame (hip, ankle: the load's
/// postures at +-h), at knee coordinates q: -f dL/dq_j summed over the ligaments, elastic part.
/// Only ligaments spanning those joints count (the Lenhart ITB at the hip); the rest have dL = 0.
inline std::vector<double> primary_ligament_forces(const Model& m, const Coordinates& q,
                                                   const FrameLoad& load) {
  const Posture& at = load.posture.segment.empty() ? m.default_posture : load.posture;
  std::vector<double> out(load.plus.size(), 0.0);
  for (const Ligament& l : m.ligaments) {
    const double f =
        blankevoort_force(l.law, line_length(m, at, q, l.path) / l.law.slack_length - 1);
    if (!(f > 0)) continue;
    for (std::size_t j = 0; j < out.size(); ++j)
      out[j] -=
          f * (line_length(m, load.plus[j], q, l.path) - line_length(m, load.minus[j], q, l.path)) /
          (2 * load.h);
  }
  return out;
}

}  // namespace raycontact::knee
