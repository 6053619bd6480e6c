// bench/atlas/atlas_refraction.cpp — §1 (refraction kernels: throughput against accuracy, per
// input class of ../shared/data/refraction/oracle.jsonl) and the refraction part of §4 (where
// each kernel fails; error against distance from the critical angle) of the atlas.
//
// Kernels: the textbook formula (tests/core/textbook_refraction.hpp) in float and in double, and
// snell's certified refract(), one call per ray and in the batch form. Every figure of a kernel —
// throughput and accuracy — comes from the same compiled loop (the textbook loops are built for
// the same x86-64 levels as snell's batch kernel, as in refraction_bench, so that both may
// vectorise and use FMA).
//
// The error metric: for a case that both the kernel and the oracle call refracted,
//   err = max over the three components i of |T_i − T_oracle,i| / 2^-53,
// where T_oracle is the oracle's correctly rounded exact unit direction (80-digit mpmath). This
// is the comparison tests/core/refraction_test.cpp makes; snell promises err <= 1 (refraction.hpp,
// docs/EXACTNESS.md: within 2^-53 of exact, hence at most one ulp from the correctly rounded value
// on [0.5, 1)). A non-finite T is given the largest error two unit vectors can have, 2 = 2^54 units,
// and counted apart. A TIR misclassification is a case where the kernel's decision (refracted, or
// total internal reflection) differs from the oracle's exact one; it has no T error.
#include "atlas.hpp"

#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>
#include <snell/viz/chart.hpp>

