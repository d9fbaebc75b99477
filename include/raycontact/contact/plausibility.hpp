#pragma once
// The library's one set of plausibility checks, run by make_contact_pair and evaluate (CPU and
// GPU) and read by the CLI, Python and joint-mechanics alike. Each check gives a Warning with a
// stable code (tests/BAD_INPUT.md lists them):
//   mesh_units        a mesh's size is implausible for a joint (unit guessed: mesh/unit_check.hpp)
//   layer_units       a layer's thickness or modulus is implausible (mm given as m, MPa as Pa)
//   window_units      the depth window reaches beyond 5 cm
//   normals_flipped   most faces with a hit face the same way as the target face they hit
//   beyond_thickness  faces overlap deeper than the layer thickness (d >= h)
//   log_extrapolated  faces on the log law's linear continuation (d > log_limit h)
// Refusals (Error) stay where they were: validate() for impossible parameters, check_pose for a
// pose that is not a proper rotation (mirror, non-orthonormal, NaN).
#include <string>
#include <vector>

#include "../core/warning.hpp"
#include "../mesh/unit_check.hpp"
#include "layer.hpp"
#include "summary.hpp"

namespace raycontact {

/// Plausible cartilage (or implant liner) thickness, m, and Young's modulus, Pa: outside these
/// a value is most likely in the wrong unit (3 for 3 mm in metres, 10 for 10 MPa in Pa).
inline constexpr double kLayerThicknessMin = 1e-4, kLayerThicknessMax = 0.02;
inline constexpr double kLayerModulusMin = 1e4, kLayerModulusMax = 1e10;
/// A depth window reaching further than this (m) is most likely millimetres given as metres.
inline constexpr double kWindowMax = 0.05;

/// "layer_units" warnings of one layer (`name`: e.g. "casting layer").
template <class T>
void append_layer_warnings(const Layer<T>& l, const std::string& name,
                           std::vector<Warning>& out) {
  const double h = double(l.thickness), e = double(l.youngs_modulus);
  if (h > kLayerThicknessMax)
    out.push_back({"layer_units",
                   name + ": thickness " + short_number(h) +
                       " m is implausible for cartilage (over 2 cm): millimetres given as "
                       "metres? (3 mm is 0.003)",
                   1});
  else if (h < kLayerThicknessMin)
    out.push_back({"layer_units",
                   name + ": thickness " + short_number(h) +
                       " m is implausible for cartilage (under 0.1 mm)",
                   1});
  if (e < kLayerModulusMin)
    out.push_back({"layer_units",
                   name + ": Young's modulus " + short_number(e) +
                       " Pa is implausible (under 10 kPa): MPa given as Pa? (10 MPa is 10e6)",
                   1});
  else if (e > kLayerModulusMax)
    out.push_back({"layer_units",
                   name + ": Young's modulus " + short_number(e) +
                       " Pa is implausible for a contact layer (over 10 GPa)",
                   1});
}

/// The input checks of a ContactPair: both meshes' size, both layers, the per-face thickness and
/// the depth window. make_contact_pair stores them in pair.warnings.
template <class Pair>
[[nodiscard]] std::vector<Warning> pair_warnings(const Pair& pair) {
  std::vector<Warning> out;
  if (auto w = mesh_unit_warning(pair.casting, "casting mesh")) out.push_back(*w);
  if (auto w = mesh_unit_warning(pair.target, "target mesh")) out.push_back(*w);
  append_layer_warnings(pair.casting_layer, "casting layer", out);
  append_layer_warnings(pair.target_layer, "target layer", out);
  for (const auto& [h, name] : {std::pair{&pair.casting_thickness, "casting thickness"},
                                std::pair{&pair.target_thickness, "target thickness"}}) {
    std::size_t over = 0;
    double worst = 0;
    for (auto x : *h)
      if (double(x) > kLayerThicknessMax) ++over, worst = std::max(worst, double(x));
    if (over)
      out.push_back({"layer_units",
                     std::string(name) + ": " + std::to_string(over) +
                         " faces thicker than 2 cm (up to " + short_number(worst) +
                         " m): millimetres given as metres?",
                     over});
  }
  const double reach =
      std::max(std::abs(double(pair.config.max_proximity)), std::abs(double(pair.config.min_proximity)));
  if (reach > kWindowMax)
    out.push_back({"window_units",
                   "depth window [" + short_number(double(pair.config.min_proximity)) +
                       ", " + short_number(double(pair.config.max_proximity)) +
                       "] m reaches beyond 5 cm: millimetres given as metres?",
                   1});
  return out;
}

/// The evaluation's warnings from its counters, appended to `report.warnings` after the pair's
/// own (`pair_warnings`): what every back end runs once its report is summed.
template <class T>
void finish_report_warnings(const std::vector<Warning>& pair_warnings, ContactReport<T>& report) {
  report.warnings.insert(report.warnings.begin(), pair_warnings.begin(), pair_warnings.end());
  const ContactSummary<T>& t = report.total;
  if (t.faces_beyond_thickness)
    report.warnings.push_back(
        {"beyond_thickness",
         std::to_string(t.faces_beyond_thickness) +
             " faces overlap deeper than the layer thickness (d >= h): the pose or the "
             "thickness is probably wrong",
         t.faces_beyond_thickness});
  if (t.faces_extrapolated)
    report.warnings.push_back(
        {"log_extrapolated",
         std::to_string(t.faces_extrapolated) +
             " faces on the log law's linear continuation (d > log_limit h)",
         t.faces_extrapolated});
  const std::size_t away = report.faces_facing_away;
  if (away > 0 && 2 * away > report.faces_with_hit)
    report.warnings.push_back(
        {"normals_flipped",
         "the normals of " + std::to_string(away) + " of " +
             std::to_string(report.faces_with_hit) +
             " casting faces with a hit point the same way as the target faces they hit: one mesh "
             "is probably flipped (both need outward normals, facing each other)",
         away});
}

}  // namespace raycontact
