// intersect_bench — ray–mesh intersection engines on the same meshes and the same rays, in one run
// (issue 3, section 6; the edge- and vertex-aimed rays of section 4). A comparison program that
// prints tables, not a Google Benchmark: the figures that matter are ratios between engines and
// counts of wrong answers, both of which need every engine in the same process.
//
//   intersect_bench [--max-subdivision K] [--rays N] [--repeat R] [--quick]
//
//   --max-subdivision K   meshes icosphere(k) for k in {5, 7, 8} with k <= K (default 8)
//   --rays N              size of the incoherent set (a) (default 10^6)
//   --repeat R            rounds of timed builds and passes over set (a), every engine in turn in
//                         each round; the best is kept, the machine being shared (default 3)
//   --quick               k = 5 only, 10^5 rays, for CI smoke runs (< 20 s)
//
// Engines (intersect_baselines.hpp): embree, embree-robust (Embree 3, float32), cgal (AABB_tree,
// Epick). Per mesh it prints:
//   1. build time (ms, wall clock, the best of --repeat rounds after a first build), bytes per triangle, Mrays/s of
//      first_hit on set (a) with 1 and 2 threads (TBB parallel_for over the rays, in a task_arena
//      of that many threads), the cores the 2-thread pass really got (CPU time / wall time), the
//      hits on (a), and the same Mrays/s through each engine's batch interface, 512 rays per
//      call (Engine::count_first_hits: snell Bvh::first_hits, Embree rtcIntersect1M, CGAL none);
//   2. the robustness counts on sets (b)-(d) (ray_sets.hpp) from each inside point c:
//        in  (1 crossing expected):  miss = 0 crossings, dup = more than 1,
//        out (2 crossings expected): odd = odd count (wrong parity), !=2 = any count but 2,
//        fh  = first_hit wrong: no hit, or |t - 1| > kTTolerance (t = 1 at the target, entry point
//              for the outside rays — so a leak at the entry shows as the exit hit, t ~ 3);
//      followed by the crossing-count histogram of every set where an engine was wrong, for all
//      its rays and for those exactly through the vertex or edge (in double);
//   3. ratios: every engine relative to embree-robust (build time, bytes, throughput ray by ray
//      and batch against batch) and throughput relative to cgal; then snell's batch against
//      embree-robust's rtcIntersect1 and cgal (the targets).
// The robustness sets are traced with 2 threads; their counts do not depend on the thread count.
#include "intersect_baselines.hpp"
#include "ray_sets.hpp"

#include <snell/geometry/icosphere.hpp>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

namespace {

using snell::Vec3d;
using snell::bench::AimedRays;
using snell::bench::Engine;
using snell::bench::Ray;
using Clock = std::chrono::steady_clock;

// A first hit at a target should have t = 1. Embree works in float32 (mesh and ray rounded, 2^-24
// relative each), so its t is off by ~1e-7; 1e-5 leaves a wide margin and still catches a hit on
// the far side of the mesh (t ~ 3 from outside) or on an unrelated face.
constexpr double kTTolerance = 1e-5;

struct Options {
  int max_subdivision = 8;
  std::size_t rays = 1'000'000;
  int repeat = 3;
};

constexpr const char* kUsage =
    "usage: intersect_bench [--max-subdivision K] [--rays N] [--repeat R] [--quick]\n";

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr, "intersect_bench: %s\n%s", message, kUsage);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> long long {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      char* end = nullptr;
      const long long v = std::strtoll(argv[++i], &end, 10);
      if (*end != '\0' || v < 1) usage(("bad value for " + a + ": " + argv[i]).c_str());
      return v;
    };
    if (a == "--quick") {
      o.max_subdivision = 5;
      o.rays = 100'000;
    } else if (a == "--max-subdivision") {
      o.max_subdivision = static_cast<int>(value());
    } else if (a == "--rays") {
      o.rays = static_cast<std::size_t>(value());
    } else if (a == "--repeat") {
      o.repeat = static_cast<int>(value());
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.max_subdivision < 5) usage("--max-subdivision must be at least 5");
  return o;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// ---- set (a): throughput -------------------------------------------------------------------------

