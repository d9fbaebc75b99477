#pragma once
/// `raycontact-gait study plan|run|status|collect`: the command line of studies (apps/gait/study/CLUSTER.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <raycontact_support/plot_script.hpp>
#include "gpu_module.hpp"
#include "study.hpp"

namespace gait::study {

/// What `raycontact-gait study plan|run|status|collect` was given (filled by CLI11).
struct StudyCommand {
  std::string verb;    // plan, run, status, collect
  std::string target;  // the manifest (plan) or the study folder
  std::string out;
  int chunk = 1, throttle = 0, jobs = 1, batch = 0;
  long index = -1;
  bool gpu = false, all = false, missing_only = false, quiet = false, no_plots = false;
};

/// Declares the `study` subcommand and its verbs on `app`, bound to `c`.
inline CLI::App* declare_study(CLI::App& app, StudyCommand& c) {
  CLI::App* study = app.add_subcommand(
      "study",
      "many variants of a knee from a TOML manifest, locally or on a cluster (exit status: 0 ok, "
      "1 error naming the file and line, 2 usage, 3 some variants failed or are missing)");
  study->require_subcommand(1, 1);
  auto verb = [&](const char* name, const char* help) {
    CLI::App* v = study->add_subcommand(name, help);
    v->callback([&c, name] { c.verb = name; });
    return v;
  };
  CLI::App* plan = verb("plan",
                        "check the manifest against the base knee, sample it and write STUDY/ "
                        "(variants.csv, manifest.toml, slurm.sbatch with ceil(N/K) array tasks, "
                        "at most T at once, study.condor)");
  plan->add_option("MANIFEST", c.target, "the manifest (.toml)")->required();
  plan->add_option("--out", c.out, "the study folder")->required()->type_name("STUDY");
  plan->add_option("--chunk", c.chunk, "variants per array task (default 1)")
      ->check(CLI::PositiveNumber)->type_name("K");
  plan->add_option("--throttle", c.throttle, "array tasks at once (default 0: no limit)")
      ->check(CLI::NonNegativeNumber)->type_name("T");
  CLI::App* run = verb("run",
                       "one task: variants I*K .. I*K+K-1 (I defaults to SLURM_ARRAY_TASK_ID); "
                       "--all every variant, --missing those without a result");
  run->add_option("STUDY", c.target, "the study folder")->required();
  run->add_option("--index", c.index, "the array task I")->check(CLI::NonNegativeNumber)->type_name("I");
  run->add_option("--chunk", c.chunk, "variants per task K (default 1)")
      ->check(CLI::PositiveNumber)->type_name("K");
  run->add_flag("--all", c.all, "every variant");
  run->add_flag("--missing", c.missing_only, "every variant without a result");
  run->add_option("--jobs", c.jobs, "variants at a time (threads, default 1)")
      ->check(CLI::PositiveNumber)->type_name("N");
  run->add_option("--batch", c.batch,
                  "B variants in lockstep, their contact evaluated together, on the host or with "
                  "--gpu in one GPU launch per Newton step (default 64 with --gpu)")
      ->check(CLI::NonNegativeNumber)->type_name("B");
  run->add_flag("--gpu", c.gpu, "evaluate the batch's contact on the GPU");
  run->add_flag("--quiet", c.quiet, "no progress");
  CLI::App* status = verb("status", "done, failed (with the reason) and missing variants");
  status->add_option("STUDY", c.target, "the study folder")->required();
  CLI::App* collect = verb("collect",
                           "STUDY/table.csv, curves.csv, sensitivity.csv and the plots bands.png "
                           "and sensitivity.png");
  collect->add_option("STUDY", c.target, "the study folder")->required();
  collect->add_flag("--no-plots", c.no_plots, "no plots");
  return study;
}

/// Runs a parsed study command; `exe` is this program's absolute path (the scripts plan writes
/// run it).
inline int study_main(const StudyCommand& c, const std::string& exe) {
  const std::string& cmd = c.verb;
  const std::string& target = c.target;
  const std::string& out = c.out;
  const int chunk = c.chunk, throttle = c.throttle, jobs = c.jobs, batch = c.batch;
  const bool gpu = c.gpu, all = c.all, missing_only = c.missing_only, quiet = c.quiet,
             plots = !c.no_plots;
  long index = c.index;
  try {
    if (cmd == "plan") {
      const Study s = plan(target, out, exe, chunk, throttle);
      std::printf(
          "study: %d variants of %zu parameters in %s (variants.csv, slurm.sbatch, "
          "study.condor)\n",
          s.manifest.variants(), s.variants.names.size(), s.dir.c_str());
      return 0;
    }
    const Study s = open_study(target);
    const std::size_t n = s.variants.values.size();
    if (cmd == "run") {
      std::vector<std::size_t> which;
      if (all || missing_only) {
        for (std::size_t i = 0; i < n; ++i)
          if (all || state_of(s, i) == State::missing) which.push_back(i);
      } else {
        if (index < 0) {
          const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
          if (!task) {
            std::fprintf(stderr,
                         "raycontact-gait study run: give --index, --all or --missing (or run "
                         "under a Slurm array)\n");
            return 2;
          }
          index = std::strtol(task, nullptr, 10);
        }
        for (long i = index * chunk; i < (index + 1) * chunk && i < long(n); ++i)
          which.push_back(std::size_t(i));
        if (which.empty()) {
          std::fprintf(stderr, "raycontact-gait study run: task %ld is beyond the %zu variants\n", index, n);
          return 2;
        }
      }
      if (gpu || batch > 0) {
        const std::size_t b = batch > 0 ? std::size_t(batch) : 64;
        int failed = 0;
        if (gpu)
          failed = run_lockstep(s, which, b, make_gpu_batch, !quiet);
        else
          failed = run_lockstep(s, which, b, [] { return std::make_unique<HostBatch>(); }, !quiet);
        return failed ? 3 : 0;
      }
      return run_many(s, which, jobs, !quiet) ? 3 : 0;
    }
    if (cmd == "status") {
      std::vector<std::size_t> done, missing;
      std::vector<std::pair<std::size_t, std::string>> failed;
      for (std::size_t i = 0; i < n; ++i) {
        std::string why;
        switch (state_of(s, i, &why)) {
          case State::done:
            done.push_back(i);
            break;
          case State::failed:
            failed.emplace_back(i, why);
            break;
          case State::missing:
            missing.push_back(i);
            break;
        }
      }
      auto list = [](const std::vector<std::size_t>& v) {
        std::string t;
        for (std::size_t k = 0; k < v.size() && k < 50; ++k)
          t += (k ? " " : "") + std::to_string(v[k]);
        return v.size() > 50 ? t + " ..." : t;
      };
      std::printf("study %s: %zu variants: %zu done, %zu failed, %zu missing\n", s.dir.c_str(), n,
                  done.size(), failed.size(), missing.size());
      for (const auto& [i, why] : failed) std::printf("  failed %zu: %s\n", i, why.c_str());
      if (!missing.empty()) std::printf("  missing: %s\n", list(missing).c_str());
      return failed.empty() && missing.empty() ? 0 : 3;
    }
    if (cmd == "collect") {
      std::vector<std::string> warnings;
      const std::vector<std::size_t> missing = collect(s, &warnings);
      for (const std::string& w : warnings) {  // "code: message" -> "warning [code]: message"
        const std::size_t colon = w.find(':');
        std::fprintf(stderr, "raycontact-gait study collect: warning [%s]%s\n",
                     w.substr(0, colon).c_str(), w.substr(colon).c_str());
      }
      std::printf(
          "study: collected %zu of %zu variants into %s/table.csv, curves.csv, "
          "sensitivity.csv\n",
          n - missing.size(), n, s.dir.c_str());
      if (plots) {
        const std::string problem = raycontact::support::run_plot_script(
            std::string(RAYCONTACT_GAIT_SOURCE_DIR) + "/study/plot_study.py", s.dir);
        if (!problem.empty()) std::fprintf(stderr, "raycontact-gait study: %s\n", problem.c_str());
      }
      if (!missing.empty())
        std::fprintf(stderr, "raycontact-gait study: %zu variants missing\n", missing.size());
      return missing.empty() ? 0 : 3;
    }
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raycontact-gait study: %s\n", e.what());
    return 1;
  }
}

}  // namespace gait::study
