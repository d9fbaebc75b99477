#pragma once
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace raycontact {

/// A documented, counted warning that a script can read: a stable `code` (the list is in
/// contact/plausibility.hpp and tests/BAD_INPUT.md), the human message, and how many faces (or
/// items) it concerns. Warnings never change a result; they say when it is probably wrong.
struct Warning {
  std::string code;     // e.g. "mesh_units", "normals_flipped", "beyond_thickness"
  std::string message;  // one line, naming the input and what to check
  std::size_t count = 1;
};

/// `v` with `digits` significant digits (as %g): how warnings and errors print a measured value.
[[nodiscard]] inline std::string short_number(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

/// True when `warnings` holds one with `code`.
[[nodiscard]] inline bool has_warning(const std::vector<Warning>& warnings,
                                      const std::string& code) {
  for (const Warning& w : warnings)
    if (w.code == code) return true;
  return false;
}

}  // namespace raycontact