struct Throughput {
  double mrays_per_s = 0;
  double cores = 0;  // process CPU time / wall time of the best pass: < threads when the shared
                     // machine's other core was busy (with someone else's work) during the pass
  std::size_t hits = 0;
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// batch: each TBB chunk of 512 rays goes to count_first_hits (the engine's batch interface);
// else to first_hit, ray by ray.
// One timed pass; the caller keeps the best of its rounds (keep_best).
Throughput first_hit_throughput(const Engine& e, const std::vector<Ray>& rays, int threads, bool batch) {
  tbb::task_arena arena(threads);
  Throughput pass;
  {
    std::atomic<std::size_t> hits{0};
    const double cpu0 = cpu_seconds();
    const auto t0 = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 512), [&](const auto& range) {
        std::size_t local = 0;
        if (batch) {
          local = e.count_first_hits(std::span<const Ray>(rays.data() + range.begin(), range.size()));
        } else {
          for (std::size_t i = range.begin(); i != range.end(); ++i)
            local += e.first_hit(rays[i].o, rays[i].d).has_value();
        }
        hits += local;
      });
    });
    const double s = ms_since(t0) * 1e-3, cpu = cpu_seconds() - cpu0;
    pass = {double(rays.size()) / s * 1e-6, cpu / s, hits};
  }
  return pass;
}
void keep_best(Throughput& best, const Throughput& pass) {
  if (pass.mrays_per_s > best.mrays_per_s) best = pass;
}

// ---- sets (b)-(d): robustness --------------------------------------------------------------------

constexpr int kHistogram = 9;  // crossing counts 0..7, and 8 for "8 or more"

struct Tally {
  std::array<std::size_t, kHistogram> crossings{};
  std::array<std::size_t, kHistogram> crossings_on_feature{};  // rays exactly through the feature
  std::size_t first_hit_wrong = 0;
};

Tally robustness(const Engine& e, const AimedRays& aimed) {
  const std::vector<Ray>& rays = aimed.rays;
  tbb::task_arena arena(2);
  tbb::combinable<Tally> partial;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 512), [&](const auto& range) {
      Tally& t = partial.local();
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const int c = e.count_crossings(rays[i].o, rays[i].d);
        ++t.crossings[std::min(c, kHistogram - 1)];
        if (aimed.exact_flags[i]) ++t.crossings_on_feature[std::min(c, kHistogram - 1)];
        const auto h = e.first_hit(rays[i].o, rays[i].d);
        t.first_hit_wrong += !h || std::abs(h->t - 1.0) > kTTolerance;
      }
    });
  });
  Tally total;
  partial.combine_each([&](const Tally& t) {
    for (int i = 0; i < kHistogram; ++i) {
      total.crossings[i] += t.crossings[i];
      total.crossings_on_feature[i] += t.crossings_on_feature[i];
    }
    total.first_hit_wrong += t.first_hit_wrong;
  });
  return total;
}

std::size_t count_not(const std::array<std::size_t, kHistogram>& h, int expected) {
  std::size_t n = 0;
  for (int i = 0; i < kHistogram; ++i) n += i == expected ? 0 : h[i];
  return n;
}
std::size_t count_not(const Tally& t, int expected) { return count_not(t.crossings, expected); }

void print_histogram(const std::array<std::size_t, kHistogram>& h) {
  for (int i = 0; i < kHistogram; ++i)
    if (h[i]) std::printf(" %s%d:%zu", i == kHistogram - 1 ? ">=" : "", i, h[i]);
}
std::size_t count_above(const Tally& t, int k) {
  std::size_t n = 0;
  for (int i = k + 1; i < kHistogram; ++i) n += t.crossings[i];
  return n;
}
std::size_t count_odd(const Tally& t) {
  std::size_t n = 0;
  for (int i = 1; i < kHistogram; i += 2) n += t.crossings[i];
  return n;  // 8 stands for "8 or more": counted as even, which only ever under-reports
}

// One robustness set: targets (vertices or edge midpoints) shot from inside or outside.
struct SetSpec {
  const char* name;  // "V-in", "E-in", "V-out", "E-out"
  bool edges;
  bool outside;
};
constexpr std::array<SetSpec, 4> kSets{{{"V-in", false, false},
                                        {"E-in", true, false},
                                        {"V-out", false, true},
                                        {"E-out", true, true}}};

struct Origin {
  const char* name;
  Vec3d c;
};
const std::array<Origin, 2> kOrigins{{{"centre", {0.0, 0.0, 0.0}}, {"off-centre", {1e-3, 2e-3, 3e-3}}}};

// ---- per engine, per mesh ------------------------------------------------------------------------

