// Tests of gait studies (apps/gait/study): the portable sampler against stored values and
// its distributions, manifest errors with their lines, parameters applied to the model, and a
// variant's run: atomic, and bit-identical alone or in a chunk. Target gait_study_tests.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study.hpp"

using namespace gait;
using namespace gait::study;
namespace fs = std::filesystem;

namespace {

std::string tmp_path(const std::string& name) {
  fs::create_directories(RAYCONTACT_TEST_TMP);
  return std::string(RAYCONTACT_TEST_TMP) + "/" + name;
}

std::string write_manifest(const std::string& name, const std::string& text) {
  const std::string p = tmp_path(name);
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kHead =
    "model = \"synthetic\"\ndensity = 0.5\nframes = 3\nsamples = 2\nseed = 5\n";  // lines 1-5
const std::string kParam =
    "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nmatch = \"*MCL*\"\n"
    "property = \"stiffness_scale\"\ndistribution = \"uniform\"\nmin = 0.9\nmax = 1.1\n";

}  // namespace

TEST_CASE("sampler: stored values (the same on every machine and compiler)") {
  // SplitMix64-based draws and the Monte Carlo / Latin hypercube samples of seed 7, as computed
  // when the sampler was written (g++ 12 -O2 and clang 14 -O0 gave the same bits). Uniforms are
  // integer arithmetic (exact); the normal quantile uses only +, *, /, sqrt and log, so any
  // IEEE-754 machine gives these to the last bit or, with another libm's log, within 1e-15.
  CHECK(draw(42, 0, 0) == 7138415436909018950ull);
  CHECK(draw(42, 3, 7) == 12335244430711630163ull);
  std::vector<Distribution> d(3);
  d[0].kind = Distribution::uniform, d[0].min = 0, d[0].max = 1;
  d[1].kind = Distribution::normal, d[1].mean = 1, d[1].sd = 0.1, d[1].min = 0.8, d[1].max = 1.2;
  d[2].kind = Distribution::lognormal, d[2].mean = 0, d[2].sd = 0.25;
  const double mc[4][3] = {{0.60939452456817511, 0.98505217188145977, 1.004355584986562},
                           {0.96335172259224677, 1.0761788372324024, 0.94779261962473094},
                           {0.29264333067933485, 0.87634687784162235, 1.0375151969959138},
                           {0.10007888633345136, 1.0850373068624406, 1.1147307097179391}};
  const double lhs[4][3] = {{0.65234863114204378, 0.96570939333628758, 0.92448577753637684},
                            {0.49083793064806169, 1.0491713849967352, 1.3010700246697551},
                            {0.82316083266983375, 0.82949789027279708, 1.0934893877580567},
                            {0.025019721583362839, 1.150274573715129, 0.78543532618803558}};
  const auto a = sample(d, 4, 7, Sampling::monte_carlo);
  const auto b = sample(d, 4, 7, Sampling::latin_hypercube);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK(a[std::size_t(i)][std::size_t(j)] == doctest::Approx(mc[i][j]).epsilon(1e-15));
      CHECK(b[std::size_t(i)][std::size_t(j)] == doctest::Approx(lhs[i][j]).epsilon(1e-15));
    }
  // Variant i does not depend on how many were drawn (Monte Carlo): the first 4 of 100 agree.
  const auto c = sample(d, 100, 7, Sampling::monte_carlo);
  for (int i = 0; i < 4; ++i) CHECK(c[std::size_t(i)] == a[std::size_t(i)]);
}

