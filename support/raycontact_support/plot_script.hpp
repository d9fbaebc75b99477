#pragma once
// Runs a plotting script of an application (apps/) or the harness (bench/) with the Python found
// at configure time (cmake/RaycontactPython.cmake, target raycontact_support), or RAYCONTACT_PYTHON
// when set; says exactly what to do when there is none or the script fails. The programs' CSV output never depends on it.
#include <cstdlib>
#include <string>

#ifndef RAYCONTACT_PLOT_PYTHON
#define RAYCONTACT_PLOT_PYTHON ""
#endif

namespace raycontact::support {

/// Runs `python script out_dir`; returns "" on success, else the message to print.
inline std::string run_plot_script(const std::string& script, const std::string& out_dir) {
  const char* env = std::getenv("RAYCONTACT_PYTHON");
  const std::string py = env && *env ? env : RAYCONTACT_PLOT_PYTHON;
  if (py.empty())
    return "plots not written: no Python 3 with matplotlib was found when CMake configured this "
           "build; "
           "apt-get install python3-matplotlib and re-run cmake, or set "
           "RAYCONTACT_PYTHON=/path/to/python3 "
           "(the CSV files are complete)";
  const std::string cmd = "\"" + py + "\" \"" + script + "\" \"" + out_dir + "\"";
  if (std::system(cmd.c_str()) != 0)
    return "plots not written: " + cmd + " failed (does " + py +
           " have matplotlib? set RAYCONTACT_PYTHON to one that does); the CSV files are complete";
  return "";
}

}  // namespace raycontact::support
