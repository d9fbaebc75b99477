#pragma once
/// A study's manifest (TOML, read with toml++): the base knee, the cycle's frames, the sample
/// count, seed and sampling, and the varied parameters, each addressed by a target kind and a
/// name pattern, with a distribution. Every error names the manifest's file and line.
///
///   model = "synthetic"          # or "real" (the Lenhart knee; data = "DIR" to override)
///   density = 2.6                # synthetic: triangles/mm^2
///   frames = 101
///   samples = 64
///   seed = 2026
///   sampling = "latin_hypercube" # or "monte_carlo", or "saltelli" (Sobol indices: samples
///                                #   base rows give samples x (parameters + 2) variants)
///
///   [[parameter]]
///   name = "mcl_stiffness"       # its column in the tables
///   target = "ligament"          # ligament | muscle | cartilage | load
///   match = "*MCL*"              # glob over the target's names (cartilage: tf, pf or *)
///   property = "stiffness_scale" # see kProperties
///   distribution = "lognormal"   # uniform (min, max) | normal | lognormal (mean, sd; min, max
///   mean = 0.0                   #   truncate); lognormal: the log's mean and sd
///   sd = 0.2
#include <fnmatch.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include <raycontact/core/error.hpp>

#include "sampler.hpp"

namespace gait::study {

enum class Target { ligament, muscle, cartilage, load };

/// What a parameter changes. Scales multiply (must stay > 0); the reference-strain offset adds
/// to each matched ligament's strain at the model pose (its slack length follows).
enum class Property {
  stiffness_scale,          // ligament: Blankevoort k
  reference_strain_offset,  // ligament: strain at the model pose, + value
  max_force_scale,          // muscle: max isometric force
  modulus_scale,            // cartilage: elastic modulus of both layers
  thickness_scale,          // cartilage: thickness of both layers (every face)
  load_scale                // load: external load and hip/ankle demands of every frame
};

struct PropertyInfo {
  const char* name;
  Target target;
  bool scale;  // multiplicative (> 0)
};
inline constexpr PropertyInfo kProperties[] = {{"stiffness_scale", Target::ligament, true},
                                               {"reference_strain_offset", Target::ligament, false},
                                               {"max_force_scale", Target::muscle, true},
                                               {"modulus_scale", Target::cartilage, true},
                                               {"thickness_scale", Target::cartilage, true},
                                               {"load_scale", Target::load, true}};

inline const char* target_name(Target t) {
  switch (t) {
    case Target::ligament:
      return "ligament";
    case Target::muscle:
      return "muscle";
    case Target::cartilage:
      return "cartilage";
    case Target::load:
      return "load";
  }
  return "?";
}

struct Parameter {
  std::string name;
  Target target = Target::ligament;
  std::string match = "*";
  Property property = Property::stiffness_scale;
  Distribution distribution;
  int line = 0;  // in the manifest, for errors
};

struct Manifest {
  std::string path;
  std::string model = "synthetic";
  std::string data;  // real knee's data folder; empty: the shipped one
  double density = 2.6;
  int frames = 101;
  int samples = 0;
  std::uint64_t seed = 1;
  Sampling sampling = Sampling::latin_hypercube;
  std::vector<Parameter> parameters;
  /// The study's variant count: samples, or samples x (parameters + 2) for a Saltelli design.
  [[nodiscard]] int variants() const {
    return int(variant_count(sampling, std::size_t(samples), parameters.size()));
  }
};

inline bool glob_match(const std::string& pattern, const std::string& name) {
  return fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
}

namespace detail {
[[noreturn]] inline void fail_at(const std::string& path, int line, const std::string& why) {
  throw raycontact::Error(path + ":" + std::to_string(line) + ": " + why);
}
inline int line_of(const toml::node* n, int fallback) {
  return n && n->source().begin.line > 0 ? int(n->source().begin.line) : fallback;
}
}  // namespace detail

/// Reads and checks a manifest on its own (names are checked against a model by
/// check_against_model). Throws Error("FILE:LINE: reason").
inline Manifest read_manifest(const std::string& path) {
  using detail::fail_at;
  using detail::line_of;
  Manifest m;
  m.path = path;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    fail_at(path, int(e.source().begin.line), std::string(e.description()));
  }
  auto number = [&](const toml::table& t, const char* key, double fallback, int line) {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (const auto v = n->value<double>(); v && std::isfinite(*v)) return *v;
    fail_at(path, line_of(n, line), std::string(key) + " must be a finite number");
  };
  auto text = [&](const toml::table& t, const char* key, const std::string& fallback, int line) {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (const auto v = n->value<std::string>()) return *v;
    fail_at(path, line_of(n, line), std::string(key) + " must be a string");
  };
  auto integer = [&](const toml::table& t, const char* key, std::int64_t fallback, int line) {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_integer()) fail_at(path, line_of(n, line), std::string(key) + " must be an integer");
    return *n->value<std::int64_t>();
  };
  static const char* known_top[] = {"model",   "data", "density",  "frames",
                                    "samples", "seed", "sampling", "parameter"};
  for (const auto& [k, v] : root) {
    bool ok = false;
    for (const char* kn : known_top) ok = ok || k.str() == kn;
    if (!ok) fail_at(path, line_of(&v, 1), "unknown key '" + std::string(k.str()) + "'");
  }
  m.model = text(root, "model", m.model, 1);
  if (m.model != "synthetic" && m.model != "real")
    fail_at(path, line_of(root.get("model"), 1),
            "model must be \"synthetic\" or \"real\", not \"" + m.model + "\"");
  m.data = text(root, "data", "", 1);
  m.density = number(root, "density", m.density, 1);
  if (!(m.density > 0 && m.density <= 2000))
    fail_at(path, line_of(root.get("density"), 1), "density must be in (0, 2000] triangles/mm^2");
  const std::int64_t frames = integer(root, "frames", m.frames, 1);
  if (frames < 2 || frames > 100000)
    fail_at(path, line_of(root.get("frames"), 1), "frames must be in [2, 100000]");
  m.frames = int(frames);
  const std::int64_t n = integer(root, "samples", 0, 1);
  if (!root.get("samples")) fail_at(path, 1, "samples is missing");
  if (n <= 0 || n > 10000000)
    fail_at(path, line_of(root.get("samples"), 1),
            "samples must be in [1, 10^7], not " + std::to_string(n));
  m.samples = int(n);
  const std::int64_t seed = integer(root, "seed", 1, 1);
  if (seed < 0) fail_at(path, line_of(root.get("seed"), 1), "seed must be >= 0");
  m.seed = std::uint64_t(seed);
  const std::string how = text(root, "sampling", "latin_hypercube", 1);
  if (how == "latin_hypercube")
    m.sampling = Sampling::latin_hypercube;
  else if (how == "monte_carlo")
    m.sampling = Sampling::monte_carlo;
  else if (how == "saltelli")
    m.sampling = Sampling::saltelli;
  else
    fail_at(path, line_of(root.get("sampling"), 1),
            "sampling must be \"latin_hypercube\", \"monte_carlo\" or \"saltelli\", not \"" +
                how + "\"");
  const toml::array* params = root.get_as<toml::array>("parameter");
  if (!params || params->empty())
    fail_at(path, line_of(root.get("parameter"), 1), "no [[parameter]] to vary");
  for (const toml::node& node : *params) {
    const toml::table* t = node.as_table();
    const int line = line_of(&node, 1);
    if (!t) fail_at(path, line, "a parameter must be a table ([[parameter]])");
    static const char* known[] = {"name", "target", "match", "property", "distribution",
                                  "mean", "sd",     "min",   "max"};
    for (const auto& [k, v] : *t) {
      bool ok = false;
      for (const char* kn : known) ok = ok || k.str() == kn;
      if (!ok) fail_at(path, line_of(&v, line), "unknown key '" + std::string(k.str()) + "'");
    }
    Parameter p;
    p.line = line;
    p.name = text(*t, "name", "", line);
    if (p.name.empty() || p.name.find_first_of(",\"\n\r ") != std::string::npos)
      fail_at(path, line, "a parameter needs a name without commas, quotes or spaces");
    for (const Parameter& q : m.parameters)
      if (q.name == p.name) fail_at(path, line, "parameter name '" + p.name + "' used twice");
    const std::string target = text(*t, "target", "", line);
    const std::string property = text(*t, "property", "", line);
    bool found = false;
    for (const PropertyInfo& info : kProperties)
      if (property == info.name) {
        found = true;
        p.property = Property(&info - kProperties);
        p.target = info.target;
      }
    if (!found)
      fail_at(path, line_of(t->get("property"), line), "unknown property '" + property + "'");
    if (target != target_name(p.target))
      fail_at(path, line_of(t->get("target"), line),
              "property " + property + " needs target = \"" + target_name(p.target) + "\", not \"" +
                  target + "\"");
    p.match = text(*t, "match", "*", line);
    const std::string kind = text(*t, "distribution", "", line);
    Distribution& d = p.distribution;
    const int dl = line_of(t->get("distribution"), line);
    if (kind == "uniform") {
      d.kind = Distribution::uniform;
      if (!t->get("min") || !t->get("max")) fail_at(path, dl, "uniform needs min and max");
    } else if (kind == "normal" || kind == "lognormal") {
      d.kind = kind == "normal" ? Distribution::normal : Distribution::lognormal;
      if (!t->get("mean") || !t->get("sd")) fail_at(path, dl, kind + " needs mean and sd");
    } else {
      fail_at(path, dl, "distribution must be uniform, normal or lognormal, not '" + kind + "'");
    }
    d.mean = number(*t, "mean", 0, line);
    d.sd = number(*t, "sd", 1, line);
    d.min = number(*t, "min", -INFINITY, line);
    d.max = number(*t, "max", INFINITY, line);
    if (!(d.sd > 0)) fail_at(path, line_of(t->get("sd"), line), "sd must be > 0");
    if (!(d.max > d.min)) fail_at(path, line_of(t->get("max"), line), "max must be > min");
    if (d.kind == Distribution::lognormal && d.max <= 0)
      fail_at(path, line_of(t->get("max"), line), "a lognormal is positive: max must be > 0");
    if (d.kind != Distribution::uniform) {  // the truncation must keep some probability
      const auto [lo, hi] = d.probability_range();
      if (!(hi - lo > 1e-9))
        fail_at(path, line_of(t->get("min"), line),
                "the truncation [min, max] keeps no probability of this " + kind);
    }
    m.parameters.push_back(std::move(p));
  }
  return m;
}

}  // namespace gait::study
