// Certified snell::refract against the textbook double formula, on the same inputs in one run.
//
//   refraction_bench [--benchmark_filter=...]
//   refraction_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//                    (the figures docs/BENCHMARKS.md records: medians of runs in shuffled order)
//
// Input sets (fixed seed, 4096 cases each, cycled):
//   random        d and n uniform on the sphere, n1 and n2 uniform in [1, 2.5]
//   near_critical incidence within 1e-12 .. 1e-4 rad of the critical angle (n1 = 1.5, n2 = 1)
//   huge_tiny     the random cases with d and n scaled by 10^e, e uniform in [-150, 150]
// Each benchmark reports items/s (refractions per second); each one's ratio to the textbook batch
// loop on the same set is printed at the end as the figure the issue asks for (target >= 0.7 on
// random inputs).
#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>

#include "core/textbook_refraction.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Case {
  snell::Vec3d d, n;
  double n1, n2;
};

snell::Vec3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const snell::Vec3d v{g(rng), g(rng), g(rng)};
    const double len = snell::norm(v);
    if (len > 1e-3) return v * (1.0 / len);
  }
}

std::vector<Case> random_cases() {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> index(1.0, 2.5);
  std::vector<Case> cases;
  while (cases.size() < 4096) {
    Case c{random_unit(rng), random_unit(rng), index(rng), index(rng)};
    if (snell::dot(c.d, c.n) != 0) cases.push_back(c);
  }
  return cases;
}

std::vector<Case> near_critical_cases() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-12, -4), sign(-1, 1);
  const double n1 = 1.5, n2 = 1.0, critical = std::asin(n2 / n1);
  std::vector<Case> cases;
  while (cases.size() < 4096) {
    const double theta = critical + std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
    cases.push_back({{std::sin(theta), 0.0, -std::cos(theta)}, {0.0, 0.0, 1.0}, n1, n2});
  }
  return cases;
}

// The random cases with d and n scaled by 10^e, e uniform in [-150, 150] for each: lengths far
// outside the vector kernel's range [2^-60, 2^60] (the scalar tiers rescale them).
std::vector<Case> huge_tiny_cases() {
  std::mt19937_64 rng(150);
  std::uniform_real_distribution<double> exponent(-150, 150);
  std::vector<Case> cases = random_cases();
  for (Case& c : cases) {
    c.d = c.d * std::pow(10.0, exponent(rng));
    c.n = c.n * std::pow(10.0, exponent(rng));
  }
  return cases;
}

const std::vector<Case>& cases_for(int set) {
  static const std::vector<Case> random = random_cases(), critical = near_critical_cases(),
                                 huge_tiny = huge_tiny_cases();
  return set == 0 ? random : set == 1 ? critical : huge_tiny;
}

void BM_Textbook(benchmark::State& state) {
  const auto& cases = cases_for(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ & 4095];
    benchmark::DoNotOptimize(snell::testing::textbook_refract(c.d, c.n, c.n1, c.n2));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Certified(benchmark::State& state) {
  const auto& cases = cases_for(static_cast<int>(state.range(0)));
  const auto before = snell::exactness_counters();
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ & 4095];
    benchmark::DoNotOptimize(snell::refract(c.d, c.n, c.n1, c.n2));
  }
  state.SetItemsProcessed(state.iterations());
  const auto after = snell::exactness_counters();
  const double fast = double(after.fast - before.fast), exact = double(after.exact - before.exact);
  state.counters["exact"] = exact / (fast + exact);  // fraction that needed the exact fallback
}

void BM_CertifiedInteract(benchmark::State& state) {
  const auto& cases = cases_for(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const Case& c = cases[i++ & 4095];
    benchmark::DoNotOptimize(snell::interact(c.d, c.n, c.n1, c.n2));
  }
  state.SetItemsProcessed(state.iterations());
}

// Batch forms: 4096 rays per call. The textbook loop is compiled for the same x86-64 levels as
// snell's batch kernel, so that both may vectorise; the figure is per ray.
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
void textbook_batch(const std::vector<Case>& cases, std::vector<snell::testing::TextbookRefraction>& out) {
  for (std::size_t i = 0; i < cases.size(); ++i)
    out[i] = snell::testing::textbook_refract(cases[i].d, cases[i].n, cases[i].n1, cases[i].n2);
}

void BM_TextbookBatch(benchmark::State& state) {
  const auto& cases = cases_for(static_cast<int>(state.range(0)));
  std::vector<snell::testing::TextbookRefraction> out(cases.size());
  for (auto _ : state) {
    textbook_batch(cases, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(cases.size()));
}

void BM_CertifiedBatch(benchmark::State& state) {
  const auto& cases = cases_for(static_cast<int>(state.range(0)));
  std::vector<snell::RefractionQuery> queries;
  for (const Case& c : cases) queries.push_back({c.d, c.n, c.n1, c.n2});
  std::vector<snell::Refraction<double>> out(cases.size());
  const auto before = snell::exactness_counters();
  for (auto _ : state) {
    snell::refract(queries, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(cases.size()));
  const auto after = snell::exactness_counters();
  const double fast = double(after.fast - before.fast), exact = double(after.exact - before.exact);
  state.counters["exact"] = exact / (fast + exact);
}

// Argument: the input set (0 random, 1 near critical, 2 huge/tiny).
BENCHMARK(BM_Textbook)->ArgName("set")->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_TextbookBatch)->ArgName("set")->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_CertifiedBatch)->ArgName("set")->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_Certified)->ArgName("set")->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_CertifiedInteract)->ArgName("set")->Arg(0)->Arg(1)->Arg(2);

// The console output, then each benchmark's throughput over the textbook batch loop's on the same
// input set, from this run (the figure docs/BENCHMARKS.md records). With --benchmark_repetitions=N
// each figure is the median of the N repetitions (aggregate rows are not counted again):
// one slow spell of this shared machine then moves neither side of a ratio.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Aggregate) continue;
      const auto it = run.counters.find("items_per_second");
      if (it == run.counters.end()) continue;
      auto pos = std::find_if(rates_.begin(), rates_.end(), [&](const auto& r) { return r.first == run.benchmark_name(); });
      if (pos == rates_.end()) pos = rates_.insert(rates_.end(), {run.benchmark_name(), {}});
      pos->second.push_back(double(it->second));
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nthroughput over BM_TextbookBatch on the same set, this run (median of each one's runs):\n");
    std::sort(rates_.begin(), rates_.end());  // by name (--benchmark_enable_random_interleaving shuffles the runs)
    for (const auto& [name, rates] : rates_) {
      const std::string set = name.substr(name.find('/'));
      double base = 0;
      for (const auto& [other, other_rates] : rates_)
        if (other == "BM_TextbookBatch" + set) base = median(other_rates);
      const double rate = median(rates);
      if (base > 0)
        std::printf("  %-32s %8.2f M/s  %6.3f x  (%zu runs)\n", name.c_str(), rate / 1e6, rate / base, rates.size());
    }
  }

 private:
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  std::vector<std::pair<std::string, std::vector<double>>> rates_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
