// Tests of snell/core/intersect.hpp and snell/core/bvh.hpp on small hand-made meshes: the hard
// cases by name (through an edge, through a vertex, nearly coincident faces, far from the origin)
// and bad input. The large-mesh robustness sweep is in mesh_robustness_test.cpp.
#include <snell/core/bvh.hpp>
#include <snell/core/exactness.hpp>
#include <snell/core/intersect.hpp>

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

using snell::Bvh;
using snell::BvhOptions;
using snell::Hit;
using snell::Ray;
using snell::TriangleMesh;
using snell::Vec3d;

// A regular octahedron with outward faces: 6 vertices, 12 edges, 8 faces; every vertex is shared
// by 4 faces, every edge by 2. Integer coordinates, so edge midpoints are exact.
TriangleMesh octahedron(double r = 1, Vec3d centre = {0, 0, 0}) {
  TriangleMesh m;
  m.vertices = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  for (auto& v : m.vertices) v = v + centre;
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

// Appends part's vertices and faces to into (part's faces renumbered after into's vertices).
void append(TriangleMesh& into, const TriangleMesh& part) {
  const auto base = static_cast<std::uint32_t>(into.vertices.size());
  into.vertices.insert(into.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (auto f : part.faces) into.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

// What a loop over every face with the certified test finds: the nearest crossing (by the exact
// nearer) and the number of crossings. The BVH may only prune, so it must find the same.
struct BruteForce {
  std::optional<Hit> nearest;
  std::size_t count = 0;
};
BruteForce brute_force(const Ray& ray, const TriangleMesh& mesh) {
  BruteForce out;
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const auto h = snell::intersect(ray, mesh, f);
    if (!h) continue;
    ++out.count;
    if (!out.nearest || snell::nearer(ray, mesh, *h, *out.nearest)) out.nearest = h;
  }
  return out;
}

TEST(Intersect, HitsTheInteriorWithCertifiedDistanceAndPoint) {
  const TriangleMesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  const Ray ray{{0.25, 0.25, 1}, {0, 0, -2}};
  const auto h = snell::intersect(ray, m, 0);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->face, 0u);
  EXPECT_NEAR(h->t, 0.5, h->t_error);
  // The bound is (8u |num| + t 8u |den|)/(|den| - 8u |den|) + 2u t, about 18u t (plus u² terms)
  // for this axis-aligned case, where each sum of |terms| equals the value itself: 20u t bounds it.
  EXPECT_LE(h->t_error, 20 * 0x1p-53 * h->t);
  EXPECT_NEAR(h->point.x, 0.25, h->point_error);
  EXPECT_NEAR(h->point.z, 0.0, h->point_error);
  EXPECT_TRUE(h->entering);  // normal (0, 0, 1), ray going down
  EXPECT_FALSE(snell::intersect({{1.25, 0.25, 1}, {0, 0, -1}}, m, 0));   // beside it
  EXPECT_FALSE(snell::intersect({{0.25, 0.25, 1}, {0, 0, 1}}, m, 0));    // behind the origin
  EXPECT_FALSE(snell::intersect({{0.25, 0.25, 1}, {0, 0, -1}, 0, 0.999}, m, 0));  // beyond t_max
  EXPECT_TRUE(snell::intersect({{0.25, 0.25, 1}, {0, 0, -1}, 0, 1.0}, m, 0));     // t_max inclusive
  EXPECT_FALSE(snell::intersect({{0.25, 0.25, 1}, {0, 0, -1}, 1.0, 2.0}, m, 0));  // t_min exclusive
}

TEST(Intersect, ThroughASharedEdgeExactlyOneOfTheTwoFaces) {
  // Two faces sharing edge (0, 1), both orientations of the quad, rays through points of the edge
  // that are exact dyadic fractions of it.
  for (bool flip : {false, true}) {
    TriangleMesh m{{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {1, 0, 3}}};
    if (flip) m.faces = {{0, 2, 1}, {1, 3, 0}};
    for (int k = 1; k < 64; ++k) {
      const double s = k / 64.0;
      for (const Vec3d& from : {Vec3d{0.3, 0.1, 1}, Vec3d{-2, 5, 3}, Vec3d{s, s, 7}}) {
        const Vec3d target{s, s, 0};
        const Ray ray{from, target - from};
        const int hits = int(bool(snell::intersect(ray, m, 0))) + int(bool(snell::intersect(ray, m, 1)));
        EXPECT_EQ(hits, 1) << "edge point " << s << " from " << from;
      }
    }
  }
}

TEST(Intersect, ThroughASharedVertexExactlyOneOfTheFaces) {
  const TriangleMesh m = octahedron();
  const auto before = snell::exactness_counters();
  for (std::uint32_t v = 0; v < 6; ++v) {
    for (const Vec3d& inside : {Vec3d{0, 0, 0}, Vec3d{0.125, -0.0625, 0.25}}) {
      const Ray ray{inside, m.vertices[v] - inside};
      int hits = 0;
      for (std::uint32_t f = 0; f < 8; ++f) hits += snell::intersect(ray, m, f).has_value();
      EXPECT_EQ(hits, 1) << "vertex " << v << " from " << inside;
    }
  }
  EXPECT_GT(snell::exactness_counters().symbolic_ties, before.symbolic_ties);  // SoS did the work
}

TEST(Intersect, RayAlongAnEdgeLineStillCrossesOnce) {
  // From outside, along the line of edge (0, 4) of the octahedron — through two vertices and the
  // whole edge: the displaced mesh is crossed once entering and once leaving.
  const TriangleMesh m = octahedron();
  const Ray ray{{2, 0, -1}, {-1, 0, 1}};  // the line x + z = 1 in y = 0, containing (1,0,0), (0,0,1)
  int hits = 0;
  for (std::uint32_t f = 0; f < 8; ++f) hits += snell::intersect(ray, m, f).has_value();
  EXPECT_EQ(hits % 2, 0);
}

TEST(Intersect, NearerIsExactForFacesOneUlpApart) {
  // Two parallel faces at z = 1 and z = 1 + 2^-52: their distances round to the same double
  // along a slanted ray, but nearer() orders them exactly.
  const double z2 = std::nextafter(1.0, 2.0);
  const TriangleMesh m{{{-1, -1, 1}, {3, -1, 1}, {-1, 3, 1}, {-1, -1, z2}, {3, -1, z2}, {-1, 3, z2}},
                       {{0, 1, 2}, {3, 4, 5}}};
  const Ray ray{{0.1, 0.2, 0}, {0.3, 0.7, 1}};
  const auto h0 = snell::intersect(ray, m, 0), h1 = snell::intersect(ray, m, 1);
  ASSERT_TRUE(h0 && h1);
  EXPECT_TRUE(snell::nearer(ray, m, *h0, *h1));
  EXPECT_FALSE(snell::nearer(ray, m, *h1, *h0));
  const Bvh bvh(m);
  const auto all = bvh.all_crossings(ray);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].face, 0u);
  EXPECT_EQ(bvh.first_hit(ray)->face, 0u);
  const Ray back{{0.1, 0.2, 2}, {0.3, 0.7, -1}};
  EXPECT_EQ(bvh.first_hit(back)->face, 1u);
}