TEST_CASE("sampler: quantiles, distributions, Latin hypercube strata") {
  // The quantile inverts the CDF (Acklam: relative error < 1.2e-9), including the tails.
  for (double u : {1e-10, 1e-4, 0.02, 0.024, 0.03, 0.3, 0.5, 0.7, 0.976, 0.999, 1 - 1e-10})
    CHECK(normal_cdf(normal_quantile(u)) == doctest::Approx(u).epsilon(1e-8));
  CHECK(normal_quantile(0.975) == doctest::Approx(1.959963985).epsilon(1e-9));
  std::vector<Distribution> d(3);
  d[0].kind = Distribution::uniform, d[0].min = 2, d[0].max = 4;
  d[1].kind = Distribution::normal, d[1].mean = 1, d[1].sd = 0.1, d[1].min = 0.95, d[1].max = 1.3;
  d[2].kind = Distribution::lognormal, d[2].mean = std::log(2.0), d[2].sd = 0.3;
  const int n = 20000;
  const auto v = sample(d, n, 11, Sampling::monte_carlo);
  double mean0 = 0, above_median = 0;
  for (const auto& r : v) {
    mean0 += r[0] / n;
    CHECK(r[0] > 2);
    CHECK(r[0] < 4);
    CHECK(r[1] >= 0.95);  // truncated
    CHECK(r[1] <= 1.3);
    above_median += r[2] > 2.0 ? 1.0 / n : 0.0;
  }
  // Tolerances: 4 standard errors of the mean (uniform sd 0.577 / sqrt(n); proportion 0.5).
  CHECK(std::abs(mean0 - 3) < 4 * 0.577 / std::sqrt(double(n)));
  CHECK(std::abs(above_median - 0.5) < 4 * 0.5 / std::sqrt(double(n)));  // lognormal median 2
  // Latin hypercube: each of the N strata of every parameter's probability holds one sample.
  const int m = 50;
  std::vector<Distribution> u(4);
  for (auto& x : u) x.kind = Distribution::uniform, x.min = 0, x.max = 1;
  const auto h = sample(u, m, 3, Sampling::latin_hypercube);
  for (std::size_t j = 0; j < 4; ++j) {
    std::vector<int> count(m, 0);
    for (const auto& r : h) ++count[std::size_t(r[j] * m)];
    CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
  }
  // ... and the columns are not the same permutation.
  int same = 0;
  for (const auto& r : h) same += int(r[0] * m) == int(r[1] * m) ? 1 : 0;
  CHECK(same < m / 2);
}

