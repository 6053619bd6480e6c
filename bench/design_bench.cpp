// design_bench — time to converge for the lens-design oracles (a)–(e) and the achromat run (issue 6 §6).
//
//   design_bench [--quick] [--repeats N]
//
// Each case is a whole optimize_lens() call (problem set-up, the Ceres solves, the final RMS),
// timed by the wall clock (steady_clock) N times (default 20; --quick: 3), one thread (the Ceres
// solves run with num_threads = 1). The table gives the fastest and the median run, the iterations
// (LensDesignSummary::iterations), the answer's error against its closed form, and whether the
// case converged to its criterion (the errors are absolute values). Targets (issue 6 §6): oracle (b) for N-BK7, f_b = 100 mm, a
// 20 mm beam, from a sphere, to |ΔK| ≤ 1e-12 in ≤ 2 ms; the achromat within 0.1 s. The machine's
// load average is printed before and after (the machine is shared: times are what they were).
// `--quick` is a CTest smoke run: it checks that every case converges to its criterion, not speed.
#include <snell/core/lens_analysis.hpp>
#include <snell/core/medium.hpp>
#include <snell/core/sequential.hpp>
#include <snell/design/lens_design.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

using snell::LensParameter;
using snell::LensQuantity;
using snell::Medium;

constexpr double kD = 0.5875618, kF = 0.4861327, kC = 0.6562725;

snell::SequentialSurface surface(double c, double k, double thickness, Medium after) {
  snell::SequentialSurface s;
  s.curvature = c, s.conic = k, s.thickness = thickness, s.medium_after = std::move(after);
  return s;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c + " (1, 5, 15 min; 2 cores)";
}

