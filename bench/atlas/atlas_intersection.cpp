// bench/atlas/atlas_intersection.cpp — §2 (ray–triangle methods: throughput against misses,
// duplicates and the error in t, on random, edge-aimed and vertex-aimed rays, as the scene moves
// away from the origin) and the ray–triangle part of §4 (the first input class where each method
// goes wrong) of the atlas.
//
// Methods: Möller–Trumbore and watertight (Woop–Benthin–Wald) in float and double
// (bench/triangle_methods.hpp, each in the same small BVH), snell's certified Bvh, Embree 3
// default and robust, CGAL's AABB_tree (bench/intersect_baselines.hpp — the engines of
// intersect_bench, shared through the snell_intersect_engines library).
//
// Scene: icosphere(k) (k = 5 for --quick, 6 for the full run) translated by (s, s, s), s = 1, 1e3,
// 1e6 (vertices rounded to double after the translation; every method gets that same double mesh
// and rounds it as it must). Rays (bench/ray_sets.hpp), translated with the mesh:
//   random        incoherent_rays(n) + (s, s, s): from the sphere of radius 3, aimed into the ball;
//   edge-aimed    aimed_from_outside(centre, edge midpoints of the translated mesh), t = 1 at the
//                 midpoint, snapped so that o + d is the midpoint exactly where that is possible;
//   vertex-aimed  the same at every vertex.
// Truth: an aimed ray from outside through a convex closed mesh crosses it exactly twice (enter,
// leave) — by construction, whatever any method says. For random rays the truth is snell's exact
// decision (intersect.hpp: exact predicates, Simulation of Simplicity), since nothing else here
// is exact. t_exact: the exact rational t = ((a − o)·N) / (d·N), N = (b − a) × (c − a), of the plane
// of the exact nearest face (snell's exact first hit; at a vertex or an edge every face through it
// gives the same t), evaluated with GMP rationals from the double inputs — +, −, ×, ÷ on rationals
// are exact — and rounded to the nearest double (so t_exact is within 2^-53 relative of exact).
#include "atlas.hpp"

#include <snell/viz/chart.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#if SNELL_ATLAS_HAVE_ENGINES
#include "intersect_baselines.hpp"
#include "ray_sets.hpp"
#include "triangle_methods.hpp"

#include <snell/core/bvh.hpp>
#include <snell/geometry/icosphere.hpp>

#include <gmpxx.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#endif

