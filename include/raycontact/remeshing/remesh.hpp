#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/constants.hpp"
#include "../core/error.hpp"
#include "../mesh/boundary_edges.hpp"
#include "../mesh/diagnostics.hpp"
#include "../mesh/triangle_mesh.hpp"
#include "detail/closest_grid.hpp"
#include "subdivide.hpp"

namespace raycontact {

/// Settings of isotropic remeshing (Botsch & Kobbelt 2004: split long edges, collapse short ones,
/// flip toward valence 6, smooth tangentially, project back onto the input surface).
struct RemeshConfig {
  double density_per_mm2 = 2.6;  // target triangles per mm^2 (input in metres)
  int iterations = 6;
  /// Boundary vertices whose boundary turns by more than this stay fixed (outline corners).
  double corner_angle_deg = 45.0;
};

struct RemeshReport {
  double target_edge_mm = 0;
  int subdivisions = 0;  // 1-to-4 midpoint subdivisions done first to approach a much finer target
  std::size_t splits = 0, collapses = 0, flips = 0;
  MeshDiagnostics before, after;
};

namespace detail {

/// Indexed triangle mesh with vertex-to-face lists that local operations keep (lazily) current.
struct RemeshWork {
  using Face = std::array<std::uint32_t, 3>;
  std::vector<Vec3<double>> p;
  std::vector<Face> f;
  std::vector<char> face_dead, vert_dead, boundary, corner;
  std::vector<std::vector<std::uint32_t>> vf;

  static bool has(const Face& g, std::uint32_t v) { return g[0] == v || g[1] == v || g[2] == v; }

