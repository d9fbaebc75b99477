#pragma once
/// The spellings of the pressure laws and layer models on every front end (CLI, Python, settings
/// files): one table, so a new law is named in one place.
#include <string>

#include "../core/error.hpp"
#include "pressure_law.hpp"

namespace raycontact {

/// "log" (Eq. 1) or "linear".
[[nodiscard]] inline const char* name_of(PressureLaw law) {
  return law == PressureLaw::linear ? "linear" : "log";
}
/// "lumped" or "two_layer".
[[nodiscard]] inline const char* name_of(LayerModel layers) {
  return layers == LayerModel::two_layer ? "two_layer" : "lumped";
}
/// The law named `name` ("log", also "logarithmic", or "linear"); throws Error naming the choices.
[[nodiscard]] inline PressureLaw pressure_law_named(const std::string& name) {
  if (name == name_of(PressureLaw::logarithmic) || name == "logarithmic")
    return PressureLaw::logarithmic;
  if (name == name_of(PressureLaw::linear)) return PressureLaw::linear;
  throw Error("law must be 'log' or 'linear', not '" + name + "'");
}
/// The layer model named `name` ("lumped" or "two_layer"); throws Error naming the choices.
[[nodiscard]] inline LayerModel layer_model_named(const std::string& name) {
  if (name == name_of(LayerModel::lumped)) return LayerModel::lumped;
  if (name == name_of(LayerModel::two_layer)) return LayerModel::two_layer;
  throw Error("layers must be 'lumped' or 'two_layer', not '" + name + "'");
}

}  // namespace raycontact