TEST_CASE("manifest: bad manifests are refused before any run, with the line and the reason") {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {kHead + "samples2 = [\n", ":6:"},  // TOML syntax error on line 6
      {kHead + "colour = 3\n" + kParam, ":6: unknown key 'colour'"},
      {"model = \"synthetic\"\nsamples = 0\n" + kParam, ":2: samples must be in [1, 10^7], not 0"},
      {"model = \"synthetic\"\nsamples = -3\n" + kParam, ":2: samples must be in"},
      {"model = \"knee\"\nsamples = 2\n" + kParam, ":1: model must be"},
      {kHead, "no [[parameter]] to vary"},
      {kHead + "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nproperty = \"stifness\"\n",
       ":9: unknown property 'stifness'"},
      {kHead + "[[parameter]]\nname = \"k\"\ntarget = \"muscle\"\nproperty = \"stiffness_scale\"\n"
               "distribution = \"uniform\"\nmin = 0\nmax = 1\n",
       ":8: property stiffness_scale needs target = \"ligament\""},
      {kHead +
           "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nproperty = \"stiffness_scale\"\n"
           "distribution = \"normal\"\nmean = 1\nsd = 0\n",
       ":12: sd must be > 0"},
      {kHead +
           "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nproperty = \"stiffness_scale\"\n"
           "distribution = \"uniform\"\nmin = 2\nmax = 1\n",
       ":12: max must be > min"},
      {kHead +
           "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nproperty = \"stiffness_scale\"\n"
           "distribution = \"normal\"\nmean = 1\nsd = 0.01\nmin = 5\nmax = 6\n",
       ":13: the truncation [min, max] keeps no probability"},
      {kHead +
           "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\nproperty = \"stiffness_scale\"\n"
           "distribution = \"beta\"\n",
       ":10: distribution must be uniform, normal or lognormal"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string p = write_manifest("bad" + std::to_string(k++) + ".toml", c.text);
    const std::string e = error_of([&] { (void)read_manifest(p); });
    INFO("manifest:\n" << c.text << "\nerror: " << e);
    CHECK(e.find(p) == 0);  // the message starts with the file
    CHECK(e.find(c.expect) != std::string::npos);
  }
  // Names checked against the model: a pattern matching nothing, a sample with a negative
  // stiffness (normal scale with sd 1 goes below 0 in 16 % of draws).
  const Model model = make_synthetic_model(0.5);
  const std::string none =
      write_manifest("none.toml", kHead +
                                      "[[parameter]]\nname = \"k\"\ntarget = \"ligament\"\n"
                                      "match = \"MPFL*x\"\nproperty = \"stiffness_scale\"\n"
                                      "distribution = \"uniform\"\nmin = 0.9\nmax = 1.1\n");
  const Manifest mn = read_manifest(none);
  CHECK(error_of([&] {
          check_against_model(mn, model, {{1.0}, {1.0}});
        }).find(":6: match 'MPFL*x' matches no ligament of the synthetic knee") !=
        std::string::npos);
  const std::string neg =
      write_manifest("neg.toml",
                     "model = \"synthetic\"\nsamples = 40\n[[parameter]]\nname = \"k\"\n"
                     "target = \"ligament\"\nproperty = \"stiffness_scale\"\n"
                     "distribution = \"normal\"\nmean = 1\nsd = 1\n");
  const Manifest mneg = read_manifest(neg);
  const auto values = sample({mneg.parameters[0].distribution}, 40, mneg.seed, mneg.sampling);
  CHECK(error_of([&] { check_against_model(mneg, model, values); }).find(":3: variant ") !=
        std::string::npos);
  CHECK(error_of([&] {
          (void)plan(neg, tmp_path("neg_study"), "gait");
        }).find("would make a stiffness") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp_path("neg_study") + "/variants.csv"));  // refused before writing
}

TEST_CASE("parameters applied to the model: only what they match, by the amount sampled") {
  const Model base = make_synthetic_model(0.5);
  const std::string p = write_manifest(
      "apply.toml",
      kHead + kParam +
          "[[parameter]]\nname = \"acl\"\ntarget = \"ligament\"\nmatch = \"?ACL\"\n"
          "property = \"reference_strain_offset\"\ndistribution = \"uniform\"\nmin = -1\nmax = 1\n"
          "[[parameter]]\nname = \"E\"\ntarget = \"cartilage\"\nmatch = \"tf\"\n"
          "property = \"modulus_scale\"\ndistribution = \"uniform\"\nmin = 0\nmax = 2\n"
          "[[parameter]]\nname = \"h\"\ntarget = \"cartilage\"\nmatch = \"*\"\n"
          "property = \"thickness_scale\"\ndistribution = \"uniform\"\nmin = 0\nmax = 2\n"
          "[[parameter]]\nname = \"vas\"\ntarget = \"muscle\"\nmatch = \"vas*\"\n"
          "property = \"max_force_scale\"\ndistribution = \"uniform\"\nmin = 0\nmax = 2\n"
          "[[parameter]]\nname = \"w\"\ntarget = \"load\"\nproperty = \"load_scale\"\n"
          "distribution = \"uniform\"\nmin = 0\nmax = 2\n");
  const Manifest m = read_manifest(p);
  double load = 0;
  const Model v = apply(base, m, {1.5, 0.02, 1.2, 0.8, 0.5, 1.1}, load);
  CHECK(load == 1.1);
  for (std::size_t i = 0; i < base.ligaments.size(); ++i) {
    const std::string& n = base.ligaments[i].name;
    INFO(n);
    const bool mcl = n.find("MCL") != std::string::npos, acl = n == "aACL" || n == "pACL";
    CHECK(v.ligaments[i].law.stiffness == base.ligaments[i].law.stiffness * (mcl ? 1.5 : 1.0));
    const double e0 = reference_strain(base, i), e1 = reference_strain(v, i);
    CHECK(e1 == doctest::Approx(e0 + (acl ? 0.02 : 0.0)).epsilon(1e-12).scale(1e-12));
  }
  for (std::size_t i = 0; i < base.muscles.size(); ++i)
    CHECK(v.muscles[i].max_force ==
          base.muscles[i].max_force * (base.muscles[i].name.rfind("vas", 0) == 0 ? 0.5 : 1.0));
  CHECK(v.tf_pair.casting_layer.youngs_modulus == base.tf_pair.casting_layer.youngs_modulus * 1.2);
  CHECK(v.pf_pair.casting_layer.youngs_modulus == base.pf_pair.casting_layer.youngs_modulus);
  CHECK(v.pf_pair.target_thickness[7] == doctest::Approx(base.pf_pair.target_thickness[7] * 0.8));
  CHECK(v.tf_pair.casting_thickness[3] == doctest::Approx(base.tf_pair.casting_thickness[3] * 0.8));
}