TEST(Intersect, FarFromTheOriginTheSameDecisions) {
  for (double offset : {1e3, 1e6, 1e9}) {
    const Vec3d c{offset, -offset, offset};
    const TriangleMesh m = octahedron(1, c);
    for (std::uint32_t v = 0; v < 6; ++v) {
      const Ray ray{c, m.vertices[v] - c};
      int hits = 0;
      for (std::uint32_t f = 0; f < 8; ++f) hits += snell::intersect(ray, m, f).has_value();
      EXPECT_EQ(hits, 1) << offset << " vertex " << v;
    }
  }
}

// t of a small face seen from afar, against the exact rational t (GMP, independent of snell's
// code): a face of size 0.01 (an icosphere(6) face is 0.013) from 3 units away, at offsets 0 to
// 1e6, 2,000 random rays through it per offset. t must lie within its stated t_error of the exact
// value, and be accurate: relative error ≤ 8u. Why 8u: t = num/den from two 3×3 determinants of
// rounded differences, each with a relative error of a few u when its terms do not cancel; the
// old form det[a − o, b − o, c − o] cancelled ~5 digits here and was off by up to 2e-11 (~1e5 u).
TEST(Intersect, DistanceToASmallFaceFarAwayIsAccurate) {
  constexpr double u = 0x1p-53;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  for (double offset : {0.0, 1e3, 1e6}) {
    const Vec3d centre{offset, offset, offset};
    const TriangleMesh m{{centre + Vec3d{0.01, 0.002, 0}, centre + Vec3d{-0.004, 0.009, 0.001},
                          centre + Vec3d{-0.003, -0.008, -0.002}},
                         {{0, 1, 2}}};
    double worst = 0;
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      // Aim at a random point inside the face from a random point at distance ~3.
      double l1 = unit(rng), l2 = unit(rng);
      if (l1 + l2 > 1) l1 = 1 - l1, l2 = 1 - l2;
      const Vec3d target = m.vertices[0] + l1 * (m.vertices[1] - m.vertices[0]) + l2 * (m.vertices[2] - m.vertices[0]);
      const Vec3d from = centre + Vec3d{sym(rng), sym(rng), 2 + unit(rng)};
      const Ray ray{from, target - from};
      const auto h = snell::intersect(ray, m, 0);
      if (!h) continue;  // within an ulp or so of an edge: may miss, exactly
      ++hits;
      auto q = [](const Vec3d& v) { return std::array<mpq_class, 3>{v.x, v.y, v.z}; };
      const auto o = q(ray.origin), d = q(ray.direction), a = q(m.vertices[0]), b = q(m.vertices[1]),
                 c = q(m.vertices[2]);
      auto sub = [](const auto& x, const auto& y) { return std::array<mpq_class, 3>{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
      auto cross3 = [](const auto& x, const auto& y) {
        return std::array<mpq_class, 3>{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
      };
      auto dot3 = [](const auto& x, const auto& y) { return mpq_class(x[0] * y[0] + x[1] * y[1] + x[2] * y[2]); };
      const auto n = cross3(sub(b, a), sub(c, a));
      const mpq_class t_exact = dot3(sub(a, o), n) / dot3(d, n);
      const mpq_class diff = abs(mpq_class(h->t) - t_exact);
      EXPECT_LE(cmp(diff, mpq_class(h->t_error)), 0) << "offset " << offset << " ray " << i;
      worst = std::max(worst, diff.get_d() / h->t);
    }
    EXPECT_GT(hits, 1900) << offset;
    EXPECT_LE(worst, 8 * u) << "offset " << offset;
    std::cout << "offset " << offset << ": " << hits << " hits, largest relative t error " << worst / u << " u\n";
  }
}

// Rays aimed within a few ulps of a point on an edge, where the edge function is far below the
// filter's bound and the exact path (floating-point expansions; GMP beyond their range) decides:
// hit or miss must be what exact rational arithmetic says, on every placement. Cases with an
// edge function exactly 0 (Simulation of Simplicity's, checked by the sweeps elsewhere) are
// left out; the test asserts that the exact path ran on most of the rest.
TEST(Intersect, RaysWithinUlpsOfAnEdgeAgreeWithExactRationalSigns) {
  using Q3 = std::array<mpq_class, 3>;
  const auto q = [](const Vec3d& v) { return Q3{v.x, v.y, v.z}; };
  const auto sub = [](const Q3& x, const Q3& y) { return Q3{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  const auto cross = [](const Q3& x, const Q3& y) {
    return Q3{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  const auto dot = [](const Q3& x, const Q3& y) { return mpq_class(x[0] * y[0] + x[1] * y[1] + x[2] * y[2]); };
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> unit(-1, 1), along(0.2, 0.8);
  std::uniform_int_distribution<int> ulps(-3, 3);
  // Near the origin the ray starts beside the face (unit scale, 10^-3, and 10^-150, whose
  // differences are beyond the expansions' range: GMP); translated by 10^3 or 10^6 it starts at
  // the coordinate origin, far from the face, where the filter's bound grows with the distance
  // squared and a target a few ulps off the edge is within it (beside the face, an ulp of 10^6
  // is far beyond it: the filter decides).
  for (const auto& [offset, scale] : std::initializer_list<std::pair<double, double>>{
           {0.0, 1.0}, {0.0, 1e-3}, {0.0, 1e-150}, {1e3, 1.0}, {1e3, 1e-3}, {1e6, 1.0}, {1e6, 1e-3}}) {
    std::size_t decided = 0, exact_path = 0, hits = 0;
    for (int trial = 0; trial < 1500; ++trial) {
      const auto point = [&] { return Vec3d{unit(rng), unit(rng), unit(rng)} * scale + Vec3d{offset, offset, offset}; };
      TriangleMesh mesh;
      mesh.vertices = {point(), point(), point()};
      mesh.faces = {{0, 1, 2}};
      const Vec3d& a = mesh.vertices[0];
      const Vec3d& b = mesh.vertices[1];
      Vec3d target = a + (b - a) * along(rng);  // next to the edge ab, rounded
      for (std::size_t k = 0; k < 3; ++k)
        for (int step = ulps(rng); step != 0; step += step > 0 ? -1 : 1)
          target[k] = std::nextafter(target[k], (step > 0 ? 1 : -1) * std::numeric_limits<double>::infinity());
      const Vec3d origin = offset == 0 ? target + Vec3d{unit(rng), unit(rng), unit(rng) + 3} * scale
                                       : Vec3d{unit(rng), unit(rng), unit(rng)};
      const Ray ray{origin, target - origin};
      const Q3 o = q(ray.origin), d = q(ray.direction);
      const Q3 A = sub(q(mesh.vertices[0]), o), B = sub(q(mesh.vertices[1]), o), C = sub(q(mesh.vertices[2]), o);
      const int s_ab = sgn(dot(d, cross(A, B))), s_bc = sgn(dot(d, cross(B, C))), s_ca = sgn(dot(d, cross(C, A)));
      if (s_ab == 0 || s_bc == 0 || s_ca == 0) continue;  // a tie: Simulation of Simplicity's
      const mpq_class den = dot(d, cross(sub(B, A), sub(C, A)));
      const bool expected = s_ab == s_bc && s_bc == s_ca && sgn(dot(A, cross(B, C))) * sgn(den) > 0;  // t > 0
      const std::uint64_t before = snell::exactness_counters().predicate_exact;
      const bool got = snell::intersect(ray, mesh, 0).has_value();
      exact_path += snell::exactness_counters().predicate_exact > before;
      ++decided, hits += expected;
      EXPECT_EQ(got, expected) << "offset " << offset << " scale " << scale << " trial " << trial;
    }
    EXPECT_GT(decided, 1000u) << offset << " " << scale;
    EXPECT_GT(exact_path, decided / 2) << offset << " " << scale;  // the filter cannot decide most
    EXPECT_GT(hits, decided / 10) << offset << " " << scale;      // both answers occur
    EXPECT_LT(hits, decided * 9 / 10) << offset << " " << scale;
  }
}

TEST(Spawn, SecondaryRaysNeverHitTheFaceTheyLeave) {
  // Random rays onto a tilted triangle far from the origin; the reflected and the transmitted
  // continuation both start off the plane on their own side and never see the face again.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (double offset : {0.0, 1e3, 1e6}) {
    const Vec3d c{offset, offset, offset};
    const TriangleMesh m{{c + Vec3d{0, 0, 0}, c + Vec3d{1, 0.3, 0.1}, c + Vec3d{0.2, 1, -0.3}}, {{0, 1, 2}}};
    int hits = 0;
    double worst_ulps = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec3d target = c + Vec3d{0.3, 0.3, 0} + Vec3d{0.1 * uni(rng), 0.1 * uni(rng), 0};
      const Vec3d from = target + Vec3d{uni(rng), uni(rng), 1 + uni(rng)};
      const Ray ray{from, target - from};
      const auto h = snell::intersect(ray, m, 0);
      if (!h) continue;
      ++hits;
      const Vec3d N = snell::cross(m.vertices[1] - m.vertices[0], m.vertices[2] - m.vertices[0]);
      const Vec3d dn = ray.direction, refl = dn - (2 * snell::dot(dn, N) / snell::dot(N, N)) * N;
      for (const Vec3d& dir : {refl, dn}) {
        const Ray next = snell::spawn(*h, m, dir);
        EXPECT_FALSE(snell::intersect(next, m, 0)) << "self-hit at offset " << offset;
        const double p = std::max({std::fabs(h->point.x), std::fabs(h->point.y), std::fabs(h->point.z)});
        const double moved = std::max({std::fabs(next.origin.x - h->point.x),
                                       std::fabs(next.origin.y - h->point.y),
                                       std::fabs(next.origin.z - h->point.z)});
        const double ulp = std::nextafter(p, 2 * p + 1) - p;  // ulp of |p|
        worst_ulps = std::max(worst_ulps, moved / ulp);
      }
    }
    EXPECT_GT(hits, 1000);
    std::printf("  offset %g: largest spawn offset %.1f ulps of |p|\n", offset, worst_ulps);
    // spawn() offsets by plane_error + 2√3 u |p| with plane_error <= 4√3 u |p|: about 10.4u |p|,
    // i.e. at most 11 ulps of |p| (an ulp of x is between u x and 2u x).
    EXPECT_LE(worst_ulps, 11);
  }
}

// The Bvh tests below run for each of the traversal's compiled copies (bvh_traversal.inc): the
// x86-64-v3 one (where this CPU has it; else the baseline twice) and the baseline.
class BvhTraversals : public ::testing::TestWithParam<bool> {
 protected:
  BvhOptions traversal() const {
    BvhOptions options;
    options.allow_avx2 = GetParam();
    return options;
  }
};

TEST_P(BvhTraversals, AgreesWithBruteForceOnRandomRays) {
  // Against a plain loop over every face with the same certified test: the BVH may only prune.
  const TriangleMesh m = octahedron(1, {0.1, 0.2, 0.3});
  TriangleMesh big;
  for (int k = 0; k < 40; ++k) {  // 40 disjoint octahedra in a row: 320 faces
    append(big, octahedron(0.4, {k * 1.0, 0, 0}));
  }
  const Bvh bvh(big, traversal());
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (int i = 0; i < 3000; ++i) {
    const Ray ray{{uni(rng) * 45, uni(rng) * 2, uni(rng) * 2}, {uni(rng), uni(rng) * 0.05, uni(rng) * 0.05}};
    const auto [best, count] = brute_force(ray, big);
    const auto got = bvh.first_hit(ray);
    ASSERT_EQ(bool(got), bool(best)) << ray;
    if (best) {
      EXPECT_EQ(got->face, best->face);
    }
    EXPECT_EQ(bvh.all_crossings(ray).size(), count);
    EXPECT_EQ(bvh.any_hit(ray), count > 0);
  }
  EXPECT_LE(bvh.memory_bytes(), 64 * big.faces.size());
  EXPECT_EQ(bvh.check_bounds(), "");
}

TEST_P(BvhTraversals, EveryBuildShapeAgreesWithBruteForce) {
  // The build's paths: every subtree split in parallel (parallel_threshold 1), leaves of one face
  // and of up to 15, and ranges whose centroids all coincide (twelve copies of one triangle: no
  // extent to bin, so median splits down to leaves of one or two). Each tree must contain its
  // faces and answer as a loop over every face does.
  TriangleMesh mesh;
  for (int k = 0; k < 40; ++k) append(mesh, octahedron(0.4, {k * 1.0, 0, 0}));
  const std::uint32_t base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back({5.1, -0.5, -0.5});
  mesh.vertices.push_back({5.1, 0.5, -0.5});
  mesh.vertices.push_back({5.1, 0, 0.5});
  for (int copy = 0; copy < 12; ++copy) mesh.faces.push_back({base, base + 1, base + 2});
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<Ray> rays;
  for (int i = 0; i < 1500; ++i)
    rays.push_back({{uni(rng) * 45, uni(rng) * 2, uni(rng) * 2}, {uni(rng), uni(rng) * 0.05, uni(rng) * 0.05}});
  for (BvhOptions options : {BvhOptions{1, 1}, BvhOptions{15, 1}, BvhOptions{6, 1}, BvhOptions{}}) {
    options.allow_avx2 = traversal().allow_avx2;
    const Bvh bvh(mesh, options);
    ASSERT_EQ(bvh.check_bounds(), "") << options.max_leaf_size;
    std::vector<std::optional<Hit>> batch(rays.size());
    bvh.first_hits(rays, batch);
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const Ray& ray = rays[i];
      const auto [best, count] = brute_force(ray, mesh);
      ASSERT_EQ(bool(batch[i]), bool(best)) << options.max_leaf_size << " " << ray;
      if (best) {
        EXPECT_EQ(batch[i]->face, best->face) << options.max_leaf_size << " " << ray;
      }
      EXPECT_EQ(bvh.all_crossings(ray).size(), count) << options.max_leaf_size << " " << ray;
    }
  }
}

TEST_P(BvhTraversals, AxisAlignedRaysOnBoxPlanesFarFromTheOriginAgreeWithBruteForce) {
  // The box tests' hard cases: the boxes are floats relative to an anchor and the ray's origin is
  // bracketed against its rounding; a direction with zero components makes a slab all or nothing,
  // and an origin exactly on a box's plane (a vertex coordinate) gives ±inf or NaN there. At
  // offsets where o − anchor is rounded, the BVH must still keep every box a face is crossed in.
  for (const double offset : {0.0, 1e3, 1e6, 3.3e9}) {
    TriangleMesh big;
    for (int k = 0; k < 30; ++k) {  // 30 octahedra along a diagonal: 240 faces, many boxes
      append(big, octahedron(0.375, {offset + k * 0.5, offset + k * 0.25, offset - k * 0.125}));
    }
    const Bvh bvh(big, traversal());
    ASSERT_EQ(bvh.check_bounds(), "") << offset;
    std::mt19937_64 rng(17);
    std::uniform_int_distribution<std::size_t> pick(0, big.vertices.size() - 1);
    std::size_t crossings = 0;
    for (int i = 0; i < 4000; ++i) {
      // Origin: coordinates taken from vertices (on box planes), one axis pushed outside.
      const Vec3d& a = big.vertices[pick(rng)];
      const Vec3d& b = big.vertices[pick(rng)];
      const int axis = i % 3;
      Vec3d o{a.x, b.y, a.z}, d{0, 0, 0};
      const double sign = (i / 3) % 2 ? 1.0 : -1.0;
      o[axis] = offset - sign * 40;
      d[axis] = sign * (i % 7 == 0 ? 1e-3 : 1.0);
      if (i % 5 == 0) d[(axis + 1) % 3] = -0.0;  // a negative zero: enters by the box's hi end
      const Ray ray{o, d};
      const auto [best, count] = brute_force(ray, big);
      crossings += count;
      const auto got = bvh.first_hit(ray);
      ASSERT_EQ(bool(got), bool(best)) << offset << " " << ray;
      if (best) {
        EXPECT_EQ(got->face, best->face) << offset << " " << ray;
      }
      EXPECT_EQ(bvh.all_crossings(ray).size(), count) << offset << " " << ray;
    }
    EXPECT_GT(crossings, 1000u) << offset;  // the rays do meet the mesh
  }
}

TEST_P(BvhTraversals, ExtremeDirectionScalesNearlyAxialRaysAndFarOriginsAgreeWithBruteForce) {
  // The slab tests' range edges: directions scaled by 2^±100 and beyond, a direction component
  // 2^-63 or 2^-66 of the others (the ray nearly in a box's plane), origins 2^59 and 2^61 away,
  // and a mesh whose boxes reach 2^62. Rays aimed at vertices (on box planes) and edge
  // midpoints must find what a loop over every face finds, one by one and in a batch.
  TriangleMesh big;
  for (int k = 0; k < 24; ++k) append(big, octahedron(0.375, {k * 0.5, k * 0.25, -k * 0.125}));
  TriangleMesh wide = big;  // and one octahedron far away: boxes up to 2^62
  append(wide, octahedron(0.375, {0x1p+62, 0, 0}));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (const TriangleMesh* mesh : {&big, &wide}) {
    const Bvh bvh(*mesh, traversal());
    ASSERT_EQ(bvh.check_bounds(), "");
    std::uniform_int_distribution<std::size_t> pick(0, big.vertices.size() - 1);
    std::size_t crossings = 0;
    int case_no = 0;
    // direction scale, size of the small component, distance of the origin (0: near the mesh)
    const std::array<std::array<double, 3>, 9> cases{{{1, 0, 0},
                                                      {0x1p-100, 0, 0}, {0x1p-102, 0, 0},
                                                      {0x1p+100, 0, 0}, {0x1p+102, 0, 0},
                                                      {1, 0x1p-63, 0}, {1, 0x1p-66, 0},
                                                      {1, 0, 0x1p+59}, {1, 0, 0x1p+61}}};
    for (const auto& [scale, small, far] : cases) {
      std::vector<Ray> rays;
      for (int i = 0; i < 600; ++i) {
        const Vec3d& a = big.vertices[pick(rng)];
        const Vec3d& b = big.vertices[pick(rng)];
        const Vec3d target = i % 2 ? a : 0.5 * (a + b);  // a vertex, or mostly an edge midpoint
        Vec3d d{uni(rng), uni(rng), uni(rng)};
        if (small != 0) d[i % 3] = (i % 4 < 2 ? 1 : -1) * small;  // nearly in a box's plane
        // From afar, along x: drifting by at most 1/8 in y and z over the 2^59 or 2^61 travelled.
        if (far != 0) d = {-1, uni(rng) * (0.125 / far), uni(rng) * (0.125 / far)};
        d = d * scale;
        const Vec3d o = far != 0 ? target + Vec3d{far, 0, 0}
                                 : target - (4 / std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)})) * d;
        rays.push_back({o, d});
      }
      std::vector<std::optional<Hit>> batch(rays.size());
      bvh.first_hits(rays, batch);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        const auto [best, count] = brute_force(ray, *mesh);
        crossings += count;
        ASSERT_EQ(bool(batch[i]), bool(best)) << "case " << case_no << " " << ray;
        if (best) {
          EXPECT_EQ(batch[i]->face, best->face) << "case " << case_no << " " << ray;
        }
        EXPECT_EQ(bvh.all_crossings(ray).size(), count) << "case " << case_no << " " << ray;
        EXPECT_EQ(bvh.any_hit(ray), count > 0) << "case " << case_no << " " << ray;
      }
      ++case_no;
    }
    EXPECT_GT(crossings, 5000u);  // the rays do meet the mesh
  }
}

