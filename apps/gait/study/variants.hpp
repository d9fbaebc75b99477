#pragma once
/// The variants table (sampled once at plan time, variants.csv) and an opened study folder.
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

#include "base.hpp"

namespace gait::study {

namespace fs = std::filesystem;

struct Variants {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
};

inline std::string format17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

/// A file's bytes ("" when it cannot be read).
inline std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_variants(const std::string& path, const Variants& v) {
  std::ofstream out(path);
  out << "variant";
  for (const auto& n : v.names) out << ',' << n;
  out << '\n';
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    out << i;
    for (double x : v.values[i]) out << ',' << format17(x);
    out << '\n';
  }
  if (!out) throw raycontact::Error(path + ": write failed");
}

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  std::string x;
  while (std::getline(s, x, ',')) f.push_back(x);
  return f;
}

inline Variants read_variants(const std::string& path, const Manifest& m) {
  std::ifstream in(path);
  if (!in) throw raycontact::Error(path + ": cannot open (run `raycontact-gait study plan` first)");
  Variants v;
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv(line);
  if (head.empty() || head[0] != "variant" || head.size() != m.parameters.size() + 1)
    throw raycontact::Error(path + ": header does not match the study's manifest");
  v.names.assign(head.begin() + 1, head.end());
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != head.size() || f[0] != std::to_string(v.values.size()))
      throw raycontact::Error(path + ":" + std::to_string(row) + ": malformed row");
    std::vector<double> x;
    for (std::size_t k = 1; k < f.size(); ++k) {
      char* end = nullptr;
      x.push_back(std::strtod(f[k].c_str(), &end));
      if (end == f[k].c_str() || *end || !std::isfinite(x.back()))
        throw raycontact::Error(path + ":" + std::to_string(row) + ": not a finite number");
    }
    v.values.push_back(std::move(x));
  }
  if (int(v.values.size()) != m.variants())
    throw raycontact::Error(path + ": " + std::to_string(v.values.size()) +
                            " variants, the manifest says " + std::to_string(m.variants()));
  return v;
}

/// A study folder: its manifest copy and variants.
struct Study {
  std::string dir;
  Manifest manifest;
  Variants variants;
};

inline Study open_study(const std::string& dir) {
  Study s;
  s.dir = dir;
  s.manifest = read_manifest(dir + "/manifest.toml");
  s.variants = read_variants(dir + "/variants.csv", s.manifest);
  return s;
}

/// Minutes as Slurm's HH:MM.

}  // namespace gait::study
