#pragma once
/// Joint mechanics as OpenSim JAM's JointMechanicsTool writes them to HDF5 (the layout of the .h5
/// files JAM's analysis code reads: jam-resources' matlab/analysis/jam_analysis.m and its test
/// data test/jam_analysis/data/*/walking.h5, written by JAM for the smith2019 model):
///
///   /time                                                     (N)    s
///   /MODEL/coordinateset/COORD/value                           (N)    deg (rotational) or m
///   /MODEL/forceset/Smith2018ArticularContactForce/FORCE/MESH/total_contact_area          (N)
///        .../total_{mean,max}_{pressure,proximity}                                        (N)
///        .../total_{center_of_pressure,center_of_proximity,contact_force,contact_moment}  (N, 3)
///        .../regional_{contact_area,mean_*,max_*}                                         (N, 6)
///        .../regional_{center_of_*,contact_force,contact_moment}/0 .. /5                  (N, 3)
///   /MODEL/forceset/Blankevoort1991Ligament/LIG/{length,lengthening_speed,strain,strain_rate,
///                                               spring_force,damping_force,total_force,
///                                               potential_energy} (N)
///   /MODEL/forceset/Muscle/MUSCLE/length (N) [, activation, actuation (N): from a states file]
///   /comak/{time,converged,iterations,max_udot_error | max_residual_N}  (COMAK runs, per frame)
///   /States/_jointset_J_C_value, /States/_forceset_M_activation, ...      (JamH5Options::model)
///
/// Doubles, row-major (time first: h5py reads (N, 3); MATLAB's h5read transposes, as JAM's).
/// MODEL is the model's name (JAM's files: "smith2019"; jam_analysis.m's current code looks for
/// "model": JamH5Options::model_group names it). Both meshes of a contact carry totals and regions
/// (JAM's file has the casting mesh's regions only); moments are JAM 2021's c x F. SI units.
/// Needs HDF5 (Debian libhdf5-dev: target raycontact::opensim_h5, defined when CMake finds it).
#include <algorithm>
#include <string>
#include <vector>

#include <hdf5.h>

#include <raycontact/core/error.hpp>
#include <raycontact/core/constants.hpp>

#include "joint_mechanics.hpp"

namespace raycontact::opensim {

/// A new HDF5 file (an existing one is replaced) of double datasets; groups are made on demand.
class H5Writer {
 public:
  explicit H5Writer(const std::string& path) : path_(path) {
    H5E_auto2_t handler = nullptr;
    void* data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our Error says it, not HDF5's stack print
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Eset_auto2(H5E_DEFAULT, handler, data);
    if (file_ < 0) throw Error(path + ": cannot create the HDF5 file (does its folder exist?)");
    links_ = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(links_, 1);
  }
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer() {
    if (links_ >= 0) H5Pclose(links_);
    if (file_ >= 0) H5Fclose(file_);
  }

  /// A dataset of rows x cols doubles (cols 0: one dimension), row-major.
  void write(const std::string& name, const double* data, std::size_t rows, std::size_t cols = 0) {
    const hsize_t dims[2] = {hsize_t(rows), hsize_t(cols)};
    const hid_t space = H5Screate_simple(cols ? 2 : 1, dims, nullptr);
    const hid_t set = H5Dcreate2(file_, name.c_str(), H5T_IEEE_F64LE, space, links_, H5P_DEFAULT,
                                 H5P_DEFAULT);
    const herr_t status =
        set >= 0 && rows > 0 ? H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data)
                             : herr_t(set >= 0 ? 0 : -1);
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
    if (status < 0) throw Error(path_ + ": cannot write the dataset " + name);
  }
  void write(const std::string& name, const std::vector<double>& v) {
    write(name, v.data(), v.size());
  }

  /// Flushes and closes; throws where HDF5 reports a failure (a full disk).
  void close() {
    if (links_ >= 0) H5Pclose(links_), links_ = -1;
    if (file_ >= 0) {
      const herr_t status = H5Fclose(file_);
      file_ = -1;
      if (status < 0) throw Error(path_ + ": closing the HDF5 file failed");
    }
  }

 private:
  std::string path_;
  hid_t file_ = -1, links_ = -1;
};

struct JamH5Options {
  std::string model_group;  // empty: the model's name (JAM's files)
  /// With both: /States as JointMechanicsTool writes it with h5_states_data (opensim-jam fb77705,
  /// H5FileAdapter::writeStatesDataSet: one dataset per state, its path's '/' as '_'): every
  /// coordinate's value (/jointset/J/C/value, rad or m) as posed, then the motion's other state
  /// columns (speeds, activations: paths starting with '/') at the frames' rows. JAM records every
  /// state of its model; states the motion does not carry (fibre lengths) are not written.
  const Model* model = nullptr;
  const Table* motion = nullptr;
};

/// COMAK's per-frame convergence, /comak in JAM's files (time, converged, iterations,
/// max_udot_error there). A solver that measures convergence otherwise fills max_residual instead
/// (written as /comak/max_residual_N), never a quantity under another's name.
struct ComakConvergence {
  std::vector<double> time, converged, iterations, max_udot_error, max_residual;
};

