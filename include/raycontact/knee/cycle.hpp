#pragma once
/// The gait cycle's loop (run_cycle): settle at frame 0, then each frame warm-started, with a
/// continuation fallback; the per-frame ParaView files it writes as it goes; console progress.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/mesh/vtp.hpp>

#include <raycontact/knee/frame.hpp>
#include <raycontact/knee/solver.hpp>

namespace raycontact::knee {

constexpr double kDeg = raycontact::pi<double> / 180.0;

struct FrameResult {
  GaitFrame input;
  Coordinates q;
  ForceState state;
  FrameDiagnostics diag;
  Vec3 cop_tibia[2];  // medial / lateral centre of pressure in the tibia frame (m); NaN without
                      // contact
  std::vector<std::string> vtp_files;  // tibia, patella, ligaments (relative to the PVD)
};

struct CycleResult {
  std::vector<FrameResult> frames;
  double seconds = 0;         // solving (writing the ParaView files excluded)
  double output_seconds = 0;  // writing the ParaView files
  double input_seconds = 0;   // building the frames' loads (the source callbacks: inverse dynamics)
  Timers timers;
  long evaluations = 0, iterations = 0;
  int converged = 0;
  double body_weight = 0;                 // N
  std::vector<std::string> static_files;  // femur cartilage (written once)
};

struct CycleSettings {
  int frames = 101;
  bool progress = true;
  std::string vtp_dir;  // empty: no ParaView output
  int settle_iterations = 300;
  std::function<GaitFrame(double percent)> source;  // the frame at % of the cycle (required)
  /// Where set, the frame again at the solver's knee state: called with the predicted knee before
  /// each frame's solve and, at frame 0, with the settled knee before a second solve (the real
  /// knee's inverse dynamics depend on where the tibia and foot are).
  std::function<GaitFrame(double percent, const Coordinates& knee)> source_at;
  ContactBackend* backend = nullptr;                // empty: the model's own pairs, on this thread
  double frame_dt = 0;  // s between frames, for SolverOptions::damping (0: no damping)
};

/// A load between two frames (continuation substeps): loads and demands blended, the target
/// frame's postures.
inline FrameLoad blend(const FrameLoad& a, const FrameLoad& b, double w) {
  FrameLoad out = b;
  out.generalized = (1 - w) * a.generalized + w * b.generalized;
  out.wrench = (1 - w) * a.wrench + w * b.wrench;
  for (std::size_t j = 0; j < out.demand.size() && j < a.demand.size(); ++j)
    out.demand[j] = (1 - w) * a.demand[j] + w * b.demand[j];
  return out;
}

/// Each ligament's line (femur frame, m) with its force (N) and strain per line.
inline void write_ligament_vtp(const std::string& path, const std::vector<std::vector<Vec3>>& lines,
                               const ForceState& s) {
  std::vector<std::vector<raycontact::Vec3<double>>> polylines;
  for (const auto& g : lines) {
    polylines.emplace_back();
    for (const Vec3& x : g) polylines.back().push_back({x.x(), x.y(), x.z()});
  }
  raycontact::write_vtp_lines(path, polylines,
                              {{"force_N", s.ligament_force, 1}, {"strain", s.ligament_strain, 1}});
}

inline void write_casting_vtp(const std::string& path, const raycontact::TriangleMesh<double>& mesh,
                              const Pose& pose, const raycontact::ContactFields<double>& f) {
  // SI like the library and the CLI's VTP: Pa and m.
  const raycontact::VtpCellArray p{"pressure_Pa", f.pressure, 1}, d{"depth_m", f.depth, 1};
  raycontact::TriangleMesh<double> placed = mesh;  // in the femur frame
  placed.transform(pose.linear(), pose.translation());
  raycontact::write_vtp(path, placed, {p, d});
}

/// Runs the cycle: settle at frame 0, then each frame warm-started (extrapolation of the secondary
/// coordinates along the secant in flexion), with a continuation fallback.
inline CycleResult run_cycle(const Model& m, const SolverOptions& sopt, const CycleSettings& cs) {
  using clock = std::chrono::steady_clock;
  CycleResult out;
  out.body_weight = m.body_mass * m.gravity;
  if (cs.backend && !cs.vtp_dir.empty())
    throw raycontact::Error("gait: no ParaView output with a contact backend (no per-face fields)");
  if (!cs.source) throw raycontact::Error("run_cycle: no frame source (CycleSettings::source)");
  Solver solver(m, sopt, cs.backend);
  if (!cs.vtp_dir.empty()) {
    std::filesystem::create_directories(cs.vtp_dir);
    raycontact::write_vtp(cs.vtp_dir + "/femur_cartilage.vtp", m.tf_pair.target);
    out.static_files.push_back("vtp/femur_cartilage.vtp");
  }
  const auto t0 = clock::now();
  Coordinates q, prev, prev2;
  for (int i = 0; i < cs.frames; ++i) {
    FrameResult fr;
    const double pc = 100.0 * i / (cs.frames - 1);
    auto timed = [&](auto&& make) {  // a frame's inputs, their time in input_seconds
      const auto t_in = clock::now();
      fr.input = make();
      out.input_seconds += std::chrono::duration<double>(clock::now() - t_in).count();
    };
    timed([&] { return cs.source(pc); });
    // Predictor: the secondary coordinates follow flexion (the patellar tendon is nearly
    // inextensible), so extrapolate along the secant in flexion, which also turns with it.
    const double flex = fr.input.flexion_deg * kDeg, dflex = prev.tf[0] - prev2.tf[0];
    if (i >= 2 && std::abs(dflex) > 1e-4) {
      const double s = std::clamp((flex - prev.tf[0]) / dflex, -2.0, 2.0);
      q.tf = prev.tf + s * (prev.tf - prev2.tf);
      q.pf = prev.pf + s * (prev.pf - prev2.pf);
    }
    q.tf[0] = flex;
    if (cs.frame_dt > 0 && i > 0) solver.set_damping_reference(prev, cs.frame_dt);
    if (cs.source_at && i > 0) timed([&] { return cs.source_at(pc, q); });
    fr.diag = solver.solve(q, fr.input.load, fr.state, i == 0 ? cs.settle_iterations : 0);
    if (cs.source_at && i == 0) {  // the settled knee's loads, solved again from there
      timed([&] { return cs.source_at(pc, q); });
      const FrameDiagnostics again = solver.solve(q, fr.input.load, fr.state, cs.settle_iterations);
      fr.diag.iterations += again.iterations;
      fr.diag.evaluations += again.evaluations;
      fr.diag.residual = again.residual;
      fr.diag.converged = again.converged;
    }
    if (!fr.diag.converged && i > 0) {
      // Continuation: walk from the previous frame's solution to this frame in four substeps
      // of flexion and load (needed where frames are far apart, e.g. a coarse --frames).
      Coordinates r = prev;
      ForceState st;
      FrameDiagnostics d2;
      const GaitFrame from = out.frames.back().input;
      for (int k = 1; k <= 4; ++k) {
        const double w = k / 4.0;
        const FrameLoad load = blend(from.load, fr.input.load, w);
        r.tf[0] = ((1 - w) * from.flexion_deg + w * fr.input.flexion_deg) * kDeg;
        const FrameDiagnostics dk = solver.solve(r, load, st, cs.settle_iterations);
        d2.iterations += dk.iterations;
        d2.evaluations += dk.evaluations;
        d2.residual = dk.residual;
        d2.converged = dk.converged;
      }
      d2.iterations += fr.diag.iterations;
      d2.evaluations += fr.diag.evaluations;
      if (d2.residual < fr.diag.residual) {
        q = r;
        fr.state = std::move(st);
        fr.diag = d2;
      }
    }
    fr.q = q;
    const auto poses = m.poses(q);
    for (int r = 0; r < 2; ++r) {
      fr.cop_tibia[r] = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
      if (fr.state.tf.regions[std::size_t(r)].contacting_faces > 0) {
        const auto& c = fr.state.tf.regions[std::size_t(r)].center_of_pressure;
        fr.cop_tibia[r] = poses[tibia].inverse() * Vec3(c.x, c.y, c.z);
      }
    }
    if (!cs.vtp_dir.empty()) {
      const auto t_io = clock::now();
      char name[64];
      std::snprintf(name, sizeof name, "%04d", i);
      write_casting_vtp(cs.vtp_dir + "/tibia_cartilage_" + name + ".vtp", m.tf_pair.casting,
                        poses[tibia], fr.state.tf_fields);
      write_casting_vtp(cs.vtp_dir + "/patella_cartilage_" + name + ".vtp", m.pf_pair.casting,
                        poses[patella], fr.state.pf_fields);
      write_ligament_vtp(cs.vtp_dir + "/ligaments_" + name + ".vtp", solver.ligament_lines(q),
                         fr.state);
      for (const char* part : {"tibia_cartilage_", "patella_cartilage_", "ligaments_"})
        fr.vtp_files.push_back(std::string("vtp/") + part + name + ".vtp");
      out.output_seconds += std::chrono::duration<double>(clock::now() - t_io).count();
    }
    out.evaluations += fr.diag.evaluations;
    out.iterations += fr.diag.iterations;
    out.converged += fr.diag.converged ? 1 : 0;
    prev2 = prev;
    prev = q;
    if (i == 0) prev2 = q;
    out.frames.push_back(std::move(fr));
    if (cs.progress) {
      const double el = std::chrono::duration<double>(clock::now() - t0).count();
      std::printf("\rframe %d of %d  %5.1f %% cycle  elapsed %.1f s  remaining ~%.1f s   ", i + 1,
                  cs.frames, out.frames.back().input.percent, el,
                  el / (i + 1) * (cs.frames - i - 1));
      std::fflush(stdout);
    }
  }
  if (cs.progress) std::printf("\n");
  out.seconds = std::chrono::duration<double>(clock::now() - t0).count() - out.output_seconds;
  out.timers = solver.timers();
  return out;
}

}  // namespace raycontact::knee