TEST_P(BvhTraversals, BoxesBeyondTheFloatRangeStillContainTheirFaces) {
  // The float boxes' rounding at its range edge: vertices 10^300 from the anchor round to ±inf in
  // float, and the box's outward step must then end at ±FLT_MAX on the inner side and ±inf on the
  // outer (never a box that misses its face); vertices 10^-50 from the anchor round to ±0 in
  // float, and must be stepped out to the smallest subnormals. Rays at every vertex from each
  // octahedron's centre, and back from beyond the vertex, must find what a loop over every face
  // finds.
  TriangleMesh mesh;  // symmetric about the origin, so that the anchor (the box's centre) is 0
  append(mesh, octahedron(0.5));
  append(mesh, octahedron(1e-50));                      // rounds to ±0 in float
  append(mesh, octahedron(1e299, {1e300, -1e300, 0}));  // beyond FLT_MAX on x and y
  append(mesh, octahedron(1e299, {-1e300, 1e300, 0}));
  const Bvh bvh(mesh, traversal());
  ASSERT_EQ(bvh.check_bounds(), "");
  const std::array<Vec3d, 3> centres{{{0, 0, 0}, {1e300, -1e300, 0}, {-1e300, 1e300, 0}}};
  std::size_t crossings = 0;
  for (const Vec3d& c : centres) {
    for (const Vec3d& v : mesh.vertices) {
      for (const Ray& ray : {Ray{c, v - c}, Ray{v + (v - c), c - v}}) {  // from inside, from outside
        if (ray.direction == Vec3d{0, 0, 0} || !std::isfinite(ray.direction.x)) continue;
        const auto [best, count] = brute_force(ray, mesh);
        crossings += count;
        const auto got = bvh.first_hit(ray);
        ASSERT_EQ(bool(got), bool(best)) << ray;
        if (best) {
          EXPECT_EQ(got->face, best->face) << ray;
        }
        EXPECT_EQ(bvh.all_crossings(ray).size(), count) << ray;
      }
    }
  }
  EXPECT_GT(crossings, 30u);  // the rays do meet the faces
}