TEST_CASE("a variant's run: atomic, bit-identical alone and in a chunk, statuses, Spearman") {
  const std::string manifest = write_manifest("run.toml", kHead + kParam);
  const std::string d1 = tmp_path("study1"), d2 = tmp_path("study2");
  fs::remove_all(d1);
  fs::remove_all(d2);
  (void)plan(manifest, d1, "gait");
  (void)plan(manifest, d2, "gait");
  CHECK(slurp(d1 + "/variants.csv") == slurp(d2 + "/variants.csv"));  // plans are reproducible
  (void)plan(manifest, d1, "gait");  // planning the same study again is harmless
  const std::string seed6 = write_manifest(
      "seed6.toml",
      "model = \"synthetic\"\ndensity = 0.5\nframes = 3\nsamples = 2\nseed = 6\n" + kParam);
  CHECK(error_of([&] { (void)plan(seed6, d1, "gait"); }).find("already holds another study") !=
        std::string::npos);
  const Study s1 = open_study(d1), s2 = open_study(d2);
  CHECK(s1.variants.values == s2.variants.values);  // %.17g reads back exactly
  CHECK(state_of(s1, 1) == State::missing);
  fs::create_directories(d1 + "/runs/.tmp-1-999-1");  // a killed task's leftovers
  CHECK(state_of(s1, 1) == State::missing);
  CHECK(run_many(s1, {0, 1}, 2, false) == 0);  // both, two threads
  CHECK(run_many(s2, {1}, 1, false) == 0);     // variant 1 alone, another process state
  CHECK(state_of(s1, 0) == State::done);
  CHECK(state_of(s1, 1) == State::done);
  for (const char* f : {"gait.csv", "curve.csv", "result.csv"})
    CHECK(slurp(d1 + "/runs/1/" + f) == slurp(d2 + "/runs/1/" + f));
  int leftovers = 0;  // the runs' own temporary folders are gone: only the planted one is left
  for (const auto& e : fs::directory_iterator(d1 + "/runs"))
    leftovers += e.path().filename().string().rfind(".tmp-", 0) == 0 ? 1 : 0;
  CHECK(leftovers == 1);
  CHECK(collect(s1).empty());
  CHECK(collect(s2) == std::vector<std::size_t>{0});
  // The collected table: a header and one row per variant, inputs as sampled.
  std::ifstream t(d1 + "/table.csv");
  std::string h, r0, r1, extra;
  std::getline(t, h), std::getline(t, r0), std::getline(t, r1);
  CHECK_FALSE(std::getline(t, extra));
  CHECK(split_csv(r1)[2] == format17(s1.variants.values[1][0]));
  // Lockstep (every contact evaluation of the running variants gathered into one call, here on
  // the host): the same bits as the variants run one by one.
  const std::string d3 = tmp_path("study3");
  fs::remove_all(d3);
  (void)plan(manifest, d3, "gait");
  const Study s3 = open_study(d3);
  long launches = 0, jobs = 0;
  const auto host = [] { return std::make_unique<HostBatch>(); };
  CHECK(run_lockstep(s3, {0, 1}, 2, host, false, &launches, &jobs) == 0);
  for (const char* f : {"gait.csv", "curve.csv", "result.csv"})
    for (const char* v : {"0", "1"})
      CHECK(slurp(d3 + "/runs/" + v + "/" + f) == slurp(d1 + "/runs/" + v + "/" + f));
  CHECK(launches > 0);
  CHECK(jobs > launches);  // both variants in most batches
  CHECK(jobs <= 2 * launches);
  // One slot for both: the slot takes variant 1 when variant 0 leaves (the refill), every batch
  // holds one evaluation, and the bits are still those of the variants run one by one.
  fs::remove_all(d3);
  (void)plan(manifest, d3, "gait");
  long launches1 = 0, jobs1 = 0;
  CHECK(run_lockstep(open_study(d3), {0, 1}, 1, host, false, &launches1, &jobs1) == 0);
  for (const char* f : {"gait.csv", "curve.csv", "result.csv"})
    for (const char* v : {"0", "1"})
      CHECK(slurp(d3 + "/runs/" + v + "/" + f) == slurp(d1 + "/runs/" + v + "/" + f));
  CHECK(launches1 == jobs1);
  CHECK(jobs1 == jobs);  // the same evaluations, in more batches
  // Three variants on two slots with a slow evaluator: the slot that finishes first prepares
  // and joins variant 2 while the other's batch is in flight; the joiner must wait for a batch
  // that holds its own request (a batch count would wake it with an unfilled state), and every
  // variant's bits stay those of the variants run one by one.
  {
    const std::string m3 = write_manifest(
        "run3.toml", "model = \"synthetic\"\ndensity = 0.5\nframes = 3\nsamples = 3\nseed = 5\n" +
                         kParam);
    const std::string ref = tmp_path("study5ref"), slow = tmp_path("study5slow");
    fs::remove_all(ref);
    fs::remove_all(slow);
    (void)plan(m3, ref, "gait");
    (void)plan(m3, slow, "gait");
    CHECK(run_many(open_study(ref), {0, 1, 2}, 1, false) == 0);
    struct Slow : HostBatch {
      void evaluate(const std::vector<ContactRequest>& r) override {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        HostBatch::evaluate(r);
      }
    };
    CHECK(run_lockstep(open_study(slow), {0, 1, 2}, 2, [] { return std::make_unique<Slow>(); },
                       false) == 0);
    for (const char* f : {"gait.csv", "curve.csv", "result.csv"})
      for (const char* v : {"0", "1", "2"})
        CHECK(slurp(slow + "/runs/" + v + "/" + f) == slurp(ref + "/runs/" + v + "/" + f));
  }
  // A batch evaluation that throws (a lost device, say) fails every variant of the batch with
  // the reason, and nobody waits forever.
  const std::string d4 = tmp_path("study4");
  fs::remove_all(d4);
  (void)plan(manifest, d4, "gait");
  const Study s4 = open_study(d4);
  struct Broken : HostBatch {
    int calls = 0;
    void evaluate(const std::vector<ContactRequest>& r) override {
      if (++calls == 5) throw raycontact::Error("device lost");
      HostBatch::evaluate(r);
    }
  };
  CHECK(run_lockstep(s4, {0, 1}, 2, [] { return std::make_unique<Broken>(); }, false) == 2);
  std::string why4;
  CHECK(state_of(s4, 1, &why4) == State::failed);
  CHECK(why4 == "error: device lost");
  // An error is recorded as a failed variant with its reason.
  fs::create_directories(d1 + "/runs/0");
  std::ofstream(d1 + "/runs/0/error.txt") << "something broke\n";
  std::string why;
  CHECK(state_of(s1, 0, &why) == State::failed);
  CHECK(why == "error: something broke");
  // A Saltelli design end to end: 2 base rows and 1 parameter plan 2 x (1 + 2) = 6 variants
  // (A, B, AB_1); collect writes the Sobol columns and warns that 2 rows are few.
  {
    const std::string ms = write_manifest("saltelli.toml", "model = \"synthetic\"\ndensity = 0.5\nframes = 3\n"
                                          "samples = 2\nseed = 5\nsampling = \"saltelli\"\n" + kParam);
    const std::string ds = tmp_path("study_saltelli");
    fs::remove_all(ds);
    const Study ss = plan(ms, ds, "gait");
    REQUIRE(ss.variants.values.size() == 6);
    CHECK(ss.variants.values[4][0] == ss.variants.values[2][0]);  // AB_1 row 0 takes B's value
    CHECK(run_many(ss, {0, 1, 2, 3, 4, 5}, 2, false) == 0);
    std::vector<std::string> warnings;
    CHECK(collect(open_study(ds), &warnings).empty());
    REQUIRE(warnings.size() == 2);
    CHECK(warnings[1].rfind("few_variants: the Sobol indices' base rows rest on 2 for 1 inputs", 0) == 0);
    std::ifstream sf(ds + "/sensitivity.csv");
    std::string head, first;
    std::getline(sf, head), std::getline(sf, first);
    const std::vector<std::string> c = split_csv(first);
    REQUIRE(c.size() == 13);
    CHECK(c[0] == "k");
    CHECK(c[2] == "4");  // rank coefficients over A and B
    CHECK(c[10] != "nan");  // the total index of the first output
  }
  // Spearman's rho: monotone 1, reversed -1, ties ranked by their average (hand-computed 0.8).
  CHECK(spearman({1, 2, 3, 4}, {10, 20, 35, 90}) == doctest::Approx(1));
  CHECK(spearman({1, 2, 3, 4}, {4, 3, 2, 1}) == doctest::Approx(-1));
  CHECK(spearman({1, 2, 3, 4}, {1, 3, 2, 4}) == doctest::Approx(0.8));
  CHECK(std::isnan(spearman({1, 2, 3}, {5, 5, 5})));
}

