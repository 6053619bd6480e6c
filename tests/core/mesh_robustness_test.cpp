// The robustness sweep of issue 3, section 4, on closed meshes with shared vertices:
//  - rays from inside points aimed exactly at every vertex and every edge midpoint, and rays
//    from outside through the same points: 0 misses, 0 duplicate hits, crossing parity right;
//  - secondary rays (reflected and refracted) spawned from hits: 0 hits on the face they leave;
//  - the baseline and the x86-64-v3 (AVX2) traversals give the same answers, bit for bit;
// at the origin, translated by (1e3, 1e3, 1e3) and (1e6, 1e6, 1e6), and scaled by 1e-3.
//
// Exact targets: after placement every vertex coordinate is rounded to 49 significant bits
// (relative to the placement's largest coordinate), so that the sum of two coordinates is exact
// and every edge midpoint (a + b)/2 is a double. The mesh stays closed and its vertices shared.
#include <snell/core/bvh.hpp>
#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>
#include <snell/geometry/bumpy_sphere.hpp>
#include <snell/geometry/icosphere.hpp>
#include <snell/geometry/thin_shell.hpp>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

namespace {

using snell::Bvh;
using snell::Ray;
using snell::TriangleMesh;
using snell::Vec3d;

struct Placement {
  std::string name;
  double scale;
  Vec3d offset;
};
const Placement kPlacements[] = {
    {"origin", 1.0, {0, 0, 0}},
    {"1e3", 1.0, {1e3, 1e3, 1e3}},
    {"1e6", 1.0, {1e6, 1e6, 1e6}},
    {"scale 1e-3", 1e-3, {0, 0, 0}},
};

// Place the unit mesh and round every coordinate to a multiple of 2^(e - 48), e the exponent of
// the largest coordinate: at most 49 significant bits, so a + b is exact.
TriangleMesh place(TriangleMesh m, const Placement& p) {
  double biggest = 0;
  for (auto& v : m.vertices) {
    v = v * p.scale + p.offset;
    biggest = std::max({biggest, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  }
  const double grid = std::ldexp(1.0, std::ilogb(biggest) - 48);
  for (auto& v : m.vertices)
    for (std::size_t i = 0; i < 3; ++i) v[i] = std::nearbyint(v[i] / grid) * grid;
  return m;
}

std::vector<Vec3d> targets(const TriangleMesh& m) {
  std::vector<Vec3d> out = m.vertices;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  for (const auto& [a, b] : edges) {
    const Vec3d mid = (m.vertices[a] + m.vertices[b]) * 0.5;
    for (std::size_t i = 0; i < 3; ++i)  // exact by construction (see place()); check it
      EXPECT_EQ(mid[i] * 2 - m.vertices[a][i], m.vertices[b][i]);
    out.push_back(mid);
  }
  return out;
}

struct Tally {
  std::atomic<long> rays{0}, misses{0}, duplicates{0}, bad_parity{0}, spawned{0}, self_hits{0};
};

void sweep(const std::string& name, const TriangleMesh& unit, const Placement& placement) {
  const TriangleMesh mesh = place(unit, placement);
  const Bvh bvh(mesh);
  ASSERT_EQ(bvh.check_bounds(), "") << name << " " << placement.name;  // boxes contain their faces
  const std::vector<Vec3d> aim = targets(mesh);
  const Vec3d centre = placement.offset;
  const Vec3d off_centre = centre + Vec3d{1e-3, 2e-3, 3e-3} * placement.scale;
  Tally tally;
  tbb::parallel_for(std::size_t{0}, aim.size(), [&](std::size_t i) {
    const Vec3d& target = aim[i];
    for (const Vec3d& inside : {centre, off_centre}) {
      // From inside: exactly one crossing, leaving.
      const Ray ray{inside, target - inside};
      const auto hits = bvh.all_crossings(ray);
      ++tally.rays;
      if (hits.empty()) ++tally.misses;
      if (hits.size() > 1) ++tally.duplicates;
      if (hits.size() == 1 && hits[0].entering) ++tally.bad_parity;
      // From outside through the same point: an even number of crossings, alternating.
      const Vec3d outside = target + (target - inside);
      const auto through = bvh.all_crossings({outside, inside - outside});
      ++tally.rays;
      bool alternating = through.size() % 2 == 0 && !through.empty();
      for (std::size_t k = 0; k < through.size(); ++k)
        alternating = alternating && through[k].entering == (k % 2 == 0);
      if (!alternating) ++tally.bad_parity;
      // Secondary rays from the hit: reflected (back inside) and refracted (out of glass n = 1.5
      // into air, or reflected internally): neither may hit the face it leaves, first.
      if (hits.size() != 1) continue;
      const auto& f = mesh.faces[hits[0].face];
      const Vec3d N = snell::cross(mesh.vertices[f[1]] - mesh.vertices[f[0]],
                                   mesh.vertices[f[2]] - mesh.vertices[f[0]]);
      const auto light = snell::interact(ray.direction, N, 1.5, 1.0);
      for (const Vec3d& dir : {light.reflected, light.refraction.direction}) {
        if (dir == Vec3d{0, 0, 0}) continue;  // TIR: no transmitted ray
        const Ray next = snell::spawn(hits[0], mesh, dir);
        ++tally.spawned;
        const auto again = bvh.first_hit(next);
        if (again && again->face == hits[0].face) ++tally.self_hits;
      }
    }
  });
  std::printf("  %-22s %-10s %7ld rays: %ld misses, %ld duplicates, %ld bad parity; %ld spawned, %ld self-hits\n",
              name.c_str(), placement.name.c_str(), tally.rays.load(), tally.misses.load(),
              tally.duplicates.load(), tally.bad_parity.load(), tally.spawned.load(),
              tally.self_hits.load());
  EXPECT_EQ(tally.misses, 0) << name << " " << placement.name;
  EXPECT_EQ(tally.duplicates, 0) << name << " " << placement.name;
  EXPECT_EQ(tally.bad_parity, 0) << name << " " << placement.name;
  EXPECT_EQ(tally.self_hits, 0) << name << " " << placement.name;
  EXPECT_GT(tally.spawned, tally.rays / 4);
}

class MeshRobustness : public ::testing::TestWithParam<int> {};

TEST_P(MeshRobustness, Icosphere5VertexAndEdgeAimedRays) {
  const Placement& p = kPlacements[GetParam()];
  sweep("icosphere 5", snell::icosphere(5), p);
}

TEST_P(MeshRobustness, Icosphere7VertexAndEdgeAimedRays) {
  const Placement& p = kPlacements[GetParam()];
  sweep("icosphere 7", snell::icosphere(7), p);
}

TEST_P(MeshRobustness, BumpySphereVertexAndEdgeAimedRays) {
  // Not symmetric, not convex: radius 1 ± 0.15 with smooth bumps (star-shaped about the centre).
  const Placement& p = kPlacements[GetParam()];
  sweep("bumpy sphere 5", snell::bumpy_sphere(5, 1.0, 0.15, 7), p);
}

TEST_P(MeshRobustness, ThinShellHitsComeInTheRightOrder) {
  // Two concentric spheres 1e-6 apart (the inner one faces into the cavity). From the centre,
  // along random directions and exactly through every vertex of the outer sphere: first the inner
  // sphere entering the solid, then the outer one leaving it, t_inner < t_outer; from outside,
  // outer (entering), inner (leaving), inner (entering), outer (leaving).
  const Placement& p = kPlacements[GetParam()];
  const TriangleMesh mesh = place(snell::thin_shell(5, 1.0, 1e-6), p);
  const Bvh bvh(mesh);
  const std::uint32_t outer_faces = std::uint32_t(mesh.faces.size() / 2);
  const Vec3d centre = p.offset;
  std::atomic<long> wrong{0}, rays{0};
  const std::size_t outer_vertices = mesh.vertices.size() / 2;
  tbb::parallel_for(std::size_t{0}, outer_vertices, [&](std::size_t i) {
    const Vec3d dir = mesh.vertices[i] - centre;
    const auto from_centre = bvh.all_crossings({centre, dir});
    ++rays;
    const bool ok = from_centre.size() == 2 && from_centre[0].face >= outer_faces &&
                    from_centre[0].entering && from_centre[1].face < outer_faces &&
                    !from_centre[1].entering && from_centre[0].t < from_centre[1].t;
    if (!ok) ++wrong;
    const Vec3d outside = centre + dir * 2.0;
    const auto through = bvh.all_crossings({outside, centre - outside});
    ++rays;
    const bool ok2 = through.size() == 4 && through[0].face < outer_faces && through[0].entering &&
                     through[1].face >= outer_faces && !through[1].entering &&
                     through[2].face >= outer_faces && through[2].entering &&
                     through[3].face < outer_faces && !through[3].entering;
    if (!ok2) ++wrong;
  });
  std::printf("  thin shell 5 (gap 1e-6) %-10s %ld rays, %ld in the wrong order or count\n",
              p.name.c_str(), rays.load(), wrong.load());
  EXPECT_EQ(wrong, 0);
}

// Bit by bit: every field, doubles compared by their bits (a NaN equals itself, -0 differs from +0).
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_hit(const snell::Hit& a, const snell::Hit& b) {
  return a.face == b.face && same_bits(a.t, b.t) && same_bits(a.t_error, b.t_error) &&
         same_bits(a.point.x, b.point.x) && same_bits(a.point.y, b.point.y) && same_bits(a.point.z, b.point.z) &&
         same_bits(a.point_error, b.point_error) && same_bits(a.plane_error, b.plane_error) &&
         a.entering == b.entering;
}
bool same_hit(const std::optional<snell::Hit>& a, const std::optional<snell::Hit>& b) {
  return a.has_value() == b.has_value() && (!a || same_hit(*a, *b));
}

TEST_P(MeshRobustness, BaselineAndAvx2TraversalsGiveTheSameAnswers) {
  // The queries' loops are compiled for the baseline and for x86-64-v3 (AVX2 box tests), the
  // latter used where the CPU has it; the robustness sweeps above run on that one. The two must
  // give the same answers to the bit, for every query, on the sweeps' rays (through every vertex
  // and edge midpoint, from inside and outside), random rays, rays along the axes (zero direction
  // components: infinite and NaN slab distances) and rays with a bounded (t_min, t_max].
  const Placement& p = kPlacements[GetParam()];
  for (const auto& [name, unit] : {std::pair<std::string, TriangleMesh>{"icosphere 5", snell::icosphere(5)},
                                   {"bumpy sphere 5", snell::bumpy_sphere(5, 1.0, 0.15, 7)}}) {
    const TriangleMesh mesh = place(unit, p);
    const Bvh avx2(mesh), baseline(mesh, {.allow_avx2 = false});
    ASSERT_STREQ(baseline.traversal_isa(), "baseline");
    if (std::string(avx2.traversal_isa()) == "baseline")
      GTEST_SKIP() << "this CPU has no x86-64-v3: there is one traversal only";
    std::vector<Ray> rays;
    const Vec3d centre = p.offset;
    for (const Vec3d& target : targets(mesh)) {
      rays.push_back({centre, target - centre});
      rays.push_back({target * 2.0 - centre, centre - target});
    }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uniform(-1, 1);
    for (int i = 0; i < 4000; ++i) {
      const Vec3d from{uniform(rng), uniform(rng), uniform(rng)}, to{uniform(rng), uniform(rng), uniform(rng)};
      rays.push_back({centre + from * (3 * p.scale), to * p.scale - from * (3 * p.scale)});
    }
    for (const Vec3d& d : {Vec3d{1, 0, 0}, Vec3d{0, -1, 0}, Vec3d{0, 0, 1}, Vec3d{1, 1, 0}, Vec3d{0, -1, 1}})
      for (double x : {-0.5, 0.0, 0.25})
        rays.push_back({centre + Vec3d{x, 0.5 * x, -x} * p.scale, d});
    // Bounded intervals, some ending before the hit: every third of the last 2,000 rays above.
    const std::size_t unbounded = rays.size();
    for (std::size_t i = 0; i < 2000; i += 3) {
      Ray r = rays[unbounded - 1 - i];
      r.t_min = 0.2, r.t_max = 0.4 + 1e-4 * static_cast<double>(i);
      rays.push_back(r);
    }
    std::vector<std::optional<snell::Hit>> batch_avx2(rays.size()), batch_baseline(rays.size());
    avx2.first_hits(rays, batch_avx2);
    baseline.first_hits(rays, batch_baseline);
    std::atomic<long> hits{0};
    std::vector<char> differs(rays.size(), 0);
    tbb::parallel_for(std::size_t{0}, rays.size(), [&](std::size_t i) {
      const auto one = baseline.first_hit(rays[i]);
      hits += one.has_value();
      const auto all_avx2 = avx2.all_crossings(rays[i]), all_baseline = baseline.all_crossings(rays[i]);
      bool same = same_hit(avx2.first_hit(rays[i]), one) && same_hit(batch_avx2[i], one) &&
                  same_hit(batch_baseline[i], one) && avx2.any_hit(rays[i]) == baseline.any_hit(rays[i]) &&
                  all_avx2.size() == all_baseline.size();
      for (std::size_t k = 0; same && k < all_avx2.size(); ++k) same = same_hit(all_avx2[k], all_baseline[k]);
      differs[i] = !same;
    });
    long different = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (differs[i] && ++different <= 5) ADD_FAILURE() << name << " " << p.name << ": ray " << i << " " << rays[i] << " differs";
    std::printf("  %-22s %-10s %zu rays, %ld hits: %ld answers differ between the traversals\n", name.c_str(),
                p.name.c_str(), rays.size(), hits.load(), different);
    EXPECT_EQ(different, 0);
    EXPECT_GT(hits.load(), static_cast<long>(rays.size() / 2));  // the comparison is over hits, mostly
  }
}

std::string placement_name(const ::testing::TestParamInfo<int>& info) {
  static const char* const names[] = {"Origin", "Translated1e3", "Translated1e6", "Scaled1e_3"};
  return names[info.param];
}
INSTANTIATE_TEST_SUITE_P(Placements, MeshRobustness, ::testing::Range(0, 4), placement_name);

}  // namespace
