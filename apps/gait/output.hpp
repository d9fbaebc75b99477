#pragma once
/// What a cycle writes (the loop itself is cycle.hpp): CSV per frame, the solved coordinates as a
/// .sto, the plateau outline, the PVD time series and the summary with the paper's numbers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <raycontact/core/constants.hpp>
#include <raycontact/core/error.hpp>
#include <raycontact/mesh/vtp.hpp>

#include "knee.hpp"
#include "normative.hpp"

namespace gait {

inline double magnitude(const raycontact::Vec3<double>& f) {
  return std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
}

/// The frame's contact warnings as "pair:code xcount" joined by ';' (empty: none): a window
/// reached, faces deeper than the layer, flipped normals (contact/plausibility.hpp's codes).
inline std::string contact_warning_codes(const ForceState& s) {
  std::string out;
  for (const auto* r : {&s.tf, &s.pf})
    for (const raycontact::Warning& w : r->warnings)
      out += (out.empty() ? "" : ";") + std::string(r == &s.tf ? "tf:" : "pf:") + w.code + " x" +
             std::to_string(w.count);
  return out;
}

inline void write_csv(const std::string& path, const Model& m, const CycleResult& c) {
  std::ofstream out(path);
  if (!out) throw raycontact::Error(path + ": cannot open for writing");
  out << std::setprecision(7);
  out << "percent_cycle,stance,flexion_deg,ext_force_vertical_bw,ext_force_ap_bw,ext_force_ml_bw,"
         "ext_flexion_moment_Nm,ext_adduction_moment_Nm,ext_rotation_moment_Nm,"
         "tf_force_N,tf_force_bw,tf_medial_N,tf_medial_bw,tf_lateral_N,tf_lateral_bw,"
         "tf_medial_mean_MPa,tf_lateral_mean_MPa,tf_medial_max_MPa,tf_lateral_max_MPa,tf_medial_"
         "area_mm2,tf_lateral_area_mm2,"
         "cop_medial_x_mm,cop_medial_y_mm,cop_medial_z_mm,cop_lateral_x_mm,cop_lateral_y_mm,cop_"
         "lateral_z_mm,"
         "pf_force_N,pf_force_bw,pf_mean_MPa,pf_max_MPa,pf_area_mm2,";
  for (const auto& g : m.ligaments) out << "lig_" << g.name << "_N,";
  for (const auto& mu : m.muscles) out << "mus_" << mu.name << "_N,";
  out << "reserve_Nm,";
  for (const auto& p : m.primary) out << "reserve_" << p << "_Nm,";
  // The solved coordinates by the model's names (pf translations absolute, as the model's).
  for (int k = 1; k < 12; ++k)
    out << m.coordinate_names[std::size_t(k)] << ((k % 6) < 3 ? "_deg," : "_mm,");
  out << "iterations,contact_evaluations,residual,converged,tibia_force_residual_N,patella_force_"
         "residual_N,tf_faces_with_hit,pf_faces_with_hit,tf_faces_in_contact,pf_faces_in_contact,"
         "contact_warnings,time_s\n";
  const double bw = c.body_weight;
  for (const auto& f : c.frames) {
    const auto& s = f.state;
    const auto& med = s.tf.regions[0];
    const auto& lat = s.tf.regions[1];
    out << f.input.percent << ',' << (f.input.stance ? 1 : 0) << ',' << f.input.flexion_deg << ','
        << f.input.grf_vertical_bw << ',' << f.input.grf_ap_bw << ',' << f.input.grf_ml_bw << ','
        << f.input.flexion_moment * m.body_mass << ',' << f.input.adduction_moment * m.body_mass
        << ',' << f.input.rotation_moment * m.body_mass << ',';
    const double ft = magnitude(s.tf.total.force), fm = magnitude(med.force),
                 fl = magnitude(lat.force);
    out << ft << ',' << ft / bw << ',' << fm << ',' << fm / bw << ',' << fl << ',' << fl / bw
        << ',';
    out << med.mean_pressure_area_weighted * 1e-6 << ',' << lat.mean_pressure_area_weighted * 1e-6
        << ',' << med.max_pressure * 1e-6 << ',' << lat.max_pressure * 1e-6 << ','
        << med.contact_area * 1e6 << ',' << lat.contact_area * 1e6 << ',';
    for (int r = 0; r < 2; ++r)
      for (int k = 0; k < 3; ++k) out << f.cop_tibia[r][k] * 1e3 << ',';
    const double fp = magnitude(s.pf.total.force);
    out << fp << ',' << fp / bw << ',' << s.pf.total.mean_pressure_area_weighted * 1e-6 << ','
        << s.pf.total.max_pressure * 1e-6 << ',' << s.pf.total.contact_area * 1e6 << ',';
    for (double x : s.ligament_force) out << x << ',';
    for (double x : s.muscle_force) out << x << ',';
    out << s.reserve << ',';
    for (double r : s.primary_reserve) out << r << ',';
    for (int k = 1; k < 3; ++k) out << f.q.tf[k] / kDeg << ',';
    for (int k = 3; k < 6; ++k) out << f.q.tf[k] * 1e3 << ',';
    for (int k = 0; k < 3; ++k) out << f.q.pf[k] / kDeg << ',';
    for (int k = 3; k < 6; ++k) out << (f.q.pf[k] + m.patella_default[k - 3]) * 1e3 << ',';
    out << f.diag.iterations << ',' << f.diag.evaluations << ',' << f.diag.residual << ','
        << (f.diag.converged ? 1 : 0) << ',' << s.residual.segment<3>(2).norm() << ','
        << s.residual.segment<3>(8).norm() << ',' << s.tf.faces_with_hit << ',' << s.pf.faces_with_hit
        << ',' << s.tf.total.contacting_faces << ',' << s.pf.total.contacting_faces << ','
        << contact_warning_codes(s) << ',' << std::setprecision(12) << f.input.time_s
        << std::setprecision(7) << '\n';
  }
  if (!out) throw raycontact::Error(path + ": write failed");
}

/// The solved knee and patellofemoral coordinates as an OpenSim storage file (time = % of the
/// cycle, angles in degrees, translations in m, the model's coordinate names): the motion that
/// `raycontact joint-mechanics lenhart2015.osim coordinates.sto` takes (real knee).
inline void write_coordinates_sto(const std::string& path, const Model& m, const CycleResult& c) {
  std::ofstream out(path);
  if (!out) throw raycontact::Error(path + ": cannot open for writing");
  out << "coordinates\nversion=1\nnRows=" << c.frames.size()
      << "\nnColumns=13\ninDegrees=yes\n(time is the % of the gait cycle)\nendheader\ntime";
  for (const auto& n : m.coordinate_names) out << '\t' << n;
  out << '\n' << std::setprecision(12);
  for (const auto& f : c.frames) {
    out << f.input.percent;
    for (int k = 0; k < 3; ++k) out << '\t' << f.q.tf[k] / kDeg;
    for (int k = 3; k < 6; ++k) out << '\t' << f.q.tf[k];
    for (int k = 0; k < 3; ++k) out << '\t' << f.q.pf[k] / kDeg;
    for (int k = 3; k < 6; ++k) out << '\t' << f.q.pf[k] + m.patella_default[k - 3];
    out << '\n';
  }
  if (!out) throw raycontact::Error(path + ": write failed");
}

inline void write_outline(const std::string& path, const Model& m) {
  std::ofstream out(path);
  if (!out) throw raycontact::Error(path + ": cannot open for writing");
  out << "segment,x_mm,z_mm\n";
  for (std::size_t r = 0; r < m.plateau_outline.size(); ++r)
    for (const Vec3& p : m.plateau_outline[r])
      out << r << ',' << p.x() * 1e3 << ',' << p.z() * 1e3 << '\n';
}

inline void write_pvd(const std::string& path, const CycleResult& c) {
  std::vector<raycontact::PvdDataSet> sets;
  for (const auto& f : c.frames) {
    int part = 0;
    for (const auto& s : c.static_files) sets.push_back({f.input.percent, part++, s});
    for (const auto& s : f.vtp_files) sets.push_back({f.input.percent, part++, s});
  }
  raycontact::write_pvd(path, sets);
}

/// Peaks and ranges the paper reports, over stance (the frames with the foot on the ground; the
/// first peak in its first half, the second in its second half).
struct CycleFindings {
  double tf_peak1_bw = 0, tf_peak2_bw = 0, medial_share = 0;
  double tf_peak1_percent = 0, tf_peak2_percent = 0;
  double pf_peak_bw = 0, pf_peak_percent = 0;
  double med_p_peak1 = 0, med_p_peak2 = 0, lat_p_max = 0, lat_p_max_percent = 0;
  double cop_med_range = 0, cop_lat_range = 0, cop_med_x_peak1 = 0, cop_med_x_peak2 = 0;
  double stance_end = 0;                            // % cycle of the last stance frame
  std::vector<double> empty_medial, empty_lateral;  // stance frames (% cycle) without contact
};

inline CycleFindings findings(const CycleResult& c) {
  CycleFindings f;
  double med_sum = 0, tot_sum = 0;
  double mn[2] = {1e9, 1e9}, mx[2] = {-1e9, -1e9};
  int i1 = -1, i2 = -1;
  double first = -1, last = -1;
  for (const auto& fr : c.frames)
    if (fr.input.stance) {
      if (first < 0) first = fr.input.percent;
      last = fr.input.percent;
    }
  f.stance_end = last;
  const double split = 0.5 * (first + last);
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    const auto& fr = c.frames[i];
    const double pc = fr.input.percent;
    const double pf = magnitude(fr.state.pf.total.force) / c.body_weight;
    if (pf > f.pf_peak_bw) f.pf_peak_bw = pf, f.pf_peak_percent = pc;
    if (!fr.input.stance) continue;
    const double tf = magnitude(fr.state.tf.total.force) / c.body_weight;
    const double pm = fr.state.tf.regions[0].mean_pressure_area_weighted * 1e-6;
    const double pl = fr.state.tf.regions[1].mean_pressure_area_weighted * 1e-6;
    med_sum += magnitude(fr.state.tf.regions[0].force);
    tot_sum += magnitude(fr.state.tf.regions[0].force) + magnitude(fr.state.tf.regions[1].force);
    if (pc < split && tf > f.tf_peak1_bw) f.tf_peak1_bw = tf, i1 = int(i), f.tf_peak1_percent = pc;
    if (pc >= split && tf > f.tf_peak2_bw) f.tf_peak2_bw = tf, i2 = int(i), f.tf_peak2_percent = pc;
    if (pc < split)
      f.med_p_peak1 = std::max(f.med_p_peak1, pm);
    else
      f.med_p_peak2 = std::max(f.med_p_peak2, pm);
    if (pl > f.lat_p_max) f.lat_p_max = pl, f.lat_p_max_percent = pc;
    for (int r = 0; r < 2; ++r)
      if (std::isfinite(fr.cop_tibia[r].x())) {
        mn[r] = std::min(mn[r], fr.cop_tibia[r].x());
        mx[r] = std::max(mx[r], fr.cop_tibia[r].x());
      } else {
        (r == 0 ? f.empty_medial : f.empty_lateral).push_back(pc);
      }
  }
  f.medial_share = tot_sum > 0 ? med_sum / tot_sum : 0;
  f.cop_med_range = mx[0] > mn[0] ? (mx[0] - mn[0]) * 1e3 : 0;
  f.cop_lat_range = mx[1] > mn[1] ? (mx[1] - mn[1]) * 1e3 : 0;
  if (i1 >= 0) f.cop_med_x_peak1 = c.frames[std::size_t(i1)].cop_tibia[0].x() * 1e3;
  if (i2 >= 0) f.cop_med_x_peak2 = c.frames[std::size_t(i2)].cop_tibia[0].x() * 1e3;
  return f;
}

