#pragma once
/// OpenSim .mot / .sto tables (inverse kinematics, inverse dynamics, ground reactions, forward
/// simulation states): a header up to "endheader" (key=value lines; inDegrees is read as OpenSim
/// 4.5's STOFileAdapter reads a metadata line: key and value trimmed of spaces and tabs; the value
/// yes or no in any case, anything else an Error; no inDegrees line: radians, as OpenSim's tools
/// assume when the key is absent, recorded in in_degrees_given), one line of column
/// names starting with "time", rows of numbers. Throws raycontact::Error naming the file and line
/// on a missing file, a missing header, a short row, a non-finite value or a time that does not
/// increase.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <raycontact/core/error.hpp>

namespace raycontact::opensim {

/// A numeric table from an OpenSim .mot/.sto file: header up to "endheader", a line of column
/// names, rows of numbers. Angles stay as written (see in_degrees).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  bool in_degrees = false;
  bool in_degrees_given = false;  // the header had an inDegrees line
  std::string path;

  static constexpr std::size_t npos = std::size_t(-1);
  /// Index of the column `name`, or npos.
  [[nodiscard]] std::size_t find(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    return npos;
  }
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const std::size_t i = find(name);
    if (i == npos) throw Error(path + ": no column '" + name + "'");
    return i;
  }
  [[nodiscard]] double t0() const { return rows.front()[0]; }
  [[nodiscard]] double t1() const { return rows.back()[0]; }
  /// Linear interpolation of column `c` at time `t` (column 0), clamped to the table's range.
  [[nodiscard]] double at(std::size_t c, double t) const {
    if (t <= rows.front()[0]) return rows.front()[c];
    if (t >= rows.back()[0]) return rows.back()[c];
    const auto it =
        std::lower_bound(rows.begin(), rows.end(), t,
                         [](const std::vector<double>& r, double x) { return r[0] < x; });
    const auto i = std::size_t(it - rows.begin());  // first row with time >= t, i >= 1
    const double w = (t - rows[i - 1][0]) / (rows[i][0] - rows[i - 1][0]);
    return (1 - w) * rows[i - 1][c] + w * rows[i][c];
  }
};

inline Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open (missing file?)");
  Table t;
  t.path = path;
  std::string line;
  int lineno = 0;
  bool header_done = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) {
      auto trim = [](std::string x) {
        const std::size_t a = x.find_first_not_of(" \t\r"), b = x.find_last_not_of(" \t\r");
        return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
      };
      if (trim(line.substr(0, eq)) == "inDegrees") {
        std::string v = trim(line.substr(eq + 1));
        for (char& ch : v) ch = char(std::tolower(static_cast<unsigned char>(ch)));
        if (v != "yes" && v != "no")
          throw Error(path + ":" + std::to_string(lineno) + ": inDegrees must be yes or no, not '" +
                      trim(line.substr(eq + 1)) + "'");
        t.in_degrees = v == "yes";
        t.in_degrees_given = true;
      }
    }
    if (line.rfind("endheader", 0) == 0) {
      header_done = true;
      break;
    }
  }
  if (!header_done) throw Error(path + ": no 'endheader' line (not an OpenSim .mot/.sto file)");
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    std::string w;
    while (s >> w) t.columns.push_back(w);
    break;
  }
  if (t.columns.empty() || t.columns[0] != "time")
    throw Error(path + ": the column line must start with 'time'");
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    const char* p = line.c_str();
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (!*p) break;
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v))
        throw Error(path + ":" + std::to_string(lineno) + ": not a finite number near '" +
                    std::string(p).substr(0, 16) + "'");
      row.push_back(v);
      p = end;
    }
    if (row.size() != t.columns.size())
      throw Error(path + ":" + std::to_string(lineno) + ": " + std::to_string(row.size()) +
                  " values for " + std::to_string(t.columns.size()) + " columns (truncated?)");
    if (!t.rows.empty() && !(row[0] > t.rows.back()[0]))
      throw Error(path + ":" + std::to_string(lineno) + ": time does not increase");
    t.rows.push_back(std::move(row));
  }
  if (t.rows.size() < 2) throw Error(path + ": fewer than two rows of data");
  return t;
}

}  // namespace raycontact::opensim