TEST_P(BvhTraversals, FirstHitsTracesABatchWithTheAnswersOfFirstHitRayByRay) {
  // first_hits interleaves up to eight rays' traversals; each answer must be first_hit's, whatever
  // the batch's size (a lane refilled many times, fewer rays than lanes, none) and order. Rays
  // aimed at vertices and edge midpoints (ties broken symbolically) and random ones, some missing.
  TriangleMesh big;
  for (int k = 0; k < 40; ++k) append(big, octahedron(0.4, {k * 1.0, 0, 0}));
  const Bvh bvh(big, traversal());
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::uniform_int_distribution<std::size_t> pick(0, big.vertices.size() - 1);
  std::vector<Ray> rays;
  for (int i = 0; i < 2000; ++i) {
    const Vec3d& a = big.vertices[pick(rng)];
    const Vec3d& b = big.vertices[pick(rng)];
    const Vec3d o{uni(rng) * 45, uni(rng) * 3, uni(rng) * 3};
    if (i % 3 == 0) rays.push_back({o, a - o});                  // at a vertex
    else if (i % 3 == 1) rays.push_back({o, 0.5 * (a + b) - o});  // at (near) an edge midpoint
    else rays.push_back({o, {uni(rng), uni(rng) * 0.05, uni(rng) * 0.05}, 0.0, 1 + 20 * std::fabs(uni(rng))});
  }
  std::size_t hits = 0;
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{8},
                              std::size_t{9}, rays.size()}) {
    std::vector<std::optional<Hit>> got(n, Hit{});  // filled with hits, so a miss must be written
    bvh.first_hits(std::span<const Ray>(rays.data(), n), got);
    for (std::size_t i = 0; i < n; ++i) {
      const auto want = bvh.first_hit(rays[i]);
      ASSERT_EQ(bool(got[i]), bool(want)) << n << " " << i << " " << rays[i];
      if (!want) continue;
      hits += n == rays.size();
      EXPECT_EQ(got[i]->face, want->face) << n << " " << i;
      EXPECT_EQ(got[i]->t, want->t) << n << " " << i;
      EXPECT_EQ(got[i]->t_error, want->t_error) << n << " " << i;
      EXPECT_EQ(got[i]->point, want->point) << n << " " << i;
      EXPECT_EQ(got[i]->entering, want->entering) << n << " " << i;
    }
  }
  EXPECT_GT(hits, 800u);  // most rays meet the mesh
  // Bad input: the batch is checked before anything is written, and the message names the ray.
  std::vector<Ray> bad(rays.begin(), rays.begin() + 20);
  bad[13].direction = {0, 0, 0};
  std::vector<std::optional<Hit>> out(bad.size());
  try {
    bvh.first_hits(bad, out);
    ADD_FAILURE() << "no exception";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ray 13: direction is the zero vector"), std::string::npos) << e.what();
  }
  for (const auto& h : out) EXPECT_FALSE(h);
  std::vector<std::optional<Hit>> short_out(3);
  EXPECT_THROW(bvh.first_hits(bad, short_out), snell::InvalidInput);
}