inline std::string percent_list(const std::vector<double>& v) {
  if (v.empty()) return "none";
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  return s.str() + " %";
}

inline void write_summary(const std::string& path, const Model& m, const CycleResult& c,
                          double density, double build_s, const std::string& extra,
                          const std::string& mass_note = "") {
  std::ofstream out(path);
  if (!out) throw raycontact::Error(path + ": cannot open for writing");
  const CycleFindings f = findings(c);
  const double n = double(c.frames.size());
  out << std::setprecision(3);
  out << "# gait: " << m.name << ", " << c.frames.size() << " frames, " << density
      << " triangles/mm^2\n\n";
  out << "| finding | this run | paper (Figure 5, Section 3.1) |\n|---|---|---|\n";
  out << "| TF force, stance peaks (BW) at % cycle | " << f.tf_peak1_bw << " at "
      << f.tf_peak1_percent << " % / " << f.tf_peak2_bw << " at " << f.tf_peak2_percent
      << " % | double peak (in vivo 2.2-2.6 BW, Kutzner 2010; models 2.5-5 BW) |\n";
  out << "| PF force, peak (BW) at % cycle | " << f.pf_peak_bw << " at " << f.pf_peak_percent
      << " % | early stance and late stance / early swing |\n";
  out << "| medial share of the TF force in stance | " << 100 * f.medial_share
      << " % | majority medial |\n";
  out << "| medial mean pressure, stance peaks (MPa) | " << f.med_p_peak1 << " / " << f.med_p_peak2
      << " | 6.7 / 6.5 |\n";
  out << "| lateral mean pressure, peak (MPa) at % cycle | " << f.lat_p_max << " at "
      << f.lat_p_max_percent << " % | 5.0 near heel strike |\n";
  out << "| medial COP AP at the 1st / 2nd TF peak (mm, + anterior) | " << f.cop_med_x_peak1
      << " / " << f.cop_med_x_peak2 << " | posterior at the 1st, anterior at the 2nd |\n";
  out << "| COP AP range medial / lateral (mm) | " << f.cop_med_range << " / " << f.cop_lat_range
      << " | 14.7 / 10.8 |\n\n";
  out << "Stance: the frames with the foot loaded (to " << f.stance_end
      << " % of the cycle); ranges and peaks above are over stance. Stance frames without medial "
         "contact: "
      << percent_list(f.empty_medial)
      << "; without lateral contact: " << percent_list(f.empty_lateral) << ".\n\n";
  {  // Robustness, per frame in gait.csv (contact_warnings, *_faces_*): counted here.
    int no_tf = 0, no_pf = 0, warned = 0, unconverged = 0;
    std::map<std::string, int> codes;
    for (const FrameResult& fr : c.frames) {
      no_tf += fr.state.tf.total.contacting_faces == 0;
      no_pf += fr.state.pf.total.contacting_faces == 0;
      unconverged += !fr.diag.converged;
      bool any = false;
      for (const auto* r : {&fr.state.tf, &fr.state.pf})
        for (const raycontact::Warning& w : r->warnings) ++codes[(r == &fr.state.tf ? "tf:" : "pf:") + w.code], any = true;
      warned += any;
    }
    out << "Frames: " << unconverged << " not converged, " << no_tf << " without TF contact, " << no_pf
        << " without PF contact, " << warned << " with contact warnings";
    const char* sep = " (";
    for (const auto& [code, k] : codes) out << std::exchange(sep, ", ") << code << " in " << k;
    out << (codes.empty() ? "" : ")") << ".\n\n";
  }
  out << "Body weight " << c.body_weight << " N (" << m.body_mass << " kg"
      << (mass_note.empty() ? "" : "; " + mass_note) << ").\n\n";
  out << "Contact: " << m.contact_source << ".\n\n";
  out << "Cycle: " << c.seconds << " s for " << c.frames.size() << " frames ("
      << 1e3 * c.seconds / n << " ms per frame; model build " << build_s << " s; ParaView files "
      << c.output_seconds << " s), " << c.converged << " of " << c.frames.size()
      << " frames converged, " << c.iterations << " iterations, " << c.evaluations
      << " contact evaluations (TF + PF).\n\n";
  out << "Per frame: contact (evaluations and stiffness) " << 1e3 * c.timers.contact / n
      << " ms, ligaments (forces, and the ligament and muscle Jacobian) "
      << 1e3 * c.timers.ligaments / n << " ms, muscle forces " << 1e3 * c.timers.muscles / n
      << " ms, solver (static optimization, linear algebra) " << 1e3 * c.timers.solver / n
      << " ms, frame inputs (kinematics, loads, inverse dynamics) " << 1e3 * c.input_seconds / n
      << " ms.\n";
  for (const auto& note : m.notes) out << "\nModel: " << note << ".";
  if (!m.notes.empty()) out << "\n";
  for (const raycontact::Warning& w : m.warnings) out << "\nWarning [" << w.code << "]: " << w.message << ".";
  if (!m.warnings.empty()) out << "\n\nWarnings: " << m.warnings.size() << "\n";
  if (!extra.empty()) out << "\n" << extra;
}

}  // namespace gait