  /// Live faces around v (drops stale entries and duplicates).
  const std::vector<std::uint32_t>& faces_of(std::uint32_t v) {
    auto& l = vf[v];
    l.erase(std::remove_if(l.begin(), l.end(),
                           [&](std::uint32_t x) { return face_dead[x] || !has(f[x], v); }),
            l.end());
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    return l;
  }
  void edge_faces(std::uint32_t a, std::uint32_t b, std::vector<std::uint32_t>& out) {
    out.clear();
    for (std::uint32_t x : faces_of(a))
      if (has(f[x], b)) out.push_back(x);
  }
  void neighbours(std::uint32_t v, std::vector<std::uint32_t>& out) {
    out.clear();
    for (std::uint32_t x : faces_of(v))
      for (std::uint32_t w : f[x])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  /// The vertex of face x that is neither a nor b.
  static std::uint32_t third(const Face& g, std::uint32_t a, std::uint32_t b) {
    for (std::uint32_t w : g)
      if (w != a && w != b) return w;
    return g[0];
  }
  Vec3<double> normal(const Face& g) const { return cross(p[g[1]] - p[g[0]], p[g[2]] - p[g[0]]); }
  /// Every use of an edge by a live face as (min, max), sorted (an interior edge appears twice).
  std::vector<std::array<std::uint32_t, 2>> edge_uses() const {
    std::vector<std::array<std::uint32_t, 2>> e;
    e.reserve(3 * f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (face_dead[i]) continue;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = f[i][std::size_t(k)], b = f[i][std::size_t((k + 1) % 3)];
        e.push_back({std::min(a, b), std::max(a, b)});
      }
    }
    std::sort(e.begin(), e.end());
    return e;
  }
  std::vector<std::array<std::uint32_t, 2>> edges() const {
    std::vector<std::array<std::uint32_t, 2>> e = edge_uses();
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
  }
  /// Edges used by exactly one live face.
  std::vector<std::array<std::uint32_t, 2>> boundary_edges() const {
    return raycontact::boundary_edges(f, &face_dead);
  }
  void rebuild_boundary() {
    std::fill(boundary.begin(), boundary.end(), 0);
    for (const auto& e : boundary_edges()) boundary[e[0]] = boundary[e[1]] = 1;
  }
  /// Starts over from vertices and faces (corner flags kept for the vertices they cover).
  void reset(std::vector<Vec3<double>> points, std::vector<Face> faces) {
    p = std::move(points);
    f = std::move(faces);
    face_dead.assign(f.size(), 0);
    vert_dead.assign(p.size(), 0);
    boundary.assign(p.size(), 0);
    corner.resize(p.size(), 0);
    vf.assign(p.size(), {});
    for (std::uint32_t i = 0; i < f.size(); ++i)
      for (std::uint32_t v : f[i]) vf[v].push_back(i);
    rebuild_boundary();
  }
  std::uint32_t add_vertex(const Vec3<double>& x, bool on_boundary) {
    p.push_back(x);
    vert_dead.push_back(0);
    boundary.push_back(on_boundary ? 1 : 0);
    corner.push_back(0);
    vf.emplace_back();
    return std::uint32_t(p.size() - 1);
  }
  std::uint32_t add_face(const Face& g) {
    f.push_back(g);
    face_dead.push_back(0);
    for (std::uint32_t w : g) vf[w].push_back(std::uint32_t(f.size() - 1));
    return std::uint32_t(f.size() - 1);
  }
};

}  // namespace detail

/// Remeshes an oriented manifold surface (metres) to a uniform density of near-equilateral
/// triangles. Vertices stay on the input surface (projected to its closest point); boundary
/// vertices stay on the input boundary and outline corners stay fixed; orientation is kept.
/// Throws Error for an empty, non-manifold or inconsistently oriented input or a bad density.
template <class T>
TriangleMesh<T> remesh(const TriangleMesh<T>& input, const RemeshConfig& cfg,
                       RemeshReport* report = nullptr) {
  if (!(cfg.density_per_mm2 > 0) || !std::isfinite(cfg.density_per_mm2) ||
      cfg.density_per_mm2 > 5000)
    throw Error("remesh: density must be in (0, 5000] triangles/mm^2");
  if (cfg.iterations < 0 || cfg.iterations > 100)
    throw Error("remesh: iterations must be in [0, 100]");
  const MeshDiagnostics dg = diagnose(input);
  if (input.empty()) throw Error("remesh: the mesh is empty");
  if (dg.non_finite_vertices || dg.non_manifold_edges || dg.inconsistent_edges ||
      dg.duplicate_faces)
    throw Error("remesh: the mesh must be a consistently oriented manifold with finite vertices (" +
                std::to_string(dg.non_manifold_edges) + " non-manifold edges, " +
                std::to_string(dg.inconsistent_edges) + " inconsistently oriented edges, " +
                std::to_string(dg.duplicate_faces) + " duplicate faces, " +
                std::to_string(dg.non_finite_vertices) + " non-finite vertices)");
  RemeshReport rep;
  rep.before = diagnose(input);
  // Edge of an equilateral triangle of area 1/density, shortened 2 %: the split/collapse band
  // [4/5 L, 4/3 L] settles slightly above L, which would leave the density ~4 % low.
  const double L = 0.98e-3 * std::sqrt(4.0 / (std::sqrt(3.0) * cfg.density_per_mm2));  // metres
  rep.target_edge_mm = 1e3 * L;
  const double hi = 4.0 / 3.0 * L, lo = 4.0 / 5.0 * L;

  // Reference surface: the input triangles and boundary segments, for projection.
  std::vector<Vec3<double>> rp(input.vertex_count());
  for (std::size_t i = 0; i < rp.size(); ++i) rp[i] = cast<double>(input.vertices()[i]);
  std::vector<std::array<std::uint32_t, 3>> rf;
  for (std::size_t i = 0; i < input.face_count(); ++i)
    if (input.areas()[i] > T(0)) rf.push_back(input.faces()[i]);
  detail::RemeshWork w;
  w.reset(rp, std::vector<detail::RemeshWork::Face>(input.faces().begin(), input.faces().end()));
  const std::vector<std::array<std::uint32_t, 2>> rb =
      w.boundary_edges();  // boundary segments of the input
  {
    std::vector<std::vector<std::uint32_t>> bn(w.p.size());
    for (const auto& e : rb) bn[e[0]].push_back(e[1]), bn[e[1]].push_back(e[0]);
    const double cos_corner = std::cos(cfg.corner_angle_deg * pi<double> / 180.0);
    for (std::size_t v = 0; v < bn.size(); ++v) {
      if (bn[v].size() != 2) {
        if (!bn[v].empty()) w.corner[v] = 1;  // a vertex where boundaries meet
        continue;
      }
      const Vec3<double> d0 = normalized(w.p[v] - w.p[bn[v][0]]),
                         d1 = normalized(w.p[bn[v][1]] - w.p[v]);
      if (dot(d0, d1) < cos_corner) w.corner[v] = 1;
    }
  }
  double ref_edge = 0;
  for (const auto& g : rf) ref_edge += norm(rp[g[1]] - rp[g[0]]);
  ref_edge = rf.empty() ? L : ref_edge / double(rf.size());
  detail::ClosestGrid surface_grid, boundary_grid;
  surface_grid.build(
      rf.size(),
      [&](std::size_t i, Vec3<double>& a, Vec3<double>& b) {
        a = b = rp[rf[i][0]];
        for (std::uint32_t v : rf[i])
          for (int k = 0; k < 3; ++k)
            a[k] = std::min(a[k], rp[v][k]), b[k] = std::max(b[k], rp[v][k]);
      },
      2 * ref_edge);
  boundary_grid.build(
      rb.size(),
      [&](std::size_t i, Vec3<double>& a, Vec3<double>& b) {
        for (int k = 0; k < 3; ++k)
          a[k] = std::min(rp[rb[i][0]][k], rp[rb[i][1]][k]),
          b[k] = std::max(rp[rb[i][0]][k], rp[rb[i][1]][k]);
      },
      2 * ref_edge);
  auto project_surface = [&](const Vec3<double>& x) {
    return surface_grid.query(x, [&](std::uint32_t i, const Vec3<double>& q) {
      return detail::closest_on_triangle(q, rp[rf[i][0]], rp[rf[i][1]], rp[rf[i][2]]);
    });
  };
  auto project_boundary = [&](const Vec3<double>& x) {
    return boundary_grid.query(x, [&](std::uint32_t i, const Vec3<double>& q) {
      return detail::closest_on_segment(q, rp[rb[i][0]], rp[rb[i][1]]);
    });
  };

  // Much finer target: midpoint subdivision first (exact on the input surface), so the split
  // passes do not have to halve every edge many times.
  {
    double mean = 0;
    std::size_t n = 0;
    for (const auto& e : w.edges()) mean += norm(w.p[e[1]] - w.p[e[0]]), ++n;
    mean /= double(std::max<std::size_t>(n, 1));
    if (mean > 3.0 * L) {
      TriangleMesh<double> cur(w.p, w.f);
      while (mean > 3.0 * L && cur.face_count() < (std::size_t(1) << 25)) {
        cur =
            subdivide_midpoint(cur);  // input vertices keep their indices (corner flags stay valid)
        mean *= 0.5;
        ++rep.subdivisions;
      }
      w.reset(cur.vertices(),
              std::vector<detail::RemeshWork::Face>(cur.faces().begin(), cur.faces().end()));
    }
  }

  std::vector<std::uint32_t> ef, na, nb;
  auto valence_target = [&](std::uint32_t v) { return w.boundary[v] ? 4 : 6; };
  auto valence = [&](std::uint32_t v) {
    return int(w.faces_of(v).size()) + (w.boundary[v] ? 1 : 0);
  };

  auto split_pass = [&] {
    std::size_t count = 0;
    for (const auto& e : w.edges()) {
      const std::uint32_t a = e[0], b = e[1];
      if (w.vert_dead[a] || w.vert_dead[b] || norm(w.p[a] - w.p[b]) <= hi) continue;
      w.edge_faces(a, b, ef);
      if (ef.empty() || ef.size() > 2) continue;
      const std::uint32_t m = w.add_vertex(0.5 * (w.p[a] + w.p[b]), ef.size() == 1);
      for (std::uint32_t x : std::vector<std::uint32_t>(ef)) {
        auto g = w.f[x];
        int i = 0;
        while (!((g[std::size_t(i)] == a && g[std::size_t((i + 1) % 3)] == b) ||
                 (g[std::size_t(i)] == b && g[std::size_t((i + 1) % 3)] == a)))
          ++i;
        const std::uint32_t s = g[std::size_t(i)], t = g[std::size_t((i + 1) % 3)],
                            c = g[std::size_t((i + 2) % 3)];
        w.f[x] = {s, m, c};
        w.vf[m].push_back(x);
        w.add_face({m, t, c});
      }
      ++count;
    }
    return count;
  };

  auto collapse_ok = [&](std::uint32_t a, std::uint32_t b, const Vec3<double>& pos) {
    // Link condition: the common neighbours of a and b are exactly the edge's opposite vertices.
    w.edge_faces(a, b, ef);
    if (ef.empty()) return false;
    w.neighbours(a, na);
    w.neighbours(b, nb);
    std::vector<std::uint32_t> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != ef.size()) return false;
    for (std::uint32_t x : ef) {
      const std::uint32_t c = detail::RemeshWork::third(w.f[x], a, b);
      if (!std::binary_search(common.begin(), common.end(), c)) return false;
      if (w.faces_of(c).size() <= 1) return false;  // c would lose its last face
    }
    // New edges no longer than the split threshold; faces keep their orientation and shape.
    for (std::uint32_t v : na)
      if (v != b && norm(w.p[v] - pos) > hi) return false;
    for (std::uint32_t v : nb)
      if (v != a && norm(w.p[v] - pos) > hi) return false;
    for (std::uint32_t src : {a, b})
      for (std::uint32_t x : w.faces_of(src)) {
        const auto& g = w.f[x];
        if (detail::RemeshWork::has(g, a) && detail::RemeshWork::has(g, b)) continue;
        const Vec3<double> n0 = w.normal(g);
        auto h = g;
        for (auto& v : h)
          if (v == a || v == b) v = std::uint32_t(~0u);
        Vec3<double> q[3];
        for (int k = 0; k < 3; ++k) q[k] = h[std::size_t(k)] == ~0u ? pos : w.p[g[std::size_t(k)]];
        const Vec3<double> n1 = cross(q[1] - q[0], q[2] - q[0]);
        const double l0 = norm(n0), l1 = norm(n1);
        if (!(l1 > 0) || dot(n0, n1) < 0.5 * l0 * l1) return false;
        const double e2 = std::max({dot(q[1] - q[0], q[1] - q[0]), dot(q[2] - q[1], q[2] - q[1]),
                                    dot(q[0] - q[2], q[0] - q[2])});
        if (l1 < 0.05 * e2) return false;  // a sliver (area / longest edge^2 tiny)
      }
    return true;
  };