namespace detail {

inline void write_stats(H5Writer& h5, const std::string& g, const std::vector<JamStats>& total,
                        const std::vector<std::array<JamStats, 6>>& regional) {
  const std::size_t n = total.size();
  using Scalar = double JamStats::*;
  using Vector = Eigen::Vector3d JamStats::*;
  const std::pair<const char*, Scalar> scalars[] = {
      {"contact_area", &JamStats::contact_area},   {"mean_proximity", &JamStats::mean_proximity},
      {"max_proximity", &JamStats::max_proximity}, {"mean_pressure", &JamStats::mean_pressure},
      {"max_pressure", &JamStats::max_pressure}};
  const std::pair<const char*, Vector> vectors[] = {
      {"center_of_proximity", &JamStats::center_of_proximity},
      {"center_of_pressure", &JamStats::center_of_pressure},
      {"contact_force", &JamStats::contact_force},
      {"contact_moment", &JamStats::contact_moment}};
  std::vector<double> buf;
  for (const auto& [name, field] : scalars) {
    buf.clear();
    for (const JamStats& s : total) buf.push_back(s.*field);
    h5.write(g + "/total_" + name, buf);
    buf.clear();
    for (const auto& r : regional)
      for (const JamStats& s : r) buf.push_back(s.*field);
    h5.write(g + "/regional_" + name, buf.data(), n, 6);
  }
  for (const auto& [name, field] : vectors) {
    buf.clear();
    for (const JamStats& s : total) buf.insert(buf.end(), {(s.*field).x(), (s.*field).y(), (s.*field).z()});
    h5.write(g + "/total_" + name, buf.data(), n, 3);
    for (std::size_t j = 0; j < 6; ++j) {
      buf.clear();
      for (const auto& r : regional) {
        const Eigen::Vector3d& v = r[j].*field;
        buf.insert(buf.end(), {v.x(), v.y(), v.z()});
      }
      h5.write(g + "/regional_" + name + "/" + std::to_string(j), buf.data(), n, 3);
    }
  }
}

}  // namespace detail

/// Writes `jm` in JointMechanicsTool's layout (above); `comak` adds the /comak group. Throws Error
/// where the file cannot be written.
inline void write_jam_h5(const std::string& path, const JointMechanics& jm,
                         const JamH5Options& o = {}, const ComakConvergence* comak = nullptr) {
  H5Writer h5(path);
  const std::string model = "/" + (o.model_group.empty() ? jm.model_name : o.model_group);
  if (model == "/") throw Error(path + ": the model has no name to group its results under");
  h5.write("/time", jm.time);
  const std::size_t n = jm.time.size();
  std::vector<double> buf(n);
  for (std::size_t c = 0; c < jm.coordinate_names.size(); ++c) {
    const double scale = jm.coordinate_rotational[c] ? 180 / pi<double> : 1.0;
    for (std::size_t k = 0; k < n; ++k) buf[k] = jm.coordinates[k][c] * scale;
    h5.write(model + "/coordinateset/" + jm.coordinate_names[c] + "/value", buf);
  }
  if (o.model && o.motion) {
    const auto flat = [](std::string label) {
      std::replace(label.begin(), label.end(), '/', '_');
      return label;
    };
    std::vector<std::string> written;
    for (std::size_t c = 0; c < jm.coordinate_names.size(); ++c) {
      const Coordinate& co = o.model->coordinates[c];
      if (co.joint < 0) continue;  // no joint moves it: no state of OpenSim's
      const std::string state = o.model->coordinate_path(co) + "/value";
      for (std::size_t k = 0; k < n; ++k) buf[k] = jm.coordinates[k][c];
      h5.write("/States/" + flat(state), buf);
      written.push_back(state);
    }
    for (std::size_t c = 1; c < o.motion->columns.size(); ++c) {
      const std::string& label = o.motion->columns[c];
      if (label.empty() || label[0] != '/' ||
          std::find(written.begin(), written.end(), label) != written.end())
        continue;
      for (std::size_t k = 0; k < n; ++k) buf[k] = o.motion->rows[jm.row[k]][c];
      h5.write("/States/" + flat(label), buf);
    }
  }
  const std::string forces = model + "/forceset";
  for (const ContactSeries& s : jm.contacts) {
    const std::string g = forces + "/Smith2018ArticularContactForce/" + s.definition.force + "/";
    detail::write_stats(h5, g + s.definition.casting_mesh, s.casting, s.casting_regional);
    if (jm.target_side)
      detail::write_stats(h5, g + s.definition.target_mesh, s.target, s.target_regional);
  }
  for (const LigamentSeries& l : jm.ligaments) {
    const std::string g = forces + "/Blankevoort1991Ligament/" + l.name + "/";
    h5.write(g + "length", l.length);
    h5.write(g + "lengthening_speed", l.lengthening_speed);
    h5.write(g + "strain", l.strain);
    h5.write(g + "strain_rate", l.strain_rate);
    h5.write(g + "spring_force", l.spring_force);
    h5.write(g + "damping_force", l.damping_force);
    h5.write(g + "total_force", l.total_force);
    h5.write(g + "potential_energy", l.potential_energy);
  }
  for (const MuscleSeries& mu : jm.muscles) {
    const std::string g = forces + "/Muscle/" + mu.name + "/";
    h5.write(g + "length", mu.length);
    if (mu.activation.empty()) continue;
    h5.write(g + "activation", mu.activation);
    h5.write(g + "actuation", mu.actuation);
  }
  if (comak) {
    h5.write("/comak/time", comak->time);
    h5.write("/comak/converged", comak->converged);
    h5.write("/comak/iterations", comak->iterations);
    if (!comak->max_udot_error.empty()) h5.write("/comak/max_udot_error", comak->max_udot_error);
    if (!comak->max_residual.empty()) h5.write("/comak/max_residual_N", comak->max_residual);
  }
  h5.close();
}

}  // namespace raycontact::opensim