#include "core/textbook_refraction.hpp"
#include "support/refraction_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace snell::atlas {
namespace {

using snell::testing::OracleCase;
using snell::testing::TextbookRefraction;

constexpr double kUnit = 0x1p-53;
constexpr double kCeiling = 0x1p54;  // |ΔT_i| <= 2 between unit vectors: 2 / 2^-53
constexpr double kFloor = 0.01;      // where a largest error of 0 (or below 0.01) is drawn
constexpr double kBound = 1;         // snell's promise, in units of 2^-53 (docs/EXACTNESS.md)

// Input classes in order of difficulty: the §4 table names the first one where a kernel fails.
const char* const kClassOrder[] = {"random",        "normal",         "same_index",
                                   "huge_tiny",     "grazing_1e-3",   "grazing_1e-7",
                                   "grazing_1e-11", "critical_1e-4",  "critical_1e-7",
                                   "critical_1e-10", "critical_1e-13", "critical_1e-15",
                                   "boundary"};

enum Kernel { textbook_float, textbook_double, certified_scalar, certified_batch, kernel_count };
const char* const kKernelName[] = {"textbook float", "textbook double", "snell certified, one call per ray",
                                   "snell certified, batch"};
const char* const kKernelShort[] = {"textbook float", "textbook double", "certified scalar",
                                    "certified batch"};

struct FloatCase {
  Vec3<float> d, n;
  float n1, n2;
};

// The textbook loops, compiled for AVX-512, AVX2 and baseline x86-64 (as refraction_bench does).
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
void textbook_float_loop(const FloatCase* in, std::size_t n, TextbookRefraction* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = snell::testing::textbook_refract(in[i].d, in[i].n, in[i].n1, in[i].n2);
}
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
void textbook_double_loop(const RefractionQuery* in, std::size_t n, TextbookRefraction* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = snell::testing::textbook_refract(in[i].d, in[i].n, in[i].n1, in[i].n2);
}
void certified_scalar_loop(const RefractionQuery* in, std::size_t n, Refraction<double>* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = snell::refract(in[i].d, in[i].n, in[i].n1, in[i].n2);
}

/// What a kernel answered for one case: its decision and T.
struct Answer {
  bool tir = false;
  Vec3d t{};
};

/// Runs kernel k over the queries (and their float copies) and returns the answers.
std::vector<Answer> run_kernel(Kernel k, const std::vector<RefractionQuery>& q,
                               const std::vector<FloatCase>& f) {
  std::vector<Answer> a(q.size());
  if (k == textbook_float || k == textbook_double) {
    std::vector<TextbookRefraction> out(q.size());
    if (k == textbook_float) textbook_float_loop(f.data(), f.size(), out.data());
    else textbook_double_loop(q.data(), q.size(), out.data());
    for (std::size_t i = 0; i < q.size(); ++i) a[i] = {out[i].tir, out[i].t};
  } else {
    std::vector<Refraction<double>> out(q.size());
    if (k == certified_scalar) certified_scalar_loop(q.data(), q.size(), out.data());
    else snell::refract(q, out);
    for (std::size_t i = 0; i < q.size(); ++i) a[i] = {!out[i].refracted(), out[i].direction};
  }
  return a;
}

/// The error of one answer (units of 2^-53), or -1 for a misclassification, or -2 when both
/// say TIR (nothing to compare).
double case_error(const OracleCase& c, const Answer& a) {
  if (a.tir != c.tir) return -1;
  if (c.tir) return -2;
  const double e = std::max({std::fabs(a.t.x - c.t.x), std::fabs(a.t.y - c.t.y), std::fabs(a.t.z - c.t.z)});
  if (!std::isfinite(a.t.x) || !std::isfinite(a.t.y) || !std::isfinite(a.t.z) || !(e == e)) return kCeiling;
  return std::min(e / kUnit, kCeiling);
}

struct Stats {
  int cases = 0, refracted = 0;   // refracted: the oracle's count
  int compared = 0;               // both refracted
  int over_bound = 0, tir_wrong = 0, non_finite = 0;
  double max_err = 0;
  double rate = 0, ratio = 0;     // refractions per second; rate / textbook double's
  double exact_fraction = 0;      // certified only: share of cases that took the exact fallback
};

/// Signed distance from the critical angle in radians (> 0: beyond it, the TIR side), in long
/// double: θi = atan2(|d×n|, |d·n|) and θc = atan2(n2, √((n1 − n2)(n1 + n2))) are both well
/// conditioned, and long double's 64-bit significand puts their difference within ~1e-18 rad —
/// under 1 % of the smallest distance charted (1e-16). NaN when n1 <= n2 (no critical angle).
double critical_distance(const OracleCase& c) {
  using L = long double;
  const L dx = c.d.x, dy = c.d.y, dz = c.d.z, nx = c.n.x, ny = c.n.y, nz = c.n.z;
  const L cx = dy * nz - dz * ny, cy = dz * nx - dx * nz, cz = dx * ny - dy * nx;
  const L s = std::sqrt(cx * cx + cy * cy + cz * cz), p = std::fabs(dx * nx + dy * ny + dz * nz);
  const L n1 = c.n1, n2 = c.n2;
  if (!(n1 > n2)) return NAN;
  // Lengths as large as 1e150 would overflow the squares in double, not in long double.
  const L theta_i = std::atan2(s, p), theta_c = std::atan2(n2, std::sqrt((n1 - n2) * (n1 + n2)));
  return double(theta_i - theta_c);
}

std::string err_cell(double e) { return e == kCeiling ? "2^54 (non-finite or ≥ 2)" : format_g(e, 3); }

}  // namespace