struct EngineResult {
  std::string name, bytes_note;
  double build_ms = 0;
  std::size_t bytes = 0;
  Throughput t1, t2;    // first_hit, ray by ray
  Throughput b1, b2;    // count_first_hits, 512 rays per call
  Tally sets[kOrigins.size()][kSets.size()];
};

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// The kernel's CPU pressure (share of time some runnable task waited for a CPU, last 10 s): the
// machine is shared, and another tenant's load does not show in our load average.
std::string cpu_pressure() {
  std::ifstream in("/proc/pressure/cpu");
  std::string some, avg10;
  if (!(in >> some >> avg10)) return "CPU pressure unknown";
  return "CPU pressure " + avg10.substr(avg10.find('=') + 1) + " % (avg10)";
}

using EngineFactory = std::function<std::unique_ptr<Engine>()>;

std::vector<EngineFactory> engine_factories() {
  std::vector<EngineFactory> engines;
  engines.push_back([] { return snell::bench::make_embree_engine(false); });
  engines.push_back([] { return snell::bench::make_embree_engine(true); });  // ratio reference
  engines.push_back([] { return snell::bench::make_cgal_engine(); });
  engines.push_back([] { return snell::bench::make_snell_engine(); });  // bench/intersect_snell.cpp
  return engines;
}

