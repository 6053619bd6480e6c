// bvh_profile — snell's Bvh alone, for perf and quick iteration (intersect_bench runs every engine
// and the robustness sets; this runs one query loop and nothing else).
//
//   bvh_profile [K] [RAYS] [REPEAT] [OFFSET] [single|batch] [DISTINCT]
//
// Builds icosphere(K) (default 7) translated by (OFFSET, OFFSET, OFFSET) (default 0), traces RAYS
// (default 10^6) of intersect_bench's incoherent set (a), moved by the same offset, with first_hit
// on one thread REPEAT times (default 3), and prints the best of five build times, bytes per triangle, Mrays/s of
// each pass, hits, and the exactness counters per ray. batch (the default) traces the rays with
// first_hits calls of 512 rays (as intersect_bench's batch pass), single with one first_hit call
// per ray. DISTINCT (default: all) traces only the first DISTINCT rays, cycled to make RAYS: with
// a few hundred, what they touch stays in L2 (on icosphere 5, 256 ran faster than 16 or 4,096),
// but the branch predictor learns so short a cycle's paths too (a branchy loop ran 2.2 times
// faster with 256 cycled than on the whole set: docs/BENCHMARKS.md, "A correction these runs
// make"), so the gain is cache misses and mispredictions together; a mesh that stays in L2 for
// any rays (icosphere 3) measures the loop without cache misses. With 1 every branch is
// predicted, but that one ray is not the set's average (on icosphere 5 it takes 2,034
// instructions, the set 2,594).
#include "ray_sets.hpp"

#include <snell/core/bvh.hpp>
#include <snell/core/exactness.hpp>
#include <snell/geometry/icosphere.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <span>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const int k = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::size_t n = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1'000'000;
  const int repeat = argc > 3 ? std::atoi(argv[3]) : 3;
  const double s = argc > 4 ? std::atof(argv[4]) : 0.0;
  const bool batch = argc <= 5 || std::string(argv[5]) != "single";
  const std::size_t distinct = argc > 6 ? std::strtoull(argv[6], nullptr, 10) : 0;
  snell::TriangleMesh mesh = snell::icosphere(k);
  for (snell::Vec3d& v : mesh.vertices) v = v + snell::Vec3d{s, s, s};
  double build_ms = 1e300;  // the best of five builds, the machine being shared
  for (int b = 0; b < 5; ++b) {
    const auto t0 = Clock::now();
    const snell::Bvh scratch(mesh);
    build_ms = std::min(build_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  const snell::Bvh bvh(mesh);
  std::printf("icosphere %d (%zu faces), offset %g: build %.1f ms, %zu nodes, %.1f bytes/triangle, %s traversal\n", k,
              mesh.faces.size(), s, build_ms, bvh.node_count(),
              static_cast<double>(bvh.memory_bytes()) / static_cast<double>(mesh.faces.size()), bvh.traversal_isa());
  std::vector<snell::bench::Ray> rays = snell::bench::incoherent_rays(n);
  for (auto& r : rays) r.o = r.o + snell::Vec3d{s, s, s};
  if (distinct > 0)
    for (std::size_t i = distinct; i < rays.size(); ++i) rays[i] = rays[i % distinct];
  std::vector<snell::Ray> queries;  // made before the passes: only the tracing is timed
  queries.reserve(rays.size());
  for (const auto& r : rays) queries.push_back({r.o, r.d});
  constexpr std::size_t kChunk = 512;
  std::vector<std::optional<snell::Hit>> out(kChunk);
  for (int pass = 0; pass < repeat; ++pass) {
    snell::exactness_counters() = {};
    std::size_t hits = 0;
    // Also the thread's CPU time: on a shared machine, wall time counts the time preempted too.
    const auto cpu_now = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const double c1 = cpu_now();
    const auto t1 = Clock::now();
    if (batch) {
      // As intersect_bench's batch pass: kChunk rays a call, into an output that stays in cache
      // (one call over all 10^6 rays wrote ~100 MB of hits, and their allocation and zeroing
      // were timed too: 2.2 Mrays/s on icosphere 5 against 3.1 this way, below even one
      // first_hit call a ray).
      for (std::size_t b = 0; b < queries.size(); b += kChunk) {
        const std::size_t m = std::min(kChunk, queries.size() - b);
        bvh.first_hits(std::span<const snell::Ray>(queries.data() + b, m), std::span<std::optional<snell::Hit>>(out.data(), m));
        for (std::size_t j = 0; j < m; ++j) hits += out[j].has_value();
      }
    } else {
      for (const auto& r : rays) hits += bvh.first_hit({r.o, r.d}).has_value();
    }
    const double sec = std::chrono::duration<double>(Clock::now() - t1).count();
    const double cpu_sec = cpu_now() - c1;
    const auto& c = snell::exactness_counters();
    std::printf("pass %d: %.3f Mrays/s (%.3f per CPU second), %zu hits, per ray: %.4f predicate_exact, %.5f symbolic_ties\n",
                pass, static_cast<double>(n) / sec * 1e-6, static_cast<double>(n) / cpu_sec * 1e-6, hits,
                static_cast<double>(c.predicate_exact) / static_cast<double>(n),
                static_cast<double>(c.symbolic_ties) / static_cast<double>(n));
  }
}
