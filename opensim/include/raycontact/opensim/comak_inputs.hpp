#pragma once
/// The inputs of a COMAK run as COMAKTool prepares them (opensim-jam fb77705,
/// COMAKTool::extractKinematicsFromFile): the coordinates file read (rotational columns in degrees
/// turned to radians per its header), resampled linearly at time_step (-1: the file's own times),
/// padded by half its length and low-pass filtered (lowpass_filter_frequency; -1 or <= 0: none),
/// each coordinate's speed and acceleration from the interpolating cubic spline through the
/// processed samples (SimmSpline); the frames are the processed times within [start_time,
/// stop_time] (-1: the file's ends). A model coordinate the file lacks is 0, as COMAK assumes
/// (listed in `missing`). The external loads file is read and bound to the model.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "comak_settings.hpp"
#include "external_loads.hpp"
#include "model.hpp"
#include "signal.hpp"
#include "table.hpp"

namespace raycontact::opensim {

/// Processed coordinates at each frame, in the model's coordinate order (rad or m, s).
struct CoordinateTrajectory {
  std::vector<double> time;
  std::vector<std::vector<double>> q, u, udot;  // [frame][coordinate]
  std::vector<std::string> missing;             // model coordinates the file had no column for
};

/// The column of coordinate `name` in a table: the name itself, or a path ending in
/// `name` or `name/value` (COMAK's rule: /jointset/knee_r/knee_flex_r/value).
inline std::size_t coordinate_column(const Table& t, const std::string& name) {
  for (std::size_t i = 1; i < t.columns.size(); ++i) {
    const std::string& c = t.columns[i];
    if (c == name) return i;
    for (const std::string& tail : {"/" + name, "/" + name + "/value"})
      if (c.size() > tail.size() && c.compare(c.size() - tail.size(), tail.size(), tail) == 0) return i;
  }
  return Table::npos;
}

inline CoordinateTrajectory process_coordinates(const Model& m, const Table& ik, double start_time,
                                                double stop_time, double time_step,
                                                double lowpass_hz) {
  if (ik.rows.size() < 4) throw Error(ik.path + ": fewer than 4 rows of coordinates");
  std::vector<double> t_in;  // increasing: read_table refuses a file whose times do not
  for (const auto& r : ik.rows) t_in.push_back(r[0]);
  const double t0 = start_time == -1 ? t_in.front() : start_time;
  const double t1 = stop_time == -1 ? t_in.back() : stop_time;
  if (!(t1 >= t0) || t0 < t_in.front() - 1e-9 || t1 > t_in.back() + 1e-9)
    throw Error(ik.path + ": the time range [" + std::to_string(t0) + ", " + std::to_string(t1) +
                "] is not within the file's [" + std::to_string(t_in.front()) + ", " +
                std::to_string(t_in.back()) + "]");
  const bool resample = time_step != -1;
  if (resample && !(time_step > 0)) throw Error("time_step " + std::to_string(time_step) + ": must be > 0 or -1");
  std::vector<double> t = resample ? resample_times(t_in.front(), t_in.back(), time_step) : t_in;
  const bool filter = lowpass_hz > 0;
  const std::size_t pad = filter ? t.size() / 2 : 0;
  const double dt = t[1] - t[0];
  if (filter) {
    if (!resample)
      for (std::size_t i = 0; i + 1 < t.size(); ++i)
        if (std::abs(t[i + 1] - t[i] - dt) > 1e-6 * dt)
          throw Error(ik.path + ": the low-pass filter needs uniform samples (set time_step)");
    std::vector<double> tp;
    for (std::size_t i = pad; i > 0; --i) tp.push_back(t.front() - double(i) * dt);
    tp.insert(tp.end(), t.begin(), t.end());
    for (std::size_t i = 1; i <= pad; ++i) tp.push_back(t.back() + double(i) * dt);
    t = std::move(tp);
  }
  CoordinateTrajectory out;
  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 - 1e-9 && t[i] <= t1 + 1e-9) frames.push_back(i), out.time.push_back(t[i]);
  if (frames.empty()) throw Error(ik.path + ": no frame in [" + std::to_string(t0) + ", " + std::to_string(t1) + "]");
  const std::size_t nc = m.coordinates.size();
  out.q.assign(frames.size(), std::vector<double>(nc, 0.0));
  out.u = out.udot = out.q;
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t col = coordinate_column(ik, m.coordinates[c].name);
    if (col == Table::npos) {
      out.missing.push_back(m.coordinates[c].name);
      continue;
    }
    // In radians first, then resampled: COMAK's order (convertDegreesToRadians, resampleLinear).
    std::vector<double> y;
    for (const auto& r : ik.rows) y.push_back(m.coordinates[c].from_motion(r[col], ik.in_degrees));
    if (resample) y = interpolate_linear(t_in, y, std::vector<double>(t.begin() + long(pad), t.end() - long(pad)));
    if (filter) y = lowpass_iir(pad_reflected(y, pad), dt, lowpass_hz);
    const CubicSpline s(t, y);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      out.q[k][c] = y[frames[k]];
      out.u[k][c] = s(t[frames[k]], 1);
      out.udot[k][c] = s(t[frames[k]], 2);
    }
  }
  return out;
}

/// A COMAK run's inputs from its settings: the model, the processed coordinates, the external loads.
struct ComakInputs {
  Model model;
  Table coordinates_file;
  CoordinateTrajectory motion;
  std::optional<ExternalLoads> loads;
};

/// The inputs of settings `s` on `model` (one already read: the settings' model_file, or a caller's
/// copy of it).
inline ComakInputs read_comak_inputs(const ComakSettings& s, Model model) {
  if (s.coordinates_file.empty()) throw Error(s.path + ": no coordinates_file");
  ComakInputs in{std::move(model), read_table(s.coordinates_file), {}, std::nullopt};
  in.motion = process_coordinates(in.model, in.coordinates_file, s.start_time, s.stop_time,
                                  s.time_step, s.lowpass_filter_frequency);
  if (!s.external_loads_file.empty()) in.loads = read_external_loads(s.external_loads_file, in.model);
  return in;
}

inline ComakInputs read_comak_inputs(const ComakSettings& s) {
  if (s.model_file.empty()) throw Error(s.path + ": no model_file");
  return read_comak_inputs(s, read_model(s.model_file));
}

}  // namespace raycontact::opensim