  auto collapse_pass = [&] {
    std::size_t count = 0;
    for (const auto& e : w.edges()) {
      std::uint32_t a = e[0], b = e[1];  // a is removed, b kept
      if (w.vert_dead[a] || w.vert_dead[b] || norm(w.p[a] - w.p[b]) >= lo) continue;
      w.edge_faces(a, b, ef);
      if (ef.empty()) continue;
      const bool ba = w.boundary[a], bb = w.boundary[b];
      Vec3<double> pos;
      if (ba && bb) {
        if (ef.size() != 1) continue;  // an interior edge joining two boundary points: would pinch
        if (w.corner[a] && w.corner[b]) continue;
        if (w.corner[a]) std::swap(a, b);
        pos = w.p[b];
      } else if (ba || bb) {
        if (ba) std::swap(a, b);
        pos = w.p[b];
      } else {
        pos = 0.5 * (w.p[a] + w.p[b]);
      }
      if (!collapse_ok(a, b, pos)) continue;
      w.edge_faces(a, b, ef);
      for (std::uint32_t x : ef) w.face_dead[x] = 1;
      for (std::uint32_t x : std::vector<std::uint32_t>(w.faces_of(a))) {
        for (auto& v : w.f[x])
          if (v == a) v = b;
        w.vf[b].push_back(x);
      }
      w.p[b] = pos;
      w.vert_dead[a] = 1;
      w.vf[a].clear();
      ++count;
    }
    return count;
  };