void print_mesh(int k, const snell::TriangleMesh& mesh, const snell::bench::Edges& edges,
                const snell::bench::Targets& midpoints, const Options& opt,
                const std::vector<EngineResult>& results,
                const std::size_t (&exact)[kOrigins.size()][kSets.size()],
                const std::size_t (&on_feature)[kOrigins.size()][kSets.size()],
                const std::size_t (&sizes)[kSets.size()]) {
  std::printf("\n== icosphere(%d): %zu triangles, %zu vertices, %zu edges, %s; midpoints exact: %zu/%zu ==\n",
              k, mesh.faces.size(), mesh.vertices.size(), edges.edges.size(),
              edges.closed ? "closed" : "NOT CLOSED", midpoints.exact, midpoints.points.size());

  std::printf("\n%-14s %10s %7s %10s %10s %6s %10s %10s %10s\n", "engine", "build ms", "B/tri",
              "Mray/s 1T", "Mray/s 2T", "cores", "hits (a)", "batch 1T", "batch 2T");
  for (const auto& r : results)
    std::printf("%-14s %10.1f %7.1f %10.2f %10.2f %6.2f %10zu %10.2f %10.2f\n", r.name.c_str(),
                r.build_ms, double(r.bytes) / double(mesh.faces.size()), r.t1.mrays_per_s,
                r.t2.mrays_per_s, r.t2.cores, r.t1.hits, r.b1.mrays_per_s, r.b2.mrays_per_s);
  std::printf("  (a) %zu incoherent rays, first hit, best of %d rounds (every engine in turn); cores = CPU time / wall time "
              "of the best 2-thread pass (< 2: the shared machine's other core was busy); batch = 512 "
              "rays per call of the engine's batch interface (snell Bvh::first_hits, Embree "
              "rtcIntersect1M incoherent, CGAL none: ray by ray)\n",
              opt.rays, opt.repeat);
  std::printf("  bytes:");
  for (const auto& r : results) std::printf(" %s %s;", r.name.c_str(), r.bytes_note.c_str());
  std::printf("\n");

  std::printf("\nrobustness: rays aimed exactly at every vertex (V, %zu) and edge midpoint (E, %zu)\n",
              sizes[0], sizes[1]);
  for (std::size_t o = 0; o < kOrigins.size(); ++o) {
    std::printf("  c = %-10s (%g, %g, %g): o + d == target exactly [and target exact]:", kOrigins[o].name,
                kOrigins[o].c.x, kOrigins[o].c.y, kOrigins[o].c.z);
    for (std::size_t s = 0; s < kSets.size(); ++s)
      std::printf(" %s %zu [%zu]", kSets[s].name, exact[o][s], on_feature[o][s]);
    std::printf("\n");
  }
  std::printf("\n%-14s %-10s | %-20s | %-20s | %-22s | %-22s\n", "", "", "V-in (1 expected)",
              "E-in (1 expected)", "V-out (2 expected)", "E-out (2 expected)");
  std::printf("%-14s %-10s | %6s %6s %6s | %6s %6s %6s | %6s %6s %6s | %6s %6s %6s\n", "engine",
              "origin", "miss", "dup", "fh", "miss", "dup", "fh", "odd", "!=2", "fh", "odd", "!=2",
              "fh");
  for (const auto& r : results)
    for (std::size_t o = 0; o < kOrigins.size(); ++o) {
      std::printf("%-14s %-10s |", r.name.c_str(), kOrigins[o].name);
      for (std::size_t s = 0; s < kSets.size(); ++s) {
        const Tally& t = r.sets[o][s];
        if (!kSets[s].outside)
          std::printf(" %6zu %6zu %6zu |", t.crossings[0], count_above(t, 1), t.first_hit_wrong);
        else
          std::printf(" %6zu %6zu %6zu |", count_odd(t), count_not(t, 2), t.first_hit_wrong);
      }
      std::printf("\n");
    }
  std::printf("  crossing-count histograms where an engine was wrong (count:rays):\n");
  bool any = false;
  for (const auto& r : results)
    for (std::size_t o = 0; o < kOrigins.size(); ++o)
      for (std::size_t s = 0; s < kSets.size(); ++s) {
        const Tally& t = r.sets[o][s];
        if (count_not(t, kSets[s].outside ? 2 : 1) == 0) continue;
        any = true;
        std::printf("    %-14s %-10s %-5s", r.name.c_str(), kOrigins[o].name, kSets[s].name);
        print_histogram(t.crossings);
        std::printf("   | exactly through the feature:");
        print_histogram(t.crossings_on_feature);
        std::printf("\n");
      }
  if (!any) std::printf("    (none)\n");

  const EngineResult* ref = nullptr;
  const EngineResult* cgal = nullptr;
  for (const auto& r : results) {
    if (r.name == "embree-robust") ref = &r;
    if (r.name == "cgal") cgal = &r;
  }
  if (!ref) return;
  std::printf("\nratios (engine / embree-robust; throughput also / cgal; > 1 = more time, bytes or speed;"
              " batch / embree-robust's batch)\n");
  std::printf("%-14s %9s %7s %10s %10s %10s %10s %12s %12s\n", "engine", "build", "bytes", "Mray/s 1T",
              "Mray/s 2T", "batch 1T", "batch 2T", "1T / cgal", "2T / cgal");
  for (const auto& r : results) {
    if (&r == ref) continue;
    std::printf("%-14s %8.2fx %6.2fx %9.2fx %9.2fx %9.2fx %9.2fx", r.name.c_str(),
                r.build_ms / ref->build_ms, double(r.bytes) / double(ref->bytes),
                r.t1.mrays_per_s / ref->t1.mrays_per_s, r.t2.mrays_per_s / ref->t2.mrays_per_s,
                r.b1.mrays_per_s / ref->b1.mrays_per_s, r.b2.mrays_per_s / ref->b2.mrays_per_s);
    if (cgal && &r != cgal)
      std::printf(" %11.2fx %11.2fx", r.t1.mrays_per_s / cgal->t1.mrays_per_s,
                  r.t2.mrays_per_s / cgal->t2.mrays_per_s);
    std::printf("\n");
  }
  if (cgal)
    std::printf("%-14s %9s %7s %10s %10s %10s %10s %11.2fx %11.2fx\n", "embree-robust", "", "", "", "",
                "", "", ref->t1.mrays_per_s / cgal->t1.mrays_per_s, ref->t2.mrays_per_s / cgal->t2.mrays_per_s);
  // The target reads snell against Embree robust's rtcIntersect1 (its single-ray call).
  for (const auto& r : results)
    if (r.name == "snell" && cgal)
      std::printf("snell batch / embree-robust rtcIntersect1: %.2fx 1T, %.2fx 2T; snell batch / cgal: "
                  "%.2fx 1T, %.2fx 2T\n",
                  r.b1.mrays_per_s / ref->t1.mrays_per_s, r.b2.mrays_per_s / ref->t2.mrays_per_s,
                  r.b1.mrays_per_s / cgal->t1.mrays_per_s, r.b2.mrays_per_s / cgal->t2.mrays_per_s);
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  const auto t_start = Clock::now();
  std::printf("intersect_bench: %s, %u hardware threads, load average %s, %s\n", cpu_model().c_str(),
              std::thread::hardware_concurrency(), load_average().c_str(), cpu_pressure().c_str());
  std::printf("Embree %s, CGAL %s; every engine traces the same double rays (Embree rounds them and "
              "the mesh to float32)\n",
              snell::bench::embree_version().c_str(), snell::bench::cgal_version().c_str());

  const std::vector<Ray> incoherent = snell::bench::incoherent_rays(opt.rays);


  for (const int k : {5, 7, 8}) {
    if (k > opt.max_subdivision) continue;
    const auto t_mesh = Clock::now();
    const snell::TriangleMesh mesh = snell::icosphere(k);
    const auto edges = snell::bench::unique_edges(mesh);
    const auto vertices = snell::bench::vertex_targets(mesh);
    const auto midpoints = snell::bench::edge_midpoint_targets(mesh, edges);
    std::fprintf(stderr, "[icosphere(%d) and targets: %.0f ms]\n", k, ms_since(t_mesh));

    const auto factories = engine_factories();
    std::vector<std::unique_ptr<Engine>> engines;
    std::vector<EngineResult> results(factories.size());
    // The builds and the passes are timed in rounds, every engine in turn in each round, and the
    // best of the rounds kept: on this shared machine a busy spell then slows every engine's
    // passes alike, rather than the ones that happened to run in it (the ratios, not the Mrays/s,
    // are what the bench is for). The builds timed follow a first one, each on a fresh engine:
    // the first in a process (or on a new Embree device) pays for starting TBB's workers and the
    // allocator's first pages — 5x the build time at k = 5 — which is not what an application
    // that builds many scenes sees. The last build of each engine is the one traced.
    for (std::size_t i = 0; i < factories.size(); ++i) {
      factories[i]()->build(mesh);
      results[i].build_ms = std::numeric_limits<double>::infinity();
      engines.push_back(nullptr);
    }
    const int rounds = std::max(opt.repeat, 1);
    for (int round = 0; round < rounds; ++round)
      for (std::size_t i = 0; i < factories.size(); ++i) {
        std::unique_ptr<Engine> fresh = factories[i]();
        const auto t0 = Clock::now();
        fresh->build(mesh);
        results[i].build_ms = std::min(results[i].build_ms, ms_since(t0));
        engines[i] = std::move(fresh);
      }
    for (int round = 0; round < rounds; ++round)
      for (std::size_t i = 0; i < factories.size(); ++i) {
        const Engine& e = *engines[i];
        EngineResult& r = results[i];
        keep_best(r.t1, first_hit_throughput(e, incoherent, 1, false));
        keep_best(r.t2, first_hit_throughput(e, incoherent, 2, false));
        keep_best(r.b1, first_hit_throughput(e, incoherent, 1, true));
        keep_best(r.b2, first_hit_throughput(e, incoherent, 2, true));
      }
    for (std::size_t i = 0; i < factories.size(); ++i) {
      EngineResult& r = results[i];
      r.name = engines[i]->name();
      r.bytes = engines[i]->bytes();
      r.bytes_note = engines[i]->bytes_note();
      std::fprintf(stderr, "[%s: build %.0f ms, (a) %.2f / %.2f Mrays/s, batch %.2f / %.2f]\n",
                   r.name.c_str(), r.build_ms, r.t1.mrays_per_s, r.t2.mrays_per_s, r.b1.mrays_per_s,
                   r.b2.mrays_per_s);
    }

    std::size_t exact[kOrigins.size()][kSets.size()] = {};
    std::size_t on_feature[kOrigins.size()][kSets.size()] = {};
    const std::size_t sizes[kSets.size()] = {vertices.points.size(), midpoints.points.size(),
                                             vertices.points.size(), midpoints.points.size()};
    for (std::size_t o = 0; o < kOrigins.size(); ++o)
      for (std::size_t s = 0; s < kSets.size(); ++s) {
        const auto& targets = kSets[s].edges ? midpoints : vertices;
        const AimedRays rays = kSets[s].outside
                                   ? snell::bench::aimed_from_outside(kOrigins[o].c, targets)
                                   : snell::bench::aimed_from_inside(kOrigins[o].c, targets);
        exact[o][s] = rays.exact;
        on_feature[o][s] = rays.exact_on_feature;
        for (std::size_t i = 0; i < engines.size(); ++i) {
          const auto t0 = Clock::now();
          results[i].sets[o][s] = robustness(*engines[i], rays);
          std::fprintf(stderr, "[%s %s %s: %.0f ms]\n", results[i].name.c_str(), kOrigins[o].name,
                       kSets[s].name, ms_since(t0));
        }
      }
    engines.clear();  // free the structures before the next, larger mesh

    print_mesh(k, mesh, edges, midpoints, opt, results, exact, on_feature, sizes);
    std::fflush(stdout);
  }
  std::printf("\ntotal %.1f s; at the end: load average %s, %s\n", ms_since(t_start) * 1e-3,
              load_average().c_str(), cpu_pressure().c_str());
  return 0;
}