AtlasSection refraction_section(const AtlasContext& ctx) {
  AtlasSection sec;
  sec.title = "§1 Refraction kernels";
  const std::vector<OracleCase> oracle = snell::testing::load_refraction_oracle();

  // Classes in the fixed order, then any the oracle adds later.
  std::vector<std::string> classes(std::begin(kClassOrder), std::end(kClassOrder));
  std::map<std::string, std::vector<const OracleCase*>> by_class;
  for (const OracleCase& c : oracle) by_class[c.kind].push_back(&c);
  for (const auto& [k, v] : by_class)
    if (std::find(classes.begin(), classes.end(), k) == classes.end()) classes.push_back(k);
  classes.erase(std::remove_if(classes.begin(), classes.end(),
                               [&](const std::string& k) { return !by_class.count(k); }),
                classes.end());

  const int runs = ctx.quick ? 3 : 21;
  const double min_seconds = ctx.quick ? 0.002 : 0.05;
  constexpr std::size_t kBatch = 4096;

  std::map<std::string, Stats> stats[kernel_count];
  struct Point { double distance, err[kernel_count]; bool tir, wrong[kernel_count]; };
  std::vector<Point> near_critical;  // every case with n1 > n2 but huge_tiny, for §4
  int batch_mismatches = 0;

  for (const std::string& kind : classes) {
    const auto& cs = by_class[kind];
    std::vector<RefractionQuery> q;
    std::vector<FloatCase> f;
    for (const OracleCase* c : cs) {
      q.push_back({c->d, c->n, c->n1, c->n2});
      f.push_back({{float(c->d.x), float(c->d.y), float(c->d.z)},
                   {float(c->n.x), float(c->n.y), float(c->n.z)}, float(c->n1), float(c->n2)});
    }
    // Accuracy: every case once, through the same loops that are timed.
    std::vector<Answer> answers[kernel_count];
    for (int k = 0; k < kernel_count; ++k) {
      const auto before = exactness_counters();
      answers[k] = run_kernel(Kernel(k), q, f);
      const auto after = exactness_counters();
      Stats& s = stats[k][kind];
      s.cases = int(cs.size());
      const double fast = double(after.fast - before.fast), exact = double(after.exact - before.exact);
      if (k >= certified_scalar && fast + exact > 0) s.exact_fraction = exact / (fast + exact);
      for (std::size_t i = 0; i < cs.size(); ++i) {
        if (!cs[i]->tir) ++s.refracted;
        const double e = case_error(*cs[i], answers[k][i]);
        if (e == -1) { ++s.tir_wrong; continue; }
        if (e < 0) continue;
        ++s.compared;
        if (e == kCeiling) ++s.non_finite;
        if (e > kBound) ++s.over_bound;
        s.max_err = std::max(s.max_err, e);
      }
    }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const Answer &a = answers[certified_scalar][i], &b = answers[certified_batch][i];
      if (a.tir != b.tir || std::memcmp(&a.t, &b.t, sizeof a.t) != 0) ++batch_mismatches;
    }
    // Every case with a critical angle (n1 > n2) joins the distance analysis of §4, except the
    // huge/tiny vectors: float's failures there are overflow and underflow, not the angle (§1).
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (cs[i]->n1 > cs[i]->n2 && kind != "huge_tiny") {
        Point p{critical_distance(*cs[i]), {}, cs[i]->tir, {}};
        for (int k = 0; k < kernel_count; ++k) {
          p.err[k] = case_error(*cs[i], answers[k][i]);
          p.wrong[k] = p.err[k] == -1;
        }
        near_critical.push_back(p);
      }
    }

    // Throughput: the class's cases cycled to a batch of 4096, best of `runs` timing runs.
    std::vector<RefractionQuery> qb(kBatch);
    std::vector<FloatCase> fb(kBatch);
    for (std::size_t i = 0; i < kBatch; ++i) { qb[i] = q[i % q.size()]; fb[i] = f[i % f.size()]; }
    std::vector<TextbookRefraction> tout(kBatch);
    std::vector<Refraction<double>> cout_(kBatch);
    volatile double sink = 0;
    auto batch = [&](int k) {
      switch (Kernel(k)) {
        case textbook_float: textbook_float_loop(fb.data(), kBatch, tout.data()); sink = sink + tout[kBatch - 1].t.x; break;
        case textbook_double: textbook_double_loop(qb.data(), kBatch, tout.data()); sink = sink + tout[kBatch - 1].t.x; break;
        case certified_scalar: certified_scalar_loop(qb.data(), kBatch, cout_.data()); sink = sink + cout_[kBatch - 1].direction.x; break;
        default: snell::refract(qb, cout_); sink = sink + cout_[kBatch - 1].direction.x; break;
      }
    };
    // The kernels take turns, one timing run each, so that a busy spell on this shared machine
    // hits all of them alike and the ratios stay fair; each keeps its best run.
    for (int r = 0; r < runs; ++r)
      for (int k = 0; k < kernel_count; ++k)
        stats[k][kind].rate = std::max(stats[k][kind].rate,
                                       best_throughput([&] { batch(k); }, kBatch, 1, min_seconds));
    for (int k = 0; k < kernel_count; ++k)
      stats[k][kind].ratio = stats[k][kind].rate / stats[textbook_double][kind].rate;
    std::printf("  %-15s %5zu cases:", kind.c_str(), cs.size());
    for (int k = 0; k < kernel_count; ++k)
      std::printf("  %s %s/s err %s tir %d%s", kKernelShort[k], format_rate(stats[k][kind].rate).c_str(),
                  format_g(stats[k][kind].max_err).c_str(), stats[k][kind].tir_wrong, k + 1 < kernel_count ? ";" : "\n");
    std::fflush(stdout);
  }

  // Totals over all classes.
  Stats total[kernel_count];
  for (int k = 0; k < kernel_count; ++k)
    for (const auto& [kind, s] : stats[k]) {
      total[k].cases += s.cases;
      total[k].compared += s.compared;
      total[k].over_bound += s.over_bound;
      total[k].tir_wrong += s.tir_wrong;
      total[k].non_finite += s.non_finite;
      total[k].max_err = std::max(total[k].max_err, s.max_err);
    }

  // ---- files: the §1 table ----
  {
    std::ostringstream csv;
    csv << "class,kernel,cases,refracted (oracle),refractions per s,ratio to textbook double,"
           "max T error (2^-53),cases over 2^-53,TIR misclassified,non-finite T,exact fallback share\n";
    for (const std::string& kind : classes)
      for (int k = 0; k < kernel_count; ++k) {
        const Stats& s = stats[k][kind];
        csv << kind << "," << kKernelShort[k] << "," << s.cases << "," << s.refracted << ","
            << format_g(s.rate, 4) << "," << format_g(s.ratio, 3) << "," << format_g(s.max_err, 4)
            << "," << s.over_bound << "," << s.tir_wrong << "," << s.non_finite << ","
            << (k >= certified_scalar ? format_g(s.exact_fraction, 3) : "") << "\n";
      }
    write_text(ctx.files / "refraction_kernels.csv", csv.str());
    sec.files.push_back("atlas/refraction_kernels.csv");
  }

  // ---- chart 1: throughput against the largest error ----
  Chart c1;
  c1.title = "Refraction kernels: one point per oracle input class (a largest error of 0 is drawn at 0.01)";
  c1.x = {"throughput (refractions per second)", AxisScale::log};
  c1.y = {"largest error of T (units of 2^-53)", AxisScale::log};
  for (int k = 0; k < kernel_count; ++k) {
    ChartSeries& s = c1.series.emplace_back();
    s.name = kKernelName[k];
    s.style = SeriesStyle::points;
    for (const std::string& kind : classes)
      s.points.emplace_back(stats[k][kind].rate, std::max(stats[k][kind].max_err, kFloor));
  }
  write_chart_csv(c1, (ctx.files / "refraction_throughput_error.csv").string());
  sec.files.push_back("atlas/refraction_throughput_error.csv");
  if (ctx.png) {
    write_chart_png(c1, (ctx.files / "refraction_throughput_error.png").string(), 900, 600);
    sec.files.push_back("atlas/refraction_throughput_error.png");
  }

  // ---- §4: distance bins (half decades) and chart 2 ----
  // Bin 0: below 10^(lo/2) (the exactly critical boundary cases, whose computed distance is
  // rounding noise); bin b >= 1: [10^((lo + b - 1)/2), 10^((lo + b)/2)); the last one is open above.
  constexpr int kLoExp2 = -36, kHiExp2 = 1;
  constexpr int kBins = kHiExp2 - kLoExp2 + 1;
  struct Bin { int refracted = 0, tir = 0; double max_err[kernel_count] = {}; int wrong[kernel_count] = {}; bool any[kernel_count] = {}; };
  std::vector<Bin> bins(kBins);
  auto bin_lo = [&](int b) { return std::pow(10.0, (b - 1 + kLoExp2) / 2.0); };
  for (const Point& p : near_critical) {
    const double a = std::fabs(p.distance);
    if (!(a == a)) continue;
    int b = 0;
    if (a >= bin_lo(1)) b = std::clamp(int(std::floor(2 * std::log10(a))) - kLoExp2 + 1, 1, kBins - 1);
    Bin& bin = bins[b];
    (p.tir ? bin.tir : bin.refracted)++;
    for (int k = 0; k < kernel_count; ++k) {
      if (p.wrong[k]) ++bin.wrong[k];
      if (p.err[k] >= 0) { bin.any[k] = true; bin.max_err[k] = std::max(bin.max_err[k], p.err[k]); }
    }
  }
  auto bin_label = [&](int b) {
    if (b == 0) return "< " + format_g(bin_lo(1), 2);
    if (b == kBins - 1) return "≥ " + format_g(bin_lo(b), 2);
    return format_g(bin_lo(b), 2) + " … " + format_g(bin_lo(b + 1), 2);
  };
  Chart c2;
  c2.title = "T error against distance from the critical angle: largest per half decade (0 drawn at 0.01)";
  c2.x = {"distance from the critical angle, refracted side (rad)", AxisScale::log};
  c2.y = {"largest error of T (units of 2^-53)", AxisScale::log};
  const int chart_kernels[] = {textbook_float, textbook_double, certified_scalar};
  for (int k : chart_kernels) {
    ChartSeries& s = c2.series.emplace_back();
    s.name = k == certified_scalar ? "snell certified" : kKernelName[k];  // short: the legend sits on the data
    for (int b = 1; b < kBins - 1; ++b)
      if (bins[b].any[k] && bins[b].refracted > 0)
        s.points.emplace_back(std::sqrt(bin_lo(b) * bin_lo(b + 1)), std::max(bins[b].max_err[k], kFloor));
  }
  write_chart_csv(c2, (ctx.files / "refraction_near_critical.csv").string());
  sec.files.push_back("atlas/refraction_near_critical.csv");
  if (ctx.png) {
    write_chart_png(c2, (ctx.files / "refraction_near_critical.png").string(), 900, 600);
    sec.files.push_back("atlas/refraction_near_critical.png");
  }

  // ---- checks (the CTest run relies on them) ----
  for (int k : {certified_scalar, certified_batch}) {
    char line[256];
    std::snprintf(line, sizeof line, "%s: %d TIR misclassifications, largest T error %s x 2^-53 (bound %g), %d cases over it",
                  kKernelShort[k], total[k].tir_wrong, format_g(total[k].max_err, 4).c_str(), kBound, total[k].over_bound);
    const bool ok = total[k].tir_wrong == 0 && total[k].max_err <= kBound;
    std::printf("  check %s: %s\n", ok ? "ok" : "FAILED", line);
    if (!ok) sec.failed_checks.push_back(line);
  }
  std::printf("  check %s: certified batch bit-identical to scalar on all %zu cases (%d differ)\n",
              batch_mismatches == 0 ? "ok" : "FAILED", oracle.size(), batch_mismatches);
  if (batch_mismatches) sec.failed_checks.push_back("certified batch differs from the scalar form on " + std::to_string(batch_mismatches) + " cases");

  // ---- Markdown ----
  std::ostringstream md;
  md << "## §1 Refraction kernels\n\n"
     << "Inputs: the " << oracle.size() << " cases of `../shared/data/refraction/oracle.jsonl` "
     << "(exact answers: mpmath at 80 digits, the TIR decision at 400; classes as in "
     << "`../shared/data/README.md`). Kernels: the textbook formula of "
     << "`tests/core/textbook_refraction.hpp` (normalise d and n, k = 1 − η²(1 − c²), "
     << "T = η d̂ + (η c − √k) n̂) in **float** (the double inputs rounded to float, as a float "
     << "renderer would hold them) and in **double**, and snell's certified `refract()`, **one "
     << "call per ray** and in the **batch** form `refract(span, span)`.\n\n"
     << "- **Throughput**: each class's cases cycled into a batch of 4,096, best of " << runs
     << " timing runs of ≥ " << format_g(min_seconds * 1e3) << " ms each (steady clock, one "
     << "thread; the four kernels take turns run by run, so a busy spell on the machine hits all "
     << "alike); the textbook loops are compiled for AVX-512, AVX2 and baseline x86-64 "
     << "(`target_clones`, as in `refraction_bench`), like snell's batch kernel. *Ratio* is the "
     << "throughput over the textbook double loop's on the same class, same run.\n"
     << "- **Largest error of T**: over the cases that both the kernel and the oracle call "
     << "refracted, max over components i of |T_i − T_oracle,i| / 2⁻⁵³, where T_oracle is the "
     << "correctly rounded exact unit direction — the comparison `tests/core/refraction_test.cpp` "
     << "makes. snell's documented bound (docs/EXACTNESS.md) is **1** in these units (within 2⁻⁵³ "
     << "of exact, so at most one ulp from the correctly rounded value on [0.5, 1)). A non-finite "
     << "T counts as 2⁵⁴ (|ΔT_i| = 2, the most two unit vectors can differ). Accuracy is measured "
     << "on the same compiled loops that are timed — so the textbook figures are those of the "
     << "clone this machine runs: GCC contracts a·b + c into FMA in the AVX2 and AVX-512 clones, "
     << "which makes the textbook formula somewhat more accurate than the plain build of "
     << "`tests/core/refraction_test.cpp` (441 of the 2,540 refracted random cases over 2⁻⁵³ "
     << "there, docs/EXACTNESS.md).\n"
     << "- **TIR wrong**: cases whose decision (refracted or totally internally reflected) differs "
     << "from the oracle's exact one; they have no T error. *Over* counts cases with error > 1.\n\n";

  md << "![Throughput against largest error, per kernel and input class](atlas/refraction_throughput_error.png)\n\n"
     << "*Headline chart 1* (`atlas/refraction_throughput_error.png`, data in "
     << "`refraction_throughput_error.csv`): one point per kernel and class; x is throughput (log), "
     << "y the largest T error (log). A class whose largest error is 0 (or below 0.01) is drawn at "
     << "0.01 — the table gives the value.\n\n";

  md << "### All classes together\n\n"
     << md_row({"kernel", "cases", "largest T error (2⁻⁵³)", "cases over 2⁻⁵³", "TIR wrong", "non-finite T",
                "random: refractions/s", "ratio", "critical_1e-10: refractions/s", "ratio"})
     << md_row({"---", "---", "---", "---", "---", "---", "---", "---", "---", "---"});
  for (int k = 0; k < kernel_count; ++k) {
    const Stats& r = stats[k]["random"];
    const Stats& nc = stats[k]["critical_1e-10"];
    md << md_row({kKernelName[k], std::to_string(total[k].cases), err_cell(total[k].max_err),
                  std::to_string(total[k].over_bound), std::to_string(total[k].tir_wrong),
                  std::to_string(total[k].non_finite), format_rate(r.rate), format_g(r.ratio, 2),
                  format_rate(nc.rate), format_g(nc.ratio, 2)});
  }
  if (total[certified_scalar].max_err == 0 && total[certified_batch].max_err == 0)
    md << "\nIn this run every certified T was the correctly rounded exact value itself (error 0), "
       << "inside the promised 1.\n";
  md << "\n### Per input class (`atlas/refraction_kernels.csv`)\n\n"
     << md_row({"class", "cases (refracted)", "kernel", "refractions/s", "ratio to textbook double",
                "largest T error (2⁻⁵³)", "over 2⁻⁵³", "TIR wrong", "exact fallback"})
     << md_row({"---", "---", "---", "---", "---", "---", "---", "---", "---"});
  for (const std::string& kind : classes)
    for (int k = 0; k < kernel_count; ++k) {
      const Stats& s = stats[k][kind];
      md << md_row({k == 0 ? "**" + kind + "**" : "", k == 0 ? std::to_string(s.cases) + " (" + std::to_string(s.refracted) + ")" : "",
                    kKernelShort[k], format_rate(s.rate), format_g(s.ratio, 2), err_cell(s.max_err),
                    std::to_string(s.over_bound), std::to_string(s.tir_wrong),
                    k >= certified_scalar ? format_g(100 * s.exact_fraction, 2) + " %" : ""});
    }
  md << "\nThe certified batch form returned the scalar form's results bit for bit on "
     << (batch_mismatches == 0 ? "every case" : "all but " + std::to_string(batch_mismatches) + " cases")
     << ". The exact fallback (GMP/MPFR; *exact fallback* column: the share of a class's cases "
     << "that took it) ran for:";
  for (int k : {certified_scalar, certified_batch}) {
    md << " " << kKernelShort[k] << " —";
    bool any = false;
    for (const std::string& kind : classes)
      if (stats[k][kind].exact_fraction > 0) {
        md << (any ? "," : "") << " `" << kind << "` " << format_g(100 * stats[k][kind].exact_fraction, 2) << " %";
        any = true;
      }
    md << (any ? "" : " none") << (k == certified_scalar ? ";" : ".");
  }
  md << " Exactly critical inputs (K = 0, in `boundary`) can only be decided exactly.";
  bool batch_only = false;  // a class the batch form sends to the exact path more than the scalar
  for (const std::string& kind : classes)
    batch_only |= stats[certified_batch][kind].exact_fraction > stats[certified_scalar][kind].exact_fraction;
  if (batch_only)
    md << " Where the batch form takes the exact path and the scalar form does not (vectors "
       << "outside the vector kernel's range [2⁻⁶⁰, 2⁶⁰]: the batch hands such lanes to the exact "
       << "path, while the scalar form first rescales them by powers of two), its throughput falls "
       << "by two orders of magnitude; the results are still certified.";
  md << "\n\n";

  // §4
  md << "## §4 Where methods fail — refraction kernels\n\n"
     << "Classes in order of difficulty: " ;
  for (std::size_t i = 0; i < classes.size(); ++i) md << (i ? ", " : "") << "`" << classes[i] << "`";
  md << ". For each kernel, the first class in this order where T errors beyond 2⁻⁵³, non-finite "
     << "results or wrong TIR decisions appear, with the count in that class, and the totals "
     << "(`atlas/refraction_failures.csv`).\n\n"
     << md_row({"kernel", "first class with T error > 2⁻⁵³", "first class with a wrong TIR decision",
                "first class with a non-finite T", "over 2⁻⁵³ / TIR wrong / non-finite, all classes"})
     << md_row({"---", "---", "---", "---", "---"});
  std::ostringstream fcsv;
  fcsv << "kernel,first class over 2^-53,count,of refracted,first class TIR wrong,count,of cases,"
          "first class non-finite,count,total over 2^-53,total TIR wrong,total non-finite\n";
  for (int k = 0; k < kernel_count; ++k) {
    std::string cells[3], csvc[3];
    for (int what = 0; what < 3; ++what) {
      cells[what] = "none";
      csvc[what] = "none,0,0";
      for (const std::string& kind : classes) {
        const Stats& s = stats[k][kind];
        const int n = what == 0 ? s.over_bound : what == 1 ? s.tir_wrong : s.non_finite;
        const int of = what == 1 ? s.cases : s.compared;
        if (n > 0) {
          cells[what] = "`" + kind + "`: " + std::to_string(n) + " of " + std::to_string(of);
          csvc[what] = kind + "," + std::to_string(n) + "," + std::to_string(of);
          break;
        }
      }
    }
    md << md_row({kKernelName[k], cells[0], cells[1], cells[2],
                  std::to_string(total[k].over_bound) + " / " + std::to_string(total[k].tir_wrong) + " / " +
                      std::to_string(total[k].non_finite)});
    fcsv << kKernelShort[k] << "," << csvc[0] << "," << csvc[1] << "," << csvc[2].substr(0, csvc[2].rfind(','))
         << "," << total[k].over_bound << "," << total[k].tir_wrong << "," << total[k].non_finite << "\n";
  }
  write_text(ctx.files / "refraction_failures.csv", fcsv.str());
  sec.files.push_back("atlas/refraction_failures.csv");

  md << "\n![T error against distance from the critical angle](atlas/refraction_near_critical.png)\n\n"
     << "*Headline chart 2* (`atlas/refraction_near_critical.png`, data in "
     << "`refraction_near_critical.csv`): the inputs are every oracle case that has a critical "
     << "angle (n1 > n2) — the near-critical classes `critical_1e-4` … `critical_1e-15` and "
     << "`boundary` below 1e-3 rad, the random and grazing ones above; not the huge/tiny vectors, "
     << "whose float failures are overflow and underflow, not the angle — so each has its "
     << "exact T from the oracle (none is made up here). Each case's distance from the critical "
     << "angle is computed in long double as θi − θc, θi = atan2(|d×n|, |d·n|), "
     << "θc = atan2(n2, √((n1 − n2)(n1 + n2))): both are well conditioned, and with a 64-bit "
     << "significand each is within a few 1e-19 rad, so the distance is good to ~1e-18 rad — a "
     << "few per cent in the lowest half decade drawn, far less above; it only places a case on "
     << "the x axis. Cases are grouped in half decades of distance; each point is the largest "
     << "T error in its group, on the refracted side (beyond the critical angle there is no T; "
     << "wrong decisions there are in the table below). Errors of 0 are drawn at 0.01. snell's "
     << "batch form is bit-identical to the scalar one, so it is one series (\"snell certified\")"
     << (total[certified_scalar].max_err == 0
             ? "; where the legend hides the start of that series, it lies at 0.01 like the rest (every error 0: see the table)"
             : "")
     << ".\n\n"
     << md_row({"distance (rad)", "refracted / TIR cases", "textbook float: largest error, TIR wrong",
                "textbook double: largest error, TIR wrong", "certified: largest error, TIR wrong"})
     << md_row({"---", "---", "---", "---", "---"});
  std::ostringstream bcsv;
  bcsv << "distance from critical (rad) from,to,refracted,TIR";
  for (int k : chart_kernels) bcsv << "," << kKernelShort[k] << " max error," << kKernelShort[k] << " TIR wrong";
  bcsv << "\n";
  for (int b = 0; b < kBins; ++b) {
    const Bin& bin = bins[b];
    if (bin.refracted + bin.tir == 0) continue;
    std::vector<std::string> row = {bin_label(b), std::to_string(bin.refracted) + " / " + std::to_string(bin.tir)};
    bcsv << (b == 0 ? 0.0 : bin_lo(b)) << "," << (b == kBins - 1 ? std::string("") : format_g(bin_lo(b + 1), 6));
    bcsv << "," << bin.refracted << "," << bin.tir;
    for (int k : chart_kernels) {
      row.push_back((bin.any[k] && bin.refracted ? err_cell(bin.max_err[k]) : "—") + ", " + std::to_string(bin.wrong[k]));
      bcsv << "," << (bin.any[k] ? format_g(bin.max_err[k], 4) : "") << "," << bin.wrong[k];
    }
    bcsv << "\n";
    md << md_row(row);
  }
  write_text(ctx.files / "refraction_distance_bins.csv", bcsv.str());
  sec.files.push_back("atlas/refraction_distance_bins.csv");
  md << "\n(`atlas/refraction_distance_bins.csv`. The first row holds the exactly critical "
     << "boundary cases: their computed distance is rounding noise, and they are all TIR.)\n";

  sec.markdown = md.str();
  return sec;
}

}  // namespace snell::atlas
