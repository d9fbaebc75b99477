#pragma once
/// `raycontact-gait study collect`: the table, the long curves and the sensitivity
/// (sensitivity.hpp).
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
#include "sensitivity.hpp"

namespace gait::study {

namespace fs = std::filesystem;

/// `raycontact-gait study collect`: DIR/table.csv (a row per finished variant: inputs, outputs, status),
/// DIR/curves.csv (variant, then curve.csv's columns, every frame of every finished variant),
/// DIR/sensitivity.csv (a row per input and output: the converged variants used, Spearman's rho,
/// the PRCC with its bootstrap 95 % interval and, for a Saltelli design, the first-order and
/// total Sobol indices with theirs; NaN where not defined). Returns the variants not finished
/// (missing) for the caller to report; `warnings` receives few_variants when the coefficients
/// rest on fewer than kVariantsPerInput converged variants (or base rows) per input.
inline std::vector<std::size_t> collect(const Study& s, std::vector<std::string>* warnings = nullptr) {
  std::ofstream table(s.dir + "/table.csv"), curves(s.dir + "/curves.csv");
  std::vector<std::size_t> missing;
  const std::size_t nv = s.variants.values.size(), np = s.variants.names.size();
  std::vector<std::vector<double>> outputs(nv);  // converged variants' outputs; empty otherwise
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
    for (std::size_t k = 2 + np; k < f.size(); ++k)
      outputs[i].push_back(std::strtod(f[k].c_str(), nullptr));
    if (outputs[i].size() != std::size(kOutputs)) outputs[i].clear();
  }
  const std::size_t no = std::size(kOutputs);
  const bool saltelli = s.manifest.sampling == Sampling::saltelli;
  const std::size_t base = saltelli ? nv / (np + 2) : nv;  // Saltelli: rows of A (and of B)
  // Rank coefficients over the independent samples (Saltelli: the rows of A and B).
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < (saltelli ? 2 * base : nv); ++i)
    if (!outputs[i].empty()) used.push_back(i);
  Eigen::MatrixXd x(Eigen::Index(used.size()), Eigen::Index(np)), y(Eigen::Index(used.size()), Eigen::Index(no));
  for (std::size_t r = 0; r < used.size(); ++r)
    for (std::size_t j = 0; j < np; ++j) x(Eigen::Index(r), Eigen::Index(j)) = s.variants.values[used[r]][j];
  for (std::size_t r = 0; r < used.size(); ++r)
    for (std::size_t o = 0; o < no; ++o) y(Eigen::Index(r), Eigen::Index(o)) = outputs[used[r]][o];
  const std::vector<std::vector<Estimate>> pr = prcc_estimates(x, y, s.manifest.seed);
  // Sobol indices over the base rows whose A, B and every AB_i converged.
  std::vector<SobolIndices> sob(no);
  std::size_t sobol_rows = 0;
  if (saltelli) {
    std::vector<std::size_t> rows;
    for (std::size_t r = 0; r < base; ++r) {
      bool ok = !outputs[r].empty() && !outputs[base + r].empty();
      for (std::size_t i = 0; i < np && ok; ++i) ok = !outputs[(2 + i) * base + r].empty();
      if (ok) rows.push_back(r);
    }
    sobol_rows = rows.size();
    for (std::size_t o = 0; o < no; ++o) {
      std::vector<double> fa, fb;
      std::vector<std::vector<double>> fab(np);
      for (std::size_t r : rows) {
        fa.push_back(outputs[r][o]), fb.push_back(outputs[base + r][o]);
        for (std::size_t i = 0; i < np; ++i) fab[i].push_back(outputs[(2 + i) * base + r][o]);
      }
      sob[o] = sobol(fa, fb, fab, s.manifest.seed);
    }
  }
  const auto few = [&](std::size_t n, const char* what) {
    if (warnings && n < kVariantsPerInput * np)
      warnings->push_back("few_variants: " + std::string(what) + " rest on " + std::to_string(n) +
                          " for " + std::to_string(np) + " inputs (fewer than " +
                          std::to_string(kVariantsPerInput) + " per input): read them as a sketch");
  };
  few(used.size(), "the rank coefficients (Spearman, PRCC)");
  if (saltelli) few(sobol_rows, "the Sobol indices' base rows");
  std::ofstream sens(s.dir + "/sensitivity.csv");
  sens << "input,output,n,spearman,prcc,prcc_low,prcc_high,sobol_first,sobol_first_low,"
          "sobol_first_high,sobol_total,sobol_total_low,sobol_total_high\n";
  for (std::size_t j = 0; j < np; ++j)
    for (std::size_t o = 0; o < no; ++o) {
      std::vector<double> a(used.size()), b(used.size());
      for (std::size_t r = 0; r < used.size(); ++r)
        a[r] = x(Eigen::Index(r), Eigen::Index(j)), b[r] = y(Eigen::Index(r), Eigen::Index(o));
      const auto f = format9;
      const Estimate& p = pr[j][o];
      const Estimate s1 = saltelli ? sob[o].first[j] : Estimate{};
      const Estimate st = saltelli ? sob[o].total[j] : Estimate{};
      sens << s.variants.names[j] << ',' << kOutputs[o] << ',' << used.size() << ','
           << f(used.size() >= 3 ? spearman(a, b) : std::nan("")) << ',' << f(p.value) << ','
           << f(p.low) << ',' << f(p.high) << ',' << f(s1.value) << ',' << f(s1.low) << ','
           << f(s1.high) << ',' << f(st.value) << ',' << f(st.low) << ',' << f(st.high) << '\n';
    }
  if (!table || !curves || !sens) throw raycontact::Error(s.dir + ": writing the tables failed");
  return missing;
}

}  // namespace gait::study