struct Case {
  std::string name;
  snell::LensDesignProblem problem;
  snell::LensDesignOptions options;
  // The answer's error in words and whether it meets the case's criterion.
  std::function<bool(const snell::LensDesign&, char* text, std::size_t size)> check;
  double target_seconds = 0;  // 0: none
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {  // (a) one surface into glass, n = 1.5, f′ = 100: K = −1/n², from a sphere R = 60
    const double n = 1.5, f = 100, want = -1 / (n * n);
    Case c{"(a) into glass n=1.5, from R=60", {}, {}, {}, 0};
    c.problem.lens.surfaces = {surface(1 / 60.0, 0, f, Medium::constant(n))};
    c.problem.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    c.problem.merit.epd = 20, c.problem.merit.z_image = f;
    c.check = [=](const snell::LensDesign& d, char* text, std::size_t size) {
      const double dk = std::fabs(d.lens.surfaces[0].conic - want);
      std::snprintf(text, size, "ΔK %.1e", dk);
      return d.summary.IsSolutionUsable() && dk <= 1e-12;
    };
    out.push_back(c);
  }
  {  // (b) plano-convex N-BK7 (d line), t = 4, f_b = 100, 20 mm beam: K = −n², from R = −100
    const Medium bk7 = snell::material("N-BK7");
    const double n = bk7.index(kD), fb = 100, t = 4, want = -n * n;
    Case c{"(b) plano-convex N-BK7, from R=-100", {}, {}, {}, 2e-3};
    c.problem.lens.surfaces = {surface(0, 0, t, bk7), surface(-1 / 100.0, 0, fb, Medium())};
    c.problem.variables = {{2, LensParameter::curvature}, {2, LensParameter::conic}};
    c.problem.merit.epd = 20, c.problem.merit.z_image = t + fb;
    c.check = [=](const snell::LensDesign& d, char* text, std::size_t size) {
      const double dk = std::fabs(d.lens.surfaces[1].conic - want);
      const double dr = std::fabs(1 / d.lens.surfaces[1].curvature + (n - 1) * fb) / ((n - 1) * fb);
      std::snprintf(text, size, "ΔK %.1e, ΔR/R %.1e", dk, dr);
      return d.summary.IsSolutionUsable() && dk <= 1e-12;
    };
    out.push_back(c);
  }
  {  // (c) the aplanatic sphere: t = f′ + ρ(1 + 1/n), K2 = 0, from t = 40, K2 = 0.5
    const double n = 1.5, r1 = 10, f = 30, rho = 10, want_t = f + rho * (1 + 1 / n);
    Case c{"(c) aplanatic sphere, from t=40, K2=0.5", {}, {}, {}, 0};
    c.problem.lens.surfaces = {surface(1 / r1, -1 / (n * n), 40, Medium::constant(n)),
                               surface(-1 / rho, 0.5, 0, Medium())};
    c.problem.variables = {{1, LensParameter::thickness}, {2, LensParameter::conic}};
    c.problem.merit.epd = 20, c.problem.merit.z_image = f - rho * (n - 1 / n);
    c.check = [=](const snell::LensDesign& d, char* text, std::size_t size) {
      const double dt = std::fabs(d.lens.surfaces[0].thickness - want_t) / want_t;
      const double k = std::fabs(d.lens.surfaces[1].conic);
      std::snprintf(text, size, "Δt/t %.1e, K2 %.1e", dt, k);
      return d.summary.IsSolutionUsable() && dt <= 1e-8 && k <= 1e-8;
    };
    out.push_back(c);
  }
  {  // (d) best-form thin singlet, Seidel merit: q* = 2(n² − 1)/(n + 2), from (1/200, 0)
    const double n = 1.5, f = 100, want = 2 * (n * n - 1) / (n + 2);
    Case c{"(d) best-form thin singlet (S_I), from c=(1/200,0)", {}, {}, {}, 0};
    c.problem.lens.surfaces = {surface(1 / 200.0, 0, 0, Medium::constant(n)),
                               surface(0, 0, f, Medium())};
    c.problem.variables = {{1, LensParameter::curvature}, {2, LensParameter::curvature}};
    c.problem.merit.epd = 20, c.problem.merit.weight = 0;
    c.problem.operands = {{LensQuantity::efl, f, 100}, {LensQuantity::seidel_spherical}};
    c.options.function_tolerance = 0;
    c.check = [=](const snell::LensDesign& d, char* text, std::size_t size) {
      const double c1 = d.lens.surfaces[0].curvature, c2 = d.lens.surfaces[1].curvature;
      const double dq = std::fabs((c1 + c2) / (c1 - c2) - want) / want;
      std::snprintf(text, size, "Δq/q %.1e", dq);
      return d.summary.IsSolutionUsable() && dq <= 1e-7;
    };
    out.push_back(c);
  }
  {  // (e) a paraboloid mirror: f = 100, image plane z = −100, K = −1, R = −200, from the sphere R = −300
    const double f = 100;
    Case c{"(e) paraboloid mirror, from R=-300", {}, {}, {}, 0};
    snell::SequentialSurface m = surface(-1 / 300.0, 0, -f, Medium());
    m.mirror = true;
    c.problem.lens.surfaces = {m};
    c.problem.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    c.problem.merit.epd = 20, c.problem.merit.z_image = -f;
    c.check = [=](const snell::LensDesign& d, char* text, std::size_t size) {
      const double dk = std::fabs(d.lens.surfaces[0].conic + 1);
      const double dr = std::fabs(1 / d.lens.surfaces[0].curvature + 2 * f) / (2 * f);
      std::snprintf(text, size, "ΔK %.1e, ΔR/R %.1e", dk, dr);
      return d.summary.IsSolutionUsable() && dk <= 1e-8 && d.summary.final_rms <= 1e-9 * f;
    };
    out.push_back(c);
  }
  {  // the achromat of tests/design/design_runs_test.cpp: N-BK7 + N-SF5, f = 100, F/5, F d C
    Case c{"achromat N-BK7+N-SF5, F/5, F d C", {}, {}, {}, 0.1};
    snell::LensDesignProblem& p = c.problem;
    p.lens.surfaces = {surface(0, 0, 20, Medium()), surface(1 / 50.0, 0, 6, snell::material("N-BK7")),
                       surface(-1 / 50.0, 0, 3, snell::material("N-SF5")), surface(0, 0, 0, Medium())};
    const double z = snell::paraxial(p.lens, kD).z_image;
    p.lens.surfaces.back().thickness = z - 29;
    p.merit.epd = 20, p.merit.z_image = z;
    p.merit.wavelengths = {{kD}, {kF}, {kC}};
    p.variables = {{1, LensParameter::thickness}, {2, LensParameter::curvature},
                   {3, LensParameter::curvature}, {4, LensParameter::curvature}};
    p.operands = {{LensQuantity::efl, 100, 1}};
    c.options.max_num_iterations = 100;
    c.check = [](const snell::LensDesign& d, char* text, std::size_t size) {
      const auto shift = snell::chromatic_focal_shift(d.lens, {kD, kF, kC});
      const double fc = shift[1].shift - shift[2].shift;
      std::snprintf(text, size, "RMS %.3e mm, z_F-z_C %.2e mm", d.summary.final_rms, fc);
      return d.summary.IsSolutionUsable() && std::fabs(fc) <= 0.1 && d.summary.final_rms < 2.5e-3;
    };
    out.push_back(c);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      repeats = 3;
    } else if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: design_bench [--quick] [--repeats N]\n");
      return 2;
    }
  }
  std::printf("design_bench: %d runs per case, one thread; load average before: %s\n\n", repeats,
              load_average().c_str());
  std::printf("| case | iterations | fastest (ms) | median (ms) | target | answer | converged |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  bool all = true;
  for (const Case& c : cases()) {
    std::vector<double> seconds;
    snell::LensDesign d;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      d = snell::optimize_lens(c.problem, c.options);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds[seconds.size() / 2];
    char answer[160];
    const bool ok = c.check(d, answer, sizeof answer);
    all = all && ok;
    char target[64] = "-";
    if (c.target_seconds > 0)
      std::snprintf(target, sizeof target, "<= %g ms: %s", 1e3 * c.target_seconds,
                    median <= c.target_seconds ? "met" : "MISSED");
    std::printf("| %s | %d | %.3f | %.3f | %s | %s | %s |\n", c.name.c_str(), d.summary.iterations,
                1e3 * seconds.front(), 1e3 * median, target, answer, ok ? "yes" : "NO");
  }
  std::printf("\nload average after: %s\nall converged: %s\n", load_average().c_str(),
              all ? "yes" : "NO");
  return all ? 0 : 1;
}
