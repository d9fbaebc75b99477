#pragma once
/// The base knee of a study (synthetic or an .osim) and a variant's model: a manifest's
/// parameters matched against the model and applied.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../output.hpp"
#include "../synthetic_model.hpp"
#include "lockstep.hpp"
#include "manifest.hpp"
#ifdef RAYCONTACT_GAIT_OSIM
#include "../real_knee.hpp"
#endif

namespace gait::study {

namespace fs = std::filesystem;

/// The base knee of a study and where its frames come from.
struct Base {
  std::shared_ptr<const Model> model;
  std::function<GaitFrame(double)> frame;  // the base model's frame at % cycle
  std::function<GaitFrame(double, const Coordinates&)> frame_at;  // at a knee state (CycleSettings::source_at)
  SolverOptions options;  // the real knee: its COMAK settings' problem, as raycontact-gait --real-knee
  double frame_dt = 0;    // s between frames (CycleSettings::frame_dt)
};

inline Base make_base(const Manifest& m) {
  Base b;
  if (m.model == "synthetic") {
    auto model = std::make_shared<const Model>(make_synthetic_model(m.density));
    b.model = model;
    b.frame = [model](double pc) { return normative_frame(pc, *model); };
    b.frame_dt = use_synthetic_damping(b.options, m.frames);  // as raycontact-gait's synthetic knee
    return b;
  }
#ifdef RAYCONTACT_GAIT_OSIM
  const std::string dir = m.data.empty() ? std::string(RAYCONTACT_KNEE_DIR) : m.data;
  auto leg = std::make_shared<const Leg>(dir + "/lenhart2015.osim");
  Model built = make_knee_model(*leg);
  if (const auto settings = comak_settings_for(dir)) apply_comak_settings(*settings, built, b.options);
  auto model = std::make_shared<const Model>(std::move(built));
  auto measured = std::make_shared<const MeasuredGait>(read_measured_gait(dir, leg));
  b.frame_dt = measured->frame_dt(m.frames);
  b.model = model;
  // The loads and demands are the base model's inverse dynamics at the variant's knee state.
  b.frame = [measured, model](double pc) { return measured_frame(*measured, *model, pc); };
  b.frame_at = [measured, model](double pc, const Coordinates& knee) {
    return measured_frame(*measured, *model, pc, &knee);
  };
  return b;
#else
  throw raycontact::Error(m.path + ": model = \"real\" needs the gait built with pugixml");
#endif
}

/// Indices of what a parameter addresses: ligaments, muscles, contact pairs (0 TF, 1 PF), or {0}
/// for the load.
inline std::vector<std::size_t> matched(const Model& model, const Parameter& p) {
  std::vector<std::size_t> out;
  switch (p.target) {
    case Target::ligament:
      for (std::size_t i = 0; i < model.ligaments.size(); ++i)
        if (glob_match(p.match, model.ligaments[i].name)) out.push_back(i);
      break;
    case Target::muscle:
      for (std::size_t i = 0; i < model.muscles.size(); ++i)
        if (glob_match(p.match, model.muscles[i].name)) out.push_back(i);
      break;
    case Target::cartilage:
      if (glob_match(p.match, "tf")) out.push_back(0);
      if (glob_match(p.match, "pf")) out.push_back(1);
      break;
    case Target::load:
      out.push_back(0);
      break;
  }
  return out;
}

/// Each matched ligament's strain at the model pose (for the reference-strain offset).
inline double reference_strain(const Model& model, std::size_t ligament) {
  const Ligament& l = model.ligaments[ligament];
  return line_length(model, model.default_posture, Coordinates{}, l.path) / l.law.slack_length - 1;
}

/// Throws Error("MANIFEST:LINE: ...") for a pattern matching nothing or a sampled value that the
/// model cannot take (a scale <= 0; an offset that makes a slack length negative or infinite).
inline void check_against_model(const Manifest& m, const Model& model,
                                const std::vector<std::vector<double>>& values) {
  for (std::size_t j = 0; j < m.parameters.size(); ++j) {
    const Parameter& p = m.parameters[j];
    const std::vector<std::size_t> idx = matched(model, p);
    if (idx.empty())
      detail::fail_at(m.path, p.line,
                      "match '" + p.match + "' matches no " + target_name(p.target) + " of the " +
                          model.name + (p.target == Target::cartilage ? " (tf, pf)" : ""));
    double min_strain = INFINITY;
    if (p.property == Property::reference_strain_offset)
      for (std::size_t i : idx) min_strain = std::min(min_strain, reference_strain(model, i));
    for (std::size_t v = 0; v < values.size(); ++v) {
      const double x = values[v][j];
      const bool scale = kProperties[int(p.property)].scale;
      if (!std::isfinite(x) || (scale && !(x > 0)) || (!scale && !(1 + min_strain + x > 1e-3))) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "variant %zu: %s = %.6g %s", v, p.name.c_str(), x,
                      scale ? "would make a stiffness, force, modulus or thickness <= 0"
                            : "would put a ligament's slack length beyond its length / 0.001");
        detail::fail_at(m.path, p.line, buf);
      }
    }
  }
}

/// A copy of the base model with one variant's values applied; `load_scale` gets the product of
/// the load parameters (1 without any).
inline Model apply(const Model& base, const Manifest& m, const std::vector<double>& values,
                   double& load_scale) {
  Model out = base;
  load_scale = 1;
  for (std::size_t j = 0; j < m.parameters.size(); ++j) {
    const Parameter& p = m.parameters[j];
    const double x = values[j];
    for (std::size_t i : matched(base, p)) switch (p.property) {
        case Property::stiffness_scale:
          out.ligaments[i].law.stiffness *= x;
          break;
        case Property::reference_strain_offset: {
          const double e = reference_strain(out, i);
          out.ligaments[i].law.slack_length *= (1 + e) / (1 + e + x);
          break;
        }
        case Property::max_force_scale:
          out.muscles[i].max_force *= x;
          break;
        case Property::modulus_scale:
        case Property::thickness_scale: {
          raycontact::ContactPair<double>& pair = i == 0 ? out.tf_pair : out.pf_pair;
          for (raycontact::Layer<double>* l : {&pair.casting_layer, &pair.target_layer})
            (p.property == Property::modulus_scale ? l->youngs_modulus : l->thickness) *= x;
          if (p.property == Property::thickness_scale) {
            for (double& h : pair.casting_thickness) h *= x;
            for (double& h : pair.target_thickness) h *= x;
          }
          break;
        }
        case Property::load_scale:
          load_scale *= x;
          break;
      }
  }
  return out;
}

/// The variants table: one row per variant, every sampled value (%.17g: parsed back exactly).

}  // namespace gait::study
