#pragma once
/// `raycontact-gait study plan`: the study folder and its cluster scripts.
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

#include "variants.hpp"

namespace gait::study {

namespace fs = std::filesystem;

inline std::string hhmm(int minutes) {
  char b[16];
  std::snprintf(b, sizeof b, "%02d:%02d", minutes / 60, minutes % 60);
  return b;
}

/// `raycontact-gait study plan`: checks the manifest against the base model, samples, and writes
/// DIR/manifest.toml, DIR/variants.csv, DIR/slurm.sbatch (an array of ceil(N / chunk) tasks,
/// at most `throttle` at once) and DIR/study.condor (HTCondor, one job per variant).
inline Study plan(const std::string& manifest_path, const std::string& dir, const std::string& gait,
                  int chunk = 1, int throttle = 0) {
  Study s;
  s.dir = fs::absolute(dir).lexically_normal().string();
  s.manifest = read_manifest(manifest_path);
  const Manifest& m = s.manifest;
  std::vector<Distribution> dist;
  for (const Parameter& p : m.parameters) {
    s.variants.names.push_back(p.name);
    dist.push_back(p.distribution);
  }
  s.variants.values = sample(dist, m.samples, m.seed, m.sampling);
  const Base base = make_base(m);
  check_against_model(m, *base.model, s.variants.values);
  if (chunk < 1) throw raycontact::Error("--chunk must be >= 1");
  // Planning again into a study folder is allowed only for the same variants and base knee: its
  // results would otherwise be taken for the new study's.
  if (fs::exists(s.dir + "/variants.csv")) {
    const std::string mine = s.dir + "/.variants.new";
    write_variants(mine, s.variants);
    const bool same = file_text(mine) == file_text(s.dir + "/variants.csv");
    const Manifest old = read_manifest(s.dir + "/manifest.toml");
    fs::remove(mine);
    if (!same || old.model != m.model || old.density != m.density || old.frames != m.frames ||
        old.data != m.data)
      throw raycontact::Error(s.dir +
                              ": already holds another study (other variants, knee or frames); "
                              "remove it or plan into another folder");
  }
  fs::create_directories(s.dir + "/runs");
  fs::create_directories(s.dir + "/logs");
  fs::copy_file(manifest_path, s.dir + "/manifest.toml", fs::copy_options::overwrite_existing);
  write_variants(s.dir + "/variants.csv", s.variants);
  const int tasks = (m.variants() + chunk - 1) / chunk;
  const std::string exe = fs::absolute(gait).string();
  {
    std::ofstream o(s.dir + "/slurm.sbatch");
    o << "#!/bin/bash\n"
      << "# " << m.variants() << " variants of " << m.path << " in " << tasks << " tasks of " << chunk
      << "; submit with: sbatch " << s.dir << "/slurm.sbatch\n"
      << "#SBATCH --job-name=gait-study\n"
      << "#SBATCH --array=0-" << tasks - 1 << (throttle > 0 ? "%" + std::to_string(throttle) : "")
      << "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --mem=1G\n"
      << "#SBATCH --time=" << hhmm(2 * chunk + 3) << ":00\n"
      << "#SBATCH --requeue\n#SBATCH --output=" << s.dir << "/logs/%A_%a.out\n"
      << "exec " << exe << " study run " << s.dir << " --chunk " << chunk << "\n";
  }
  {
    std::ofstream o(s.dir + "/study.condor");
    o << "# HTCondor: condor_submit " << s.dir << "/study.condor (one job per variant)\n"
      << "universe = vanilla\nexecutable = " << exe << "\narguments = study run " << s.dir
      << " --index $(Process)\nrequest_cpus = 1\nrequest_memory = 1GB\n"
      << "output = " << s.dir << "/logs/condor_$(Process).out\nerror = " << s.dir
      << "/logs/condor_$(Process).err\nlog = " << s.dir << "/logs/condor.log\n"
      << "queue " << m.variants() << "\n";
  }
  return s;
}

/// What one variant's run reports (its row of the collected table, after its inputs).

}  // namespace gait::study
