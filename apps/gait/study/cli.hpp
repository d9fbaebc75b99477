#pragma once
/// `raycontact-gait study plan|run|status|collect`: the command line of studies (apps/gait/study/CLUSTER.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <raycontact_support/plot_script.hpp>
#include "study.hpp"
#ifdef RAYCONTACT_GAIT_CUDA
#include "gpu_batch.hpp"
#endif

namespace gait::study {

inline int study_usage(int code) {
  std::printf(
      "usage: raycontact-gait study plan MANIFEST.toml --out STUDY [--chunk K] [--throttle T]\n"
      "       raycontact-gait study run STUDY [--index I] [--chunk K] | --all | --missing [--jobs N] "
      "[--quiet]\n"
      "                         [--batch B [--gpu]]\n"
      "       raycontact-gait study status STUDY\n"
      "       raycontact-gait study collect STUDY [--no-plots]\n"
      "  plan     checks the manifest against the base knee, samples it and writes STUDY/\n"
      "           variants.csv, manifest.toml, slurm.sbatch (ceil(N/K) array tasks, at most T at\n"
      "           once) and study.condor\n"
      "  run      one task: variants I*K .. I*K+K-1 (I defaults to SLURM_ARRAY_TASK_ID, K to 1);\n"
      "           --all every variant, --missing those without a result, N at a time (threads);\n"
      "           --batch B: B variants in lockstep, their contact evaluated together, on the\n"
      "           host or with --gpu in one GPU launch per Newton step (default B 64)\n"
      "  status   done, failed (with the reason) and missing variants\n"
      "  collect  STUDY/table.csv, curves.csv, sensitivity.csv and the plots bands.png and\n"
      "           sensitivity.png\n"
      "  Exit status: 0 ok, 1 error (the message names the file and line), 2 usage, 3 some\n"
      "  variants failed or are missing.\n");
  return code;
}

inline int study_main(int argc, char** argv, const std::string& exe) {
  if (argc < 3) return study_usage(2);
  const std::string cmd = argv[1], target = argv[2];
  std::string out;
  int chunk = 1, throttle = 0, jobs = 1, batch = 0;
  bool gpu = false;
  long index = -1;
  bool all = false, missing_only = false, quiet = false, plots = true;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> long {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "raycontact-gait study: %s needs a value\n", a.c_str());
        std::exit(study_usage(2));
      }
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end || end == argv[i] || v < 0) {
        std::fprintf(stderr, "raycontact-gait study: %s expects a non-negative integer, got '%s'\n", a.c_str(),
                     argv[i]);
        std::exit(study_usage(2));
      }
      return v;
    };
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--chunk")
      chunk = int(value());
    else if (a == "--throttle")
      throttle = int(value());
    else if (a == "--jobs")
      jobs = int(value());
    else if (a == "--index")
      index = value();
    else if (a == "--batch")
      batch = int(value());
    else if (a == "--gpu")
      gpu = true;
    else if (a == "--all")
      all = true;
    else if (a == "--missing")
      missing_only = true;
    else if (a == "--quiet")
      quiet = true;
    else if (a == "--no-plots")
      plots = false;
    else {
      std::fprintf(stderr, "raycontact-gait study: unknown option '%s'\n", a.c_str());
      return study_usage(2);
    }
  }
  try {
    if (cmd == "plan") {
      if (out.empty()) return study_usage(2);
      const Study s = plan(target, out, exe, chunk, throttle);
      std::printf(
          "study: %d variants of %zu parameters in %s (variants.csv, slurm.sbatch, "
          "study.condor)\n",
          s.manifest.samples, s.variants.names.size(), s.dir.c_str());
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
        if (chunk < 1) return study_usage(2);
        for (long i = index * chunk; i < (index + 1) * chunk && i < long(n); ++i)
          which.push_back(std::size_t(i));
        if (which.empty()) {
          std::fprintf(stderr, "raycontact-gait study run: task %ld is beyond the %zu variants\n", index, n);
          return 2;
        }
      }
      if (gpu || batch > 0) {
        const std::size_t b = batch > 0 ? std::size_t(batch) : 64;
        const auto t0 = std::chrono::steady_clock::now();
        long launches = 0, evaluations = 0;
        int failed = 0;
        if (gpu) {
#ifdef RAYCONTACT_GAIT_CUDA
          failed =
              run_lockstep(s, which, b, make_batch<GpuBatch>(), !quiet, &launches, &evaluations);
#else
          throw raycontact::Error("--gpu: this gait was built without the CUDA component");
#endif
        } else {
          failed =
              run_lockstep(s, which, b, make_batch<HostBatch>(), !quiet, &launches, &evaluations);
        }
        if (!quiet)
          std::printf(
              "study: %zu variants in lockstep batches of %zu on the %s: %.2f s, %ld "
              "evaluation batches, %ld variant evaluations (TF + PF each)\n",
              which.size(), b, gpu ? "GPU" : "host",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              launches, evaluations);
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
      const std::vector<std::size_t> missing = collect(s);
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
    return study_usage(2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raycontact-gait study: %s\n", e.what());
    return 1;
  }
}

}  // namespace gait::study