TEST_CASE("sensitivity: Sobol indices of the Ishigami function from a Saltelli design") {
  // f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x ~ U(-pi, pi), a = 7, b = 0.1: analytic first-order
  // indices 0.3139, 0.4424, 0 and total indices 0.5576, 0.4424, 0.2437 (Ishigami and Homma 1990;
  // Saltelli et al. 2010). With N = 4096 base rows the estimators' standard errors are about
  // 0.01-0.02, so each estimate must lie within 0.05 of the analytic value and its bootstrap
  // interval must be narrow (width < 0.15) and hold the estimate.
  const double pi = 3.14159265358979323846, a = 7, b = 0.1;
  std::vector<Distribution> d(3);
  for (auto& x : d) x.kind = Distribution::uniform, x.min = -pi, x.max = pi;
  const int n = 4096;
  const auto v = sample(d, n, 2026, Sampling::saltelli);
  REQUIRE(v.size() == variant_count(Sampling::saltelli, n, 3));
  REQUIRE(v.size() == std::size_t(5 * n));
  for (std::size_t i = 0; i < 3; ++i)  // AB_i is A with column i from B
    for (std::size_t r : {std::size_t(0), std::size_t(n - 1)})
      for (std::size_t c = 0; c < 3; ++c)
        CHECK(v[(2 + i) * n + r][c] == (c == i ? v[n + r][c] : v[r][c]));
  CHECK(v[0][0] != v[n][0]);  // A and B are independent samples
  const auto f = [&](const std::vector<double>& x) {
    return std::sin(x[0]) + a * std::pow(std::sin(x[1]), 2) + b * std::pow(x[2], 4) * std::sin(x[0]);
  };
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab(3);
  for (int r = 0; r < n; ++r) {
    fa.push_back(f(v[std::size_t(r)])), fb.push_back(f(v[std::size_t(n + r)]));
    for (std::size_t i = 0; i < 3; ++i) fab[i].push_back(f(v[(2 + i) * n + std::size_t(r)]));
  }
  const SobolIndices s = sobol(fa, fb, fab, 7);
  const double first[] = {0.3139, 0.4424, 0.0}, total[] = {0.5576, 0.4424, 0.2437};
  for (std::size_t i = 0; i < 3; ++i) {
    MESSAGE("x" << i + 1 << ": S = " << s.first[i].value << " [" << s.first[i].low << ", "
                << s.first[i].high << "] (analytic " << first[i] << "), ST = " << s.total[i].value
                << " [" << s.total[i].low << ", " << s.total[i].high << "] (analytic " << total[i]
                << ")");
    CHECK(std::abs(s.first[i].value - first[i]) < 0.05);
    CHECK(std::abs(s.total[i].value - total[i]) < 0.05);
    for (const Estimate& e : {s.first[i], s.total[i]}) {
      CHECK(e.low <= e.value);
      CHECK(e.value <= e.high);
      CHECK(e.high - e.low < 0.15);
    }
  }
}

