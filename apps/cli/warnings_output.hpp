#pragma once
// How the `raycontact` commands print warnings: on stderr (the results stay on stdout), one line
// each, `raycontact: warning [CODE]: message`, so a script can match the code; with --strict any
// warning makes the exit status 3 (the results are printed first).
#include <cstdio>
#include <vector>

#include <raycontact/core/warning.hpp>

namespace raycontact::cli {

/// Prints `warnings`; returns the exit status (3 when `strict` and there is any, else 0).
inline int report_warnings(const std::vector<Warning>& warnings, bool strict) {
  for (const Warning& w : warnings)
    std::fprintf(stderr, "raycontact: warning [%s]: %s\n", w.code.c_str(), w.message.c_str());
  if (strict && !warnings.empty()) {
    std::fprintf(stderr, "raycontact: --strict: %zu warning%s, exit status 3\n", warnings.size(),
                 warnings.size() == 1 ? "" : "s");
    return 3;
  }
  return 0;
}

}  // namespace raycontact::cli