INSTANTIATE_TEST_SUITE_P(Traversals, BvhTraversals, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param_info) { return param_info.param ? "Avx2" : "Baseline"; });

TEST(Bvh, BadInputThrowsNamingWhatAndWhere) {
  auto message = [](auto&& f) -> std::string {
    try { f(); } catch (const snell::InvalidInput& e) { return e.what(); }
    return "no exception";
  };
  TriangleMesh m = octahedron();
  m.faces[3][1] = 99;
  EXPECT_NE(message([&] { Bvh b(m); }).find("face 3 refers to vertex 99 but there are 6"), std::string::npos);
  m = octahedron();
  m.vertices[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { Bvh b(m); }).find("vertex 2"), std::string::npos);
  const Bvh bvh(octahedron());
  EXPECT_NE(message([&] { bvh.first_hit({{0, 0, 0}, {0, 0, 0}}); }).find("zero vector"), std::string::npos);
  EXPECT_NE(message([&] { bvh.any_hit({{0, 0, 0}, {std::nan(""), 0, 1}}); }).find("not finite"), std::string::npos);
  EXPECT_NE(message([&] { bvh.all_crossings({{0, 0, 0}, {0, 0, 1}, 2, 1}); }).find("t_min"), std::string::npos);
  // The check is branch-free (a sum of x - x over the six coordinates): each coordinate in turn,
  // infinite or NaN, is caught and named; the extremes of valid rays are not refused.
  for (int k = 0; k < 6; ++k)
    for (const double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()}) {
      Ray ray{{0.5, 0.25, -2}, {0, 0.125, 1}};
      (k < 3 ? ray.origin : ray.direction)[k % 3] = bad;
      EXPECT_NE(message([&] { bvh.first_hit(ray); }).find(k < 3 ? "origin" : "direction"), std::string::npos) << k << " " << bad;
    }
  EXPECT_NE(message([&] { bvh.first_hit({{0, 0, -2}, {0, 0, 1}, std::nan(""), 1}); }).find("t_min"), std::string::npos);
  constexpr double kMax = std::numeric_limits<double>::max(), kTiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(message([&] { bvh.first_hit({{kMax, -kMax, kMax}, {-kMax, kMax, -kMax}}); }), "no exception");
  EXPECT_EQ(message([&] { bvh.first_hit({{0, 0, -2}, {0, kTiny, 0}, -std::numeric_limits<double>::infinity()}); }),
            "no exception");
  EXPECT_FALSE(Bvh(TriangleMesh{}).first_hit({{0, 0, 0}, {0, 0, 1}}));  // empty mesh: no hits
  EXPECT_EQ(Bvh(TriangleMesh{}).check_bounds(), "");
  // A leaf holds 1 to 15 faces (the traversal's references keep the count in four bits).
  for (const int size : {0, -3, 16, 1000})
    EXPECT_NE(message([&] { Bvh b(octahedron(), BvhOptions{size}); }).find("max_leaf_size is " + std::to_string(size)),
              std::string::npos)
        << size;
}

}  // namespace