namespace snell::atlas {

#if !SNELL_ATLAS_HAVE_ENGINES

AtlasSection intersection_section(const AtlasContext&) {
  AtlasSection sec;
  sec.title = "§2 Ray–triangle methods";
  sec.markdown =
      "## §2 Ray–triangle methods\n\nskipped: no Embree (this build has no Embree 3, TBB or CGAL "
      ">= 5.3, so the engines of `bench/intersect_baselines.hpp` are not built; install "
      "libembree-dev and libcgal-dev and reconfigure).\n";
  std::printf("  skipped: no Embree\n");
  return sec;
}

#else

namespace {

using snell::bench::Engine;
using snell::bench::Ray;

constexpr double kOffsets[] = {1.0, 1e3, 1e6};
const char* const kClassName[] = {"random", "edge-aimed", "vertex-aimed"};
constexpr int kClasses = 3;
constexpr double kRateFloor = 1.0;    // misses + duplicates per 1e6 rays: 0 is drawn at 1
constexpr double kErrorFloor = 1e-18; // relative t error: 0 is drawn at 1e-18
constexpr double kTErrorLimit = 1e-6; // §4: a relative t error above this counts as an error

struct MethodSpec {
  const char* name;
  std::function<std::unique_ptr<Engine>()> make;
};

std::vector<MethodSpec> methods() {
  using namespace snell::bench;
  return {{"Möller–Trumbore float", [] { return make_moller_trumbore_engine(true); }},
          {"Möller–Trumbore double", [] { return make_moller_trumbore_engine(false); }},
          {"watertight float", [] { return make_watertight_engine(true); }},
          {"watertight double", [] { return make_watertight_engine(false); }},
          {"snell certified", [] { return make_snell_engine(); }},
          {"Embree default", [] { return make_embree_engine(false); }},
          {"Embree robust", [] { return make_embree_engine(true); }},
          {"CGAL AABB tree", [] { return make_cgal_engine(); }}};
}
constexpr int kSnell = 4, kEmbreeRobust = 6;

/// One ray with its truth.
struct Case {
  Ray ray;
  int crossings = 0;                 ///< exact number of crossings
  std::uint32_t face = 0;            ///< exact nearest face (when crossings > 0)
  double t_exact = 0;                ///< nearest double to the exact t of that face's plane
  std::array<std::uint32_t, 2> feature{~0u, ~0u};  ///< vertex (one) or edge (two) aimed at
};

/// The exact t of face f's plane along the ray, rounded to the nearest double.
double exact_t(const Ray& r, const TriangleMesh& m, std::uint32_t f) {
  const auto q = [](const Vec3d& v) { return std::array<mpq_class, 3>{v.x, v.y, v.z}; };
  const auto a = q(m.vertices[m.faces[f][0]]), b = q(m.vertices[m.faces[f][1]]),
             c = q(m.vertices[m.faces[f][2]]), o = q(r.o), d = q(r.d);
  mpq_class ab[3], ac[3], ao[3];
  for (int i = 0; i < 3; ++i) ab[i] = b[i] - a[i], ac[i] = c[i] - a[i], ao[i] = a[i] - o[i];
  const mpq_class n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                          ab[0] * ac[1] - ab[1] * ac[0]};
  const mpq_class num = ao[0] * n[0] + ao[1] * n[1] + ao[2] * n[2];
  const mpq_class den = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
  const mpq_class t = num / den;
  // get_d truncates; take whichever neighbour is nearer.
  const double t0 = t.get_d();
  double best = t0;
  mpq_class best_err = abs(mpq_class(t0) - t);
  for (const double c2 : {std::nextafter(t0, -INFINITY), std::nextafter(t0, INFINITY)}) {
    const mpq_class e = abs(mpq_class(c2) - t);
    if (e < best_err) best = c2, best_err = e;
  }
  return best;
}

struct Stats {
  std::size_t rays = 0, missed = 0, duplicates = 0, parity = 0, no_hit = 0, wrong_face = 0;
  double rate = 0, max_t_error = 0;
  std::size_t failures() const { return missed + duplicates; }
  bool any_wrong() const {
    return missed || duplicates || parity || no_hit || wrong_face || max_t_error > kTErrorLimit;
  }
};

bool face_has(const TriangleMesh& m, std::uint32_t f, std::uint32_t v) {
  return m.faces[f][0] == v || m.faces[f][1] == v || m.faces[f][2] == v;
}

Stats measure(const Engine& e, const std::vector<Case>& cases, const TriangleMesh& mesh) {
  Stats s;
  s.rays = cases.size();
  for (const Case& c : cases) {
    const int n = e.count_crossings(c.ray.o, c.ray.d);
    s.missed += n < c.crossings;
    s.duplicates += n > c.crossings;
    s.parity += (n - c.crossings) % 2 != 0;
    const auto h = e.first_hit(c.ray.o, c.ray.d);
    if (c.crossings == 0) continue;
    if (!h) {
      ++s.no_hit;
      continue;
    }
    bool right = h->face == c.face;
    if (!right && c.feature[0] != ~0u)  // any face through the vertex or edge aimed at
      right = face_has(mesh, h->face, c.feature[0]) &&
              (c.feature[1] == ~0u || face_has(mesh, h->face, c.feature[1]));
    if (!right) {
      ++s.wrong_face;
      continue;
    }
    s.max_t_error = std::max(s.max_t_error, std::fabs(h->t - c.t_exact) / std::fabs(c.t_exact));
  }
  return s;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string offset_name(double s) { return s == 1 ? "1" : s == 1e3 ? "1e3" : "1e6"; }

}  // namespace

AtlasSection intersection_section(const AtlasContext& ctx) {
  AtlasSection sec;
  sec.title = "§2 Ray–triangle methods";
  const int level = ctx.quick ? 5 : 6;
  const std::size_t random_rays = ctx.quick ? 20'000 : 100'000;
  const int runs = ctx.quick ? 1 : 3;
  const double min_seconds = ctx.quick ? 0.02 : 0.1;
  const auto specs = methods();
  const int M = static_cast<int>(specs.size());
  constexpr int O = 3;

  // stats[method][offset][class]
  std::vector<std::array<std::array<Stats, kClasses>, O>> stats(M);
  std::size_t class_rays[O][kClasses] = {};
  std::size_t exact_on_feature[O][kClasses] = {};
  std::size_t t_exact_not_one = 0;  // self-check of t_exact: rays exactly through their target
  std::size_t faces = 0;
  const std::vector<Ray> random0 = snell::bench::incoherent_rays(random_rays);
  const std::string load_start = load_average();

  for (int oi = 0; oi < O; ++oi) {
    const double s = kOffsets[oi];
    const Vec3d centre{s, s, s};
    TriangleMesh mesh = snell::icosphere(level);
    for (Vec3d& v : mesh.vertices) v = v + centre;
    faces = mesh.faces.size();
    const auto edges = snell::bench::unique_edges(mesh);
    const auto vt = snell::bench::vertex_targets(mesh);
    const auto et = snell::bench::edge_midpoint_targets(mesh, edges);
    const auto er = snell::bench::aimed_from_outside(centre, et);
    const auto vr = snell::bench::aimed_from_outside(centre, vt);

    // Truth (see the file comment).
    const snell::Bvh truth(mesh);
    std::vector<Case> cases[kClasses];
    const auto add = [&](int k, const Ray& r, int expected, std::array<std::uint32_t, 2> feature,
                         bool exact) {
      Case c;
      c.ray = r;
      c.feature = feature;
      const auto all = truth.all_crossings({r.o, r.d});
      c.crossings = expected >= 0 ? expected : static_cast<int>(all.size());
      if (!all.empty()) {
        c.face = all.front().face;
        c.t_exact = exact_t(r, mesh, c.face);
        if (exact && c.t_exact != 1.0) ++t_exact_not_one;
      }
      cases[k].push_back(c);
    };
    for (const Ray& r : random0) add(0, {r.o + centre, r.d}, -1, {~0u, ~0u}, false);
    for (std::size_t i = 0; i < er.rays.size(); ++i)
      add(1, er.rays[i], 2, edges.edges[i], er.exact_flags[i]);
    for (std::size_t i = 0; i < vr.rays.size(); ++i)
      add(2, vr.rays[i], 2, {static_cast<std::uint32_t>(i), ~0u}, vr.exact_flags[i]);
    for (int k = 0; k < kClasses; ++k) class_rays[oi][k] = cases[k].size();
    exact_on_feature[oi][1] = er.exact_on_feature;
    exact_on_feature[oi][2] = vr.exact_on_feature;

    std::vector<std::unique_ptr<Engine>> engines;
    for (int m = 0; m < M; ++m) {
      engines.push_back(specs[m].make());
      engines[m]->build(mesh);
      for (int k = 0; k < kClasses; ++k) stats[m][oi][k] = measure(*engines[m], cases[k], mesh);
    }
    // The methods take turns, one timing run of each class each, as in §1: a slow spell of this
    // shared machine then lowers one run of every method rather than every run of one (timed
    // one method after another, snell's random rays read 0.40x and 0.56x Embree robust in two
    // runs minutes apart); each keeps its best run.
    std::size_t sink = 0;
    for (int r = 0; r < runs; ++r)
      for (int m = 0; m < M; ++m)
        for (int k = 0; k < kClasses; ++k) {
          const Engine& e = *engines[m];
          const std::vector<Case>& cs = cases[k];
          const double rate = best_throughput(
              [&] {
                for (const Case& c : cs) sink += e.first_hit(c.ray.o, c.ray.d).has_value();
              },
              cs.size(), 1, min_seconds);
          stats[m][oi][k].rate = std::max(stats[m][oi][k].rate, rate);
        }
    if (sink == 42) std::printf(" ");  // keep the timed calls
    std::printf("  offset %s: %d methods done\n", offset_name(s).c_str(), M);
    std::fflush(stdout);
  }

  const std::string load_end = load_average();

  // ---- CSV ----
  {
    std::ostringstream csv;
    csv << "method,offset,class,rays,rays_per_s,ratio_to_embree_robust,missed,duplicates,"
           "wrong_parity,no_hit,wrong_face,max_rel_t_error\n";
    for (int m = 0; m < M; ++m)
      for (int o = 0; o < O; ++o)
        for (int k = 0; k < kClasses; ++k) {
          const Stats& s = stats[m][o][k];
          csv << '"' << specs[m].name << "\"," << offset_name(kOffsets[o]) << ',' << kClassName[k]
              << ',' << s.rays << ',' << format_g(s.rate, 4) << ','
              << format_g(s.rate / stats[kEmbreeRobust][o][k].rate, 3) << ',' << s.missed << ','
              << s.duplicates << ',' << s.parity << ',' << s.no_hit << ',' << s.wrong_face << ','
              << format_g(s.max_t_error, 3) << '\n';
        }
    write_text(ctx.files / "intersection_methods.csv", csv.str());
    sec.files.push_back("atlas/intersection_methods.csv");
  }

  // ---- charts ----
  Chart c1;
  c1.title = "Ray-triangle methods: throughput against misses + duplicates";
  c1.x = {"first hits per second (one thread)", AxisScale::log};
  c1.y = {"misses + duplicates per 1e6 rays (0 drawn at 1)", AxisScale::log};
  Chart c2;
  c2.title = "Largest relative error in t against scene offset";
  c2.x = {"scene offset s (mesh centred at (s, s, s))", AxisScale::log};
  c2.y = {"max |t - t_exact| / t_exact (0 drawn at 1e-18)", AxisScale::log};
  for (int m = 0; m < M; ++m) {
    ChartSeries& a = c1.series.emplace_back();
    a.name = specs[m].name;
    a.style = SeriesStyle::points;
    ChartSeries& b = c2.series.emplace_back();
    b.name = specs[m].name;
    for (int o = 0; o < O; ++o) {
      double worst = 0;
      for (int k = 0; k < kClasses; ++k) {
        const Stats& s = stats[m][o][k];
        a.points.push_back({s.rate, std::max(kRateFloor, 1e6 * double(s.failures()) / double(s.rays))});
        worst = std::max(worst, s.max_t_error);
      }
      b.points.push_back({kOffsets[o], std::max(kErrorFloor, worst)});
    }
  }
  write_chart_csv(c1, (ctx.files / "intersection_throughput_failures.csv").string());
  sec.files.push_back("atlas/intersection_throughput_failures.csv");
  write_chart_csv(c2, (ctx.files / "intersection_t_error_offset.csv").string());
  sec.files.push_back("atlas/intersection_t_error_offset.csv");
  if (ctx.png) {
    write_chart_png(c1, (ctx.files / "intersection_throughput_failures.png").string(), 900, 600);
    sec.files.push_back("atlas/intersection_throughput_failures.png");
    write_chart_png(c2, (ctx.files / "intersection_t_error_offset.png").string(), 900, 600);
    sec.files.push_back("atlas/intersection_t_error_offset.png");
  }

  // ---- self-checks ----
  {
    std::size_t bad = 0;
    for (int o = 0; o < O; ++o)
      for (int k = 0; k < kClasses; ++k) {
        const Stats& s = stats[kSnell][o][k];
        bad += s.missed + s.duplicates + s.parity + s.no_hit + s.wrong_face;
      }
    char line[200];
    std::snprintf(line, sizeof line,
                  "snell certified: %zu misses, duplicates, parity or nearest-face errors over all "
                  "classes and offsets",
                  bad);
    std::printf("  check %s: %s\n", bad == 0 ? "ok" : "FAILED", line);
    if (bad) sec.failed_checks.push_back(line);
    std::snprintf(line, sizeof line,
                  "t_exact: %zu rays exactly through their target with exact t != 1", t_exact_not_one);
    std::printf("  check %s: %s\n", t_exact_not_one == 0 ? "ok" : "FAILED", line);
    if (t_exact_not_one) sec.failed_checks.push_back(line);
  }

  // ---- Markdown ----
  std::ostringstream md;
  md << "## §2 Ray–triangle methods\n\n"
     << "Scene: `icosphere(" << level << ")` (" << faces << " triangles, radius 1) translated by "
     << "(s, s, s) for s = 1, 1e3 and 1e6 — the vertices rounded to double after the translation, "
     << "the rays translated with it. Ray classes (`bench/ray_sets.hpp`, as in `intersect_bench`): "
     << "**random** — " << random_rays << " rays from the sphere of radius 3 around the centre aimed "
     << "at points uniform in the unit ball; **edge-aimed** — one ray from outside through every "
     << "edge midpoint towards the centre, t = 1 at the midpoint; **vertex-aimed** — the same "
     << "through every vertex. The aimed origins are snapped so that o + d is the target exactly "
     << "where possible (rays exactly through their edge or vertex, in double, at s = 1 / 1e3 / "
     << "1e6: edge-aimed";
  for (int o = 0; o < O; ++o) md << (o ? " / " : " ") << exact_on_feature[o][1];
  md << " of " << class_rays[0][1] << ", vertex-aimed";
  for (int o = 0; o < O; ++o) md << (o ? " / " : " ") << exact_on_feature[o][2];
  md << " of " << class_rays[0][2] << "); the others pass within an ulp or so of it.\n\n"
     << "Methods: **Möller–Trumbore** (Möller & Trumbore 1997, the published non-culling test with "
     << "its EPSILON = 1e-6 on the determinant) and **watertight** (Woop, Benthin & Wald 2013, "
     << "with the paper's fallback to double when an edge function is 0 in float) in float and in "
     << "double, both in one small BVH whose boxes hold the triangles exactly and whose slab test "
     << "is widened (so that which faces are hit is the triangle test's decision; "
     << "`bench/triangle_methods.hpp`); the float variants round mesh and ray to float, as a float "
     << "renderer would hold them. **snell certified** is `snell::Bvh` (exact predicates, "
     << "Simulation of Simplicity). **Embree default / robust** (Embree 3, float32; robust = "
     << "`RTC_SCENE_FLAG_ROBUST`) and **CGAL AABB tree** (Epick, exact `do_intersect` for the "
     << "crossing count, the first hit constructed in double) are the engines of `intersect_bench` "
     << "(`bench/intersect_baselines.hpp`).\n\n"
     << "- **Truth.** An aimed ray from outside crosses the (convex, closed) mesh exactly twice, "
     << "by construction. For random rays the truth is snell's exact decision, the only exact one "
     << "here. **t_exact** is the exact t of the plane of the exact nearest face, "
     << "((a − o)·N) / (d·N) with N = (b − a) × (c − a), computed in GMP rationals from the double "
     << "inputs (rational +, −, ×, ÷ are exact) and rounded to the nearest double; every ray "
     << "exactly through its target had t_exact = 1 exactly (a self-check).\n"
     << "- **Missed / duplicates**: rays whose crossing count (every hit along the ray, each face "
     << "once) is below / above the truth; *parity*: the count's parity is wrong (an inside/outside "
     << "test would be wrong). *No hit*: `first_hit` found nothing on a ray that crosses; *wrong "
     << "face*: it returned a face that is neither the exact nearest one nor (aimed rays) one "
     << "through the vertex or edge aimed at — typically the far side, after a leak at the entry. "
     << "**t error**: max |t − t_exact| / t_exact over the first hits on a right face.\n"
     << "- **Throughput**: `first_hit` over the class's rays, one thread, best of " << runs
     << " run(s) of ≥ " << format_g(1000 * min_seconds, 3) << " ms, the methods and classes taking turns (a "
     << "round times each once); *ratio* is over Embree "
     << "robust's on the same class and offset. Throughput is the engine's (BVH and test); the "
     << "textbook tests share one simple BVH, far less tuned than Embree's, so their ratios "
     << "understate the tests themselves. Load average (1, 5, 15 min) at the start of this "
     << "section " << load_start << ", at its end " << load_end << " (2 cores, shared).\n\n";
  md << "![Throughput against misses + duplicates](atlas/intersection_throughput_failures.png)\n\n"
     << "*Headline chart 2* (`atlas/intersection_throughput_failures.png`, data in "
     << "`intersection_throughput_failures.csv`): one point per method, class and offset; x the "
     << "throughput (log), y misses + duplicates per 10⁶ rays (log; **0 is drawn at 1** — with "
     << class_rays[0][2] << "–" << class_rays[0][1] << " rays per class, one failure is "
     << format_g(1e6 / double(class_rays[0][1]), 2) << "–" << format_g(1e6 / double(class_rays[0][2]), 2)
     << " per 10⁶).\n\n";

  md << "### Per method, class and offset (`atlas/intersection_methods.csv`)\n\n"
     << "| method | offset | class | rays/s | ratio | missed | dup | parity | no hit | wrong face | max t error |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (int m = 0; m < M; ++m)
    for (int o = 0; o < O; ++o)
      for (int k = 0; k < kClasses; ++k) {
        const Stats& s = stats[m][o][k];
        md << md_row({o == 0 && k == 0 ? std::string("**") + specs[m].name + "**" : "",
                      k == 0 ? offset_name(kOffsets[o]) : "", kClassName[k], format_rate(s.rate),
                      format_g(s.rate / stats[kEmbreeRobust][o][k].rate, 2), std::to_string(s.missed),
                      std::to_string(s.duplicates), std::to_string(s.parity), std::to_string(s.no_hit),
                      std::to_string(s.wrong_face), format_g(s.max_t_error, 2)});
      }
  md << "\n![Error in t against offset](atlas/intersection_t_error_offset.png)\n\n"
     << "(`atlas/intersection_t_error_offset.png`, data in `intersection_t_error_offset.csv`: per "
     << "method the largest relative t error over the three classes at each offset, log–log; **0 "
     << "is drawn at 1e-18**. Errors at the level of 1e-16 are at the resolution of t_exact, "
     << "itself rounded to double.)\n\n";

  // ---- §4 ----
  md << "## §4 Where methods fail — ray–triangle methods\n\n"
     << "Input classes in order of difficulty: offset 1 random, edge-aimed, vertex-aimed, then the "
     << "same at 1e3 and at 1e6. For each method the first class where anything goes wrong — a "
     << "missed or duplicate crossing, wrong parity, no hit, a wrong nearest face, or a relative t "
     << "error above " << format_g(kTErrorLimit) << " — with its counts, and the totals over all "
     << "nine classes.\n\n"
     << "| method | first failing class | rays | missed | dup | parity | no hit | wrong face | max t error | all classes: missed / dup / wrong face |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::ostringstream fcsv;
  fcsv << "method,first_failing_offset,first_failing_class,rays,missed,duplicates,wrong_parity,"
          "no_hit,wrong_face,max_rel_t_error\n";
  for (int m = 0; m < M; ++m) {
    std::size_t tm = 0, td = 0, tw = 0;
    int fo = -1, fk = -1;
    for (int o = 0; o < O; ++o)
      for (int k = 0; k < kClasses; ++k) {
        const Stats& s = stats[m][o][k];
        tm += s.missed, td += s.duplicates, tw += s.wrong_face;
        if (fo < 0 && s.any_wrong()) fo = o, fk = k;
      }
    const std::string totals = std::to_string(tm) + " / " + std::to_string(td) + " / " + std::to_string(tw);
    if (fo < 0) {
      md << md_row({specs[m].name, "none", "", "", "", "", "", "", "", totals});
      fcsv << '"' << specs[m].name << "\",,,,,,,,,\n";
      continue;
    }
    const Stats& s = stats[m][fo][fk];
    md << md_row({specs[m].name, offset_name(kOffsets[fo]) + " " + kClassName[fk], std::to_string(s.rays),
                  std::to_string(s.missed), std::to_string(s.duplicates), std::to_string(s.parity),
                  std::to_string(s.no_hit), std::to_string(s.wrong_face), format_g(s.max_t_error, 2),
                  totals});
    fcsv << '"' << specs[m].name << "\"," << offset_name(kOffsets[fo]) << ',' << kClassName[fk] << ','
         << s.rays << ',' << s.missed << ',' << s.duplicates << ',' << s.parity << ',' << s.no_hit
         << ',' << s.wrong_face << ',' << format_g(s.max_t_error, 3) << '\n';
  }
  write_text(ctx.files / "intersection_failures.csv", fcsv.str());
  sec.files.push_back("atlas/intersection_failures.csv");
  md << "\n(`atlas/intersection_failures.csv`.)\n";
  sec.markdown = md.str();
  return sec;
}

#endif

}  // namespace snell::atlas