  auto flip_pass = [&] {
    std::size_t count = 0;
    for (const auto& e : w.edges()) {
      const std::uint32_t a = e[0], b = e[1];
      if (w.vert_dead[a] || w.vert_dead[b]) continue;
      w.edge_faces(a, b, ef);
      if (ef.size() != 2) continue;
      std::uint32_t x1 = ef[0], x2 = ef[1];
      // orient: x1 traverses a -> b
      auto traverses = [&](std::uint32_t x, std::uint32_t s, std::uint32_t t) {
        const auto& g = w.f[x];
        for (int k = 0; k < 3; ++k)
          if (g[std::size_t(k)] == s && g[std::size_t((k + 1) % 3)] == t) return true;
        return false;
      };
      if (!traverses(x1, a, b)) std::swap(x1, x2);
      if (!traverses(x1, a, b) || !traverses(x2, b, a)) continue;
      const std::uint32_t c = detail::RemeshWork::third(w.f[x1], a, b),
                          d = detail::RemeshWork::third(w.f[x2], a, b);
      if (c == d) continue;
      w.neighbours(c, na);
      if (std::binary_search(na.begin(), na.end(), d)) continue;  // c-d already an edge
      const int va = valence(a), vb = valence(b), vc = valence(c), vd = valence(d);
      auto dev = [](int v, int t) { return (v - t) * (v - t); };
      const int before = dev(va, valence_target(a)) + dev(vb, valence_target(b)) +
                         dev(vc, valence_target(c)) + dev(vd, valence_target(d));
      const int after = dev(va - 1, valence_target(a)) + dev(vb - 1, valence_target(b)) +
                        dev(vc + 1, valence_target(c)) + dev(vd + 1, valence_target(d));
      if (after >= before || va <= 3 || vb <= 3) continue;
      const detail::RemeshWork::Face g1{c, a, d}, g2{d, b, c};
      const Vec3<double> n_old = w.normal(w.f[x1]) + w.normal(w.f[x2]);
      const Vec3<double> n1 = w.normal(g1), n2 = w.normal(g2);
      const double lo_ = norm(n_old);
      if (!(dot(n1, n_old) > 0.5 * norm(n1) * lo_ && dot(n2, n_old) > 0.5 * norm(n2) * lo_))
        continue;
      w.f[x1] = g1;
      w.f[x2] = g2;
      w.vf[c].push_back(x2);
      w.vf[d].push_back(x1);
      ++count;
    }
    return count;
  };

