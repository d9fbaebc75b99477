#pragma once
#include <cstddef>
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

/// True when `warnings` holds one with `code`.
[[nodiscard]] inline bool has_warning(const std::vector<Warning>& warnings,
                                      const std::string& code) {
  for (const Warning& w : warnings)
    if (w.code == code) return true;
  return false;
}

}  // namespace raycontact