TEST_CASE("sensitivity: PRCC separates an input's effect from a correlated bystander's") {
  // y = x1 + 0.5 x2 + small noise; x3 has no effect but is correlated with x1 (-0.7 x1 plus its
  // own spread), as a small Latin hypercube's inputs happen to be. Spearman credits x3 with x1's
  // effect; PRCC does not: its interval holds 0, while x1's and x2's PRCC are near 1 and clearly
  // positive. A monotone nonlinear output (exp) keeps PRCC near 1: it is rank-based.
  std::vector<Distribution> d(3);
  for (auto& x : d) x.kind = Distribution::uniform, x.min = 0, x.max = 1;
  const int n = 400;
  auto v = sample(d, n, 5, Sampling::latin_hypercube);
  Eigen::MatrixXd x(n, 3), y(n, 2);
  std::vector<double> x3, out;
  for (int r = 0; r < n; ++r) {
    auto& row = v[std::size_t(r)];
    row[2] = -0.7 * row[0] + 0.3 * row[2];
    const double noise = 0.01 * (to_unit(draw(9, 1, std::uint64_t(r))) - 0.5);
    for (int c = 0; c < 3; ++c) x(r, c) = row[std::size_t(c)];
    y(r, 0) = row[0] + 0.5 * row[1] + noise;
    y(r, 1) = std::exp(3 * row[0]) + 0.01 * row[1];
    x3.push_back(row[2]), out.push_back(y(r, 0));
  }
  const double rho3 = spearman(x3, out);
  const auto p = prcc_estimates(x, y, 3);
  MESSAGE("Spearman(x3, y) = " << rho3 << "; PRCC x1 " << p[0][0].value << ", x2 " << p[1][0].value
                               << ", x3 " << p[2][0].value << " [" << p[2][0].low << ", "
                               << p[2][0].high << "]");
  CHECK(rho3 < -0.5);
  CHECK(p[0][0].value > 0.95);
  CHECK(p[1][0].value > 0.9);
  CHECK(p[0][0].low > 0.9);
  CHECK(p[2][0].low < 0);
  CHECK(p[2][0].high > 0);
  CHECK(std::abs(p[2][0].value) < 0.15);
  CHECK(p[0][1].value > 0.95);  // exp: monotone in x1
  // Too few variants for the inputs: NaN, never a number from no degrees of freedom.
  const Eigen::MatrixXd x2 = x.topRows(4), y2 = y.topRows(4);
  CHECK(std::isnan(prcc(x2, y2)(0, 0)));
  // A constant output (a peak always at the same frame) has no PRCC, as it has no Spearman.
  Eigen::MatrixXd yc = y;
  yc.col(0).setConstant(42.0);
  CHECK(std::isnan(prcc(x, yc)(0, 0)));
  CHECK(std::isnan(prcc(x, yc)(2, 0)));
  CHECK_FALSE(std::isnan(prcc(x, yc)(0, 1)));
}