  auto smooth_pass = [&] {
    const std::size_t nv = w.p.size();
    std::vector<Vec3<double>> q(w.p);
    std::vector<Vec3<double>> vn(nv, Vec3<double>{0, 0, 0});
    for (std::size_t i = 0; i < w.f.size(); ++i) {
      if (w.face_dead[i]) continue;
      const Vec3<double> n = w.normal(w.f[i]);
      for (std::uint32_t v : w.f[i]) vn[v] += n;
    }
    // boundary neighbours: the other ends of boundary edges
    std::vector<std::array<std::uint32_t, 2>> bnb(nv, {~0u, ~0u});
    for (const auto& e : w.boundary_edges())
      for (int s2 = 0; s2 < 2; ++s2) {
        auto& slot = bnb[e[std::size_t(s2)]];
        (slot[0] == ~0u ? slot[0] : slot[1]) = e[std::size_t(1 - s2)];
      }
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (w.vert_dead[v] || w.corner[v]) continue;
      if (w.boundary[v]) {
        if (bnb[v][0] == ~0u || bnb[v][1] == ~0u) continue;
        const Vec3<double> m = 0.5 * (w.p[bnb[v][0]] + w.p[bnb[v][1]]);
        q[v] = project_boundary(w.p[v] + 0.5 * (m - w.p[v]));
        continue;
      }
      w.neighbours(v, na);
      if (na.empty()) continue;
      Vec3<double> c{0, 0, 0};
      for (std::uint32_t u : na) c += w.p[u];
      c = (1.0 / double(na.size())) * c;
      const double l = norm(vn[v]);
      if (!(l > 0)) continue;
      const Vec3<double> n = (1.0 / l) * vn[v];
      Vec3<double> d = c - w.p[v];
      d = d - dot(d, n) * n;
      q[v] = project_surface(w.p[v] + 0.8 * d);
    }
    // Keep a move only if no face around the vertex flips (checked against the old positions).
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (w.vert_dead[v] || (q[v].x == w.p[v].x && q[v].y == w.p[v].y && q[v].z == w.p[v].z))
        continue;
      bool ok = true;
      for (std::uint32_t x : w.faces_of(v)) {
        const auto& g = w.f[x];
        Vec3<double> r[3];
        for (int k = 0; k < 3; ++k) r[k] = g[std::size_t(k)] == v ? q[v] : w.p[g[std::size_t(k)]];
        const Vec3<double> n0 = w.normal(g), n1 = cross(r[1] - r[0], r[2] - r[0]);
        if (!(dot(n0, n1) > 0.5 * norm(n0) * norm(n1))) {
          ok = false;
          break;
        }
      }
      if (ok) w.p[v] = q[v];
    }
  };

  for (int it = 0; it < cfg.iterations; ++it) {
    std::size_t c;
    for (int k = 0; k < 8 && (c = split_pass()) > 0; ++k) rep.splits += c;
    for (int k = 0; k < 40 && (c = collapse_pass()) > 0; ++k) rep.collapses += c;
    for (int k = 0; k < 4; ++k) {
      const std::size_t fl = flip_pass();
      rep.flips += fl;
      if (fl == 0) break;
    }
    smooth_pass();
  }

  // Compact.
  std::vector<std::uint32_t> remap(w.p.size(), ~0u);
  std::vector<Vec3<T>> ov;
  std::vector<typename TriangleMesh<T>::Face> of;
  for (std::size_t i = 0; i < w.f.size(); ++i) {
    if (w.face_dead[i]) continue;
    typename TriangleMesh<T>::Face g{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = w.f[i][std::size_t(k)];
      if (remap[v] == ~0u) {
        remap[v] = std::uint32_t(ov.size());
        ov.push_back(cast<T>(w.p[v]));
      }
      g[std::size_t(k)] = remap[v];
    }
    of.push_back(g);
  }
  TriangleMesh<T> out(std::move(ov), std::move(of));
  rep.after = diagnose(out);
  if (report) *report = rep;
  return out;
}

}  // namespace raycontact
