#pragma once
/// `raycontact-gait study collect`: the table, the long curves and the rank-correlation
/// sensitivity.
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

#include "run.hpp"

namespace gait::study {

namespace fs = std::filesystem;

inline double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> o(v.size());
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::sort(o.begin(), o.end(), [&](std::size_t x, std::size_t y) { return v[x] < v[y]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < o.size();) {
      std::size_t j = i;
      while (j + 1 < o.size() && v[o[j + 1]] == v[o[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[o[k]] = 0.5 * double(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += ra[i] / n, mb += rb[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

/// `raycontact-gait study collect`: DIR/table.csv (a row per finished variant: inputs, outputs, status),
/// DIR/curves.csv (variant, then curve.csv's columns, every frame of every finished variant),
/// DIR/sensitivity.csv (Spearman's rho of each input against each output over the converged
/// variants). Returns the variants not finished (missing) for the caller to report.
inline std::vector<std::size_t> collect(const Study& s) {
  std::ofstream table(s.dir + "/table.csv"), curves(s.dir + "/curves.csv");
  std::vector<std::size_t> missing;
  std::vector<std::vector<double>> in, out;  // converged variants
  bool header = false;
  curves << "variant," << kCurveColumns << '\n';
  for (std::size_t i = 0; i < s.variants.values.size(); ++i) {
    const State st = state_of(s, i);
    const std::string d = s.dir + "/runs/" + std::to_string(i);
    if (st == State::missing || !fs::exists(d + "/result.csv")) {
      missing.push_back(i);
      continue;
    }
    std::ifstream r(d + "/result.csv"), c(d + "/curve.csv");
    std::string h, row, line;
    std::getline(r, h);
    std::getline(r, row);
    if (!header) table << h << '\n', header = true;
    table << row << '\n';
    std::getline(c, line);  // header
    while (std::getline(c, line)) curves << i << ',' << line << '\n';
    if (st != State::done) continue;
    const std::vector<std::string> f = split_csv(row);
    const std::size_t np = s.variants.names.size();
    std::vector<double> o;
    for (std::size_t k = 2 + np; k < f.size(); ++k) o.push_back(std::strtod(f[k].c_str(), nullptr));
    in.push_back(s.variants.values[i]);
    out.push_back(std::move(o));
  }
  std::ofstream sens(s.dir + "/sensitivity.csv");
  sens << "input";
  for (const char* o : kOutputs) sens << ',' << o;
  sens << '\n';
  for (std::size_t j = 0; j < s.variants.names.size(); ++j) {
    sens << s.variants.names[j];
    for (std::size_t k = 0; k < std::size(kOutputs); ++k) {
      std::vector<double> a, b;
      for (std::size_t v = 0; v < in.size(); ++v) a.push_back(in[v][j]), b.push_back(out[v][k]);
      sens << ',' << (in.size() >= 3 ? format9(spearman(a, b)) : "nan");
    }
    sens << '\n';
  }
  if (!table || !curves || !sens) throw raycontact::Error(s.dir + ": writing the tables failed");
  return missing;
}

}  // namespace gait::study
