// The non-sequential tracer (core/include/snell/core/trace.hpp): media by containment, ray trees,
// Fresnel weights, shared faces, orientation independence, determinism, bad rays.
//
// Meshes come from geometry's generators (box, cylinder, icosphere); analytic solids from
// core/solid.hpp. References are closed-form optics: Fresnel at normal incidence, Snell's law,
// weight conservation.
#include <snell/core/medium.hpp>
#include <snell/core/refraction.hpp>
#include <snell/core/trace.hpp>
#include <snell/geometry/box.hpp>
#include <snell/geometry/cylinder.hpp>
#include <snell/geometry/icosphere.hpp>
#include <snell/geometry/tessellate.hpp>
#include <snell/geometry/tumbler.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

namespace {

using snell::Segment;
using snell::SegmentEnd;
using snell::SegmentStart;
using snell::Vec3d;

const snell::Medium glass = snell::Medium::constant(1.5, "glass 1.5");
const snell::Medium water = snell::Medium::constant(1.333, "water 1.333");

snell::SceneObject mesh_object(std::string name, snell::Medium m, snell::TriangleMesh mesh,
                               int priority = 0) {
  return {std::move(name), std::move(m), priority, std::move(mesh)};
}
snell::SceneObject solid_object(std::string name, snell::Medium m, snell::ShapeParameters shape,
                                snell::RigidTransform placement = {}, int priority = 0) {
  return {std::move(name), std::move(m), priority, snell::AnalyticSolid(std::move(shape), placement)};
}

snell::TriangleMesh flipped(snell::TriangleMesh m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

/// The media along the refracted-only path of ray 0 (segments in order).
std::vector<int> media_along(const snell::TraceResult& r) {
  std::vector<int> media;
  for (std::uint32_t i = 0; i < r.rays[0].count; ++i) media.push_back(r.segments[r.rays[0].first + i].medium);
  return media;
}

// Weight bookkeeping is exact up to rounding: R + (1 − R) is 1 within a few ulps per interface,
// and a tree of at most a few hundred segments adds those; 1e-12 leaves room for that.
constexpr double kWeightTolerance = 1e-12;

TEST(Tracer, NormalIncidenceOnAGlassBlockSplitsByFresnel) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("block", glass, snell::box({-1, -1, 0}, {1, 1, 2})));
  const snell::Tracer tracer(scene);
  const snell::SourceRay ray{{0.1, 0.2, -5}, {0, 0, 1}};
  snell::TraceOptions options;
  options.min_weight = 0;
  options.max_depth = 200;
  const snell::TraceResult r = tracer.trace({&ray, 1}, options);
  ASSERT_TRUE(r.rays[0].error.empty()) << r.rays[0].error;
  const Segment& first = r.segments[0];
  EXPECT_EQ(first.medium, -1);
  EXPECT_EQ(first.how_ended, SegmentEnd::interface);
  // The hit point is rounded (intersect.hpp: within point_error, a few ulps of the coordinates).
  EXPECT_LT(snell::norm(first.end - Vec3d{0.1, 0.2, 0}), 1e-15);
  // The refracted child is traced first: inside the glass with weight 1 − R, R = ((n−1)/(n+1))².
  const double R = std::pow((1.5 - 1) / (1.5 + 1), 2);
  const Segment& inside = r.segments[1];
  EXPECT_EQ(inside.parent, 0);
  EXPECT_EQ(inside.medium, 0);
  EXPECT_EQ(inside.how_started, SegmentStart::refracted);
  EXPECT_NEAR(inside.weight, 1 - R, 1e-15);
  // Nothing is lost: what escapes plus what was cut is the source's weight.
  EXPECT_NEAR(r.stats.escaped_weight + r.stats.cut_weight, 1.0, kWeightTolerance);
  EXPECT_GT(r.stats.depth_cut + r.stats.weight_cut, 0u);  // the bouncing inside never ends
}

TEST(Tracer, ParentsComeBeforeChildrenAndSegmentsJoin) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(3, 1.0)));
  const snell::Tracer tracer(scene);
  std::vector<snell::SourceRay> rays;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int i = 0; i < 200; ++i) rays.push_back({{u(rng), u(rng), -3}, {u(rng) * 0.1, u(rng) * 0.1, 1}});
  const snell::TraceResult r = tracer.trace(rays);
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const Segment& s = r.segments[i];
    EXPECT_NEAR(snell::norm(s.direction), 1.0, 1e-15);
    if (s.parent < 0) continue;
    ASSERT_LT(s.parent, static_cast<std::int32_t>(i));
    const Segment& p = r.segments[s.parent];
    EXPECT_EQ(p.ray, s.ray);
    EXPECT_EQ(p.depth + 1, s.depth);
    // A child starts where its parent ended, up to spawn()'s offset off the face (~10 ulps).
    EXPECT_LT(snell::norm(s.start - p.end), 1e-14) << i;
  }
}

TEST(Tracer, SnellsLawHoldsAtEveryRefraction) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(4, 2.0)));
  const snell::Tracer tracer(scene);
  std::vector<snell::SourceRay> rays;
  for (int i = 0; i < 41; ++i) rays.push_back({{-1.9 + 0.095 * i, 0.3, -5}, {0, 0, 1}});
  const snell::TraceResult r = tracer.trace(rays);
  int checked = 0;
  for (const Segment& s : r.segments) {
    if (s.how_started != SegmentStart::refracted) continue;
    const Segment& p = r.segments[s.parent];
    const double n1 = p.medium < 0 ? 1.0 : 1.5, n2 = s.medium < 0 ? 1.0 : 1.5;
    // n1 |d1 × N| = n2 |d2 × N|, with N the face normal: recover it as the direction of
    // n2 d2 − n1 d1 (which is parallel to the normal by Snell's law in vector form).
    const Vec3d k = n2 * s.direction - n1 * p.direction;
    const Vec3d N = snell::normalized(k);
    EXPECT_NEAR(n1 * snell::norm(snell::cross(p.direction, N)),
                n2 * snell::norm(snell::cross(s.direction, N)), 1e-14);
    // and the three are coplanar
    EXPECT_NEAR(snell::dot(snell::cross(p.direction, s.direction), N), 0.0, 1e-14);
    ++checked;
  }
  EXPECT_GT(checked, 60);
}

TEST(Tracer, SharedFaceIsOneInterfaceBetweenTheTwoMedia) {
  // Glass [0,1] and water [1,2] along x, touching at x = 1 with identical vertices: the ray goes
  // air → glass → water → air, with no air gap and no double interface at x = 1.
  snell::Scene scene;
  scene.objects.push_back(mesh_object("glass", glass, snell::box({0, -1, -1}, {1, 1, 1})));
  scene.objects.push_back(mesh_object("water", water, snell::box({1, -1, -1}, {2, 1, 1})));
  const snell::Tracer tracer(scene);
  snell::TraceOptions refracted_only;
  refracted_only.fresnel_reflections = false;
  const snell::SourceRay ray{{-3, 0.25, 0.125}, {1, 0.01, 0.02}};
  const snell::TraceResult r = tracer.trace({&ray, 1}, refracted_only);
  EXPECT_EQ(media_along(r), (std::vector<int>{-1, 0, 1, -1}));
  // With reflections, the glass–water face reflects ((n_g − n_w)/(n_g + n_w))² at near-normal
  // incidence: it is one interface, not glass–air then air–water.
  const snell::SourceRay straight{{-3, 0.25, 0.125}, {1, 0, 0}};
  snell::TraceOptions all;
  all.min_weight = 0;
  all.max_depth = 3;  // the first three interfaces are all this looks at
  const snell::TraceResult t = tracer.trace({&straight, 1}, all);
  const Segment& in_glass = t.segments[1];
  ASSERT_EQ(in_glass.medium, 0);
  const Segment& in_water = t.segments[2];
  ASSERT_EQ(in_water.medium, 1);
  const double R = std::pow((1.5 - 1.333) / (1.5 + 1.333), 2);
  EXPECT_NEAR(in_water.weight, in_glass.weight * (1 - R), 1e-15);
}

TEST(Tracer, ShiftedSharedFaceTriangulationStillOneInterface) {
  // The water's face at x = 1 is split differently (a finer box beside a coarse one would need a
  // generator; here the water box is mirrored so its diagonal runs the other way).
  snell::Scene scene;
  scene.objects.push_back(mesh_object("glass", glass, snell::box({0, -1, -1}, {1, 1, 1})));
  snell::TriangleMesh w = snell::box({1, -1, -1}, {2, 1, 1});
  for (auto& v : w.vertices) v.y = -v.y;  // mirror: same box, other diagonals, flipped faces
  scene.objects.push_back(mesh_object("water", water, w));
  const snell::Tracer tracer(scene);
  snell::TraceOptions refracted_only;
  refracted_only.fresnel_reflections = false;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int i = 0; i < 2000; ++i) {
    // From x = −1 and at most 0.045 off the x axis, a ray drifts < 0.14 before it leaves at
    // x = 2: it meets only the faces x = 0, 1 and 2.
    std::uniform_real_distribution<double> v(-0.5, 0.5);
    const snell::SourceRay ray{{-1, v(rng), v(rng)}, {1, u(rng) * 0.05, u(rng) * 0.05}};
    const snell::TraceResult r = tracer.trace({&ray, 1}, refracted_only);
    ASSERT_EQ(media_along(r), (std::vector<int>{-1, 0, 1, -1})) << ray;
  }
}

TEST(Tracer, GlassOfWaterWithAStrawHasTheRightMediumEverywhere) {
  // A tumbler (glass), the water filling it to z = 70 (its sides and bottom are the cavity's
  // faces, shared exactly: tumbler.hpp), and a leaning acrylic straw dipped in the water, declared
  // last so that it wins where it overlaps the water. Every segment the tracer produces must lie
  // in the medium that medium_at() finds from scratch (exact parity) at its midpoint; the glass's
  // inner wall is one glass–water interface, never glass–air–water.
  const int n = 48;
  snell::TriangleMesh straw = snell::cylinder(2.0, -10, 110, 24);
  const snell::RigidTransform lean = snell::RigidTransform::axis_angle({0, 1, 0}, 25, {5, 1, 30});
  for (Vec3d& v : straw.vertices) v = lean.to_world_point(v);
  for (bool flip : {false, true}) {
    snell::Scene scene;
    scene.ambient = snell::Medium::constant(1.0003, "air");
    const auto maybe_flipped = [&](snell::TriangleMesh m) { return flip ? flipped(std::move(m)) : m; };
    scene.objects.push_back(mesh_object("glass", glass, maybe_flipped(snell::tumbler(40, 36, 100, 6, n))));
    scene.objects.push_back(mesh_object("water", water, maybe_flipped(snell::cylinder(36, 6, 70, n))));
    scene.objects.push_back(mesh_object("straw", snell::Medium::constant(1.49, "PMMA"), maybe_flipped(straw)));
    const snell::Tracer tracer(scene);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> height(8, 68), across(-30, 30), tilt(-0.3, 0.3);
    std::vector<snell::SourceRay> rays;
    for (int i = 0; i < 400; ++i)
      rays.push_back({{-80, across(rng), height(rng)}, {1, tilt(rng) * 0.2, tilt(rng)}});
    snell::TraceOptions options;
    options.max_depth = 12;
    const snell::TraceResult r = tracer.trace(rays, options);
    int glass_to_water = 0;
    for (const Segment& s : r.segments) {
      if (s.how_ended == SegmentEnd::escaped) continue;
      if (snell::norm(s.end - s.start) < 1e-6) continue;  // too short to have a safe midpoint
      EXPECT_EQ(s.medium, tracer.medium_at(0.5 * (s.start + s.end)))
          << "flip " << flip << ": " << s.start << " -> " << s.end;
      if (s.parent >= 0) {
        const Segment& p = r.segments[s.parent];
        if (p.medium == 0 && s.medium == 1) ++glass_to_water;
        EXPECT_FALSE(p.medium == -1 && s.medium == 1 && p.start.z < 70 && p.hit_object == 0)
            << "an air gap at the inner wall";
      }
    }
    EXPECT_GT(glass_to_water, 300);
  }
}

TEST(Tracer, FlippingMeshNormalsChangesNothing) {
  snell::Scene a, b;
  const auto ball = snell::icosphere(3, 1.0);
  const auto block = snell::box({-2, -2, -0.5}, {2, 2, 0.5});
  a.objects.push_back(mesh_object("ball", glass, ball));
  a.objects.push_back(mesh_object("slab", water, block));
  b.objects.push_back(mesh_object("ball", glass, flipped(ball)));
  b.objects.push_back(mesh_object("slab", water, flipped(block)));
  std::vector<snell::SourceRay> rays;
  for (int i = 0; i < 50; ++i) rays.push_back({{-0.98 + 0.04 * i, 0.1, -4}, {0.05, 0, 1}});
  const snell::TraceResult ra = snell::Tracer(a).trace(rays), rb = snell::Tracer(b).trace(rays);
  ASSERT_EQ(ra.segments.size(), rb.segments.size());
  for (std::size_t i = 0; i < ra.segments.size(); ++i) {
    const Segment &s = ra.segments[i], &t = rb.segments[i];
    EXPECT_EQ(s.medium, t.medium);
    EXPECT_EQ(s.how_started, t.how_started);
    EXPECT_EQ(s.how_ended, t.how_ended);
    EXPECT_EQ(s.parent, t.parent);
    // The decisions are identical; the points may differ in the last bits (a face's vertices
    // enter its intersection formulas in another order), so 1e-12 of the scene size.
    EXPECT_LT(snell::norm(s.end - t.end), 1e-12);
    EXPECT_LT(snell::norm(s.direction - t.direction), 1e-12);
  }
}

TEST(Tracer, MediumIsTheHighestPriorityContainingObject) {
  snell::Scene scene;
  scene.ambient = snell::Medium::constant(1.0003, "air");
  scene.objects.push_back(mesh_object("tank", water, snell::box({-5, -5, -5}, {5, 5, 5})));
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(2, 1.0)));
  scene.objects.push_back(mesh_object("rod", glass, snell::cylinder(0.2, -8, 8, 16), -1));
  const snell::Tracer tracer(scene);
  EXPECT_EQ(tracer.medium_at({0, 0, 0}), 1);       // ball: declared after the tank
  EXPECT_EQ(tracer.medium_at({0, 0, 3}), 0);       // rod inside the tank: lower priority
  EXPECT_EQ(tracer.medium_at({0, 0, 7}), 2);       // rod outside the tank
  EXPECT_EQ(tracer.medium_at({3, 3, 3}), 0);
  EXPECT_EQ(tracer.medium_at({0, 0, 9}), -1);
}

TEST(Tracer, TotalInternalReflectionKeepsTheWholeWeight) {
  // Inside a glass cube, a ray meeting the face x = 1 at 60° incidence (beyond the critical
  // 41.8°) is totally reflected.
  snell::Scene scene;
  scene.objects.push_back(mesh_object("cube", glass, snell::box({-1, -1, -1}, {1, 1, 1})));
  const snell::Tracer tracer(scene);
  const double th = 60 * std::numbers::pi / 180;
  const snell::SourceRay ray{{0.5, 0.0123, -0.8}, {std::cos(th), 0, std::sin(th)}};
  snell::TraceOptions options;
  options.max_depth = 1;
  const snell::TraceResult r = tracer.trace({&ray, 1}, options);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].medium, 0);
  EXPECT_EQ(r.segments[1].how_started, SegmentStart::total_internal_reflection);
  EXPECT_EQ(r.segments[1].weight, 1.0);
  EXPECT_EQ(r.segments[1].medium, 0);
  EXPECT_EQ(r.stats.total_internal_reflections, 1u);
}

TEST(Tracer, ResultsAreBitIdenticalWithOneAndTwoThreads) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(4, 1.0)));
  scene.objects.push_back(mesh_object("tank", water, snell::box({-2, -2, -2}, {2, 2, 2}), -1));
  std::vector<snell::SourceRay> rays;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) rays.push_back({{u(rng), u(rng), -1.9}, {u(rng) * 0.3, u(rng) * 0.3, 1}});
  const snell::Tracer tracer(scene);
  snell::TraceOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const snell::TraceResult a = tracer.trace(rays, one), b = tracer.trace(rays, two);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    ASSERT_EQ(a.segments[i].end, b.segments[i].end) << i;
    ASSERT_EQ(a.segments[i].weight, b.segments[i].weight) << i;
  }
  EXPECT_EQ(a.stats.escaped_weight, b.stats.escaped_weight);
}

TEST(Tracer, ABadRayIsReportedAndDisturbsNoOther) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(2, 1.0)));
  const snell::Tracer tracer(scene);
  const double nan = std::nan("");
  std::vector<snell::SourceRay> good{{{0, 0.1, -3}, {0, 0, 1}}, {{0.2, 0, -3}, {0, 0, 1}}};
  std::vector<snell::SourceRay> mixed{good[0], {{0, 0, -3}, {nan, 0, 1}}, {{0, 0, -3}, {0, 0, 0}},
                                      {{0, 0, -3}, {0, 0, 1}, 0.5, -1}, good[1]};
  const snell::TraceResult g = tracer.trace(good), m = tracer.trace(mixed);
  EXPECT_EQ(m.stats.refused, 3u);
  EXPECT_NE(m.rays[1].error.find("ray 1: direction"), std::string::npos) << m.rays[1].error;
  EXPECT_NE(m.rays[2].error.find("non-zero"), std::string::npos) << m.rays[2].error;
  EXPECT_NE(m.rays[3].error.find("weight"), std::string::npos) << m.rays[3].error;
  ASSERT_EQ(m.rays[4].count, g.rays[1].count);
  for (std::uint32_t i = 0; i < g.rays[1].count; ++i)
    EXPECT_EQ(m.segments[m.rays[4].first + i].end, g.segments[g.rays[1].first + i].end);
}

// Issue 8 §4: bad rays (NaN, infinite or zero-length directions, a NaN origin) scattered through a
// batch of 600 are refused each for itself, and every other ray's tree is bit for bit the tree it
// has in the batch without them, with 1 thread and with 2 (the parents and ray indices compared
// relative to the tree's and the batch's positions, the doubles by their bits).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const snell::Vec3d& a, const snell::Vec3d& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

TEST(Tracer, BadRaysInABatchLeaveEveryOtherTreeBitIdenticalWithOneAndTwoThreads) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("ball", glass, snell::icosphere(3, 1.0)));
  scene.objects.push_back(mesh_object("tank", water, snell::box({-2, -2, -2}, {2, 2, 2}), -1));
  const snell::Tracer tracer(scene);
  std::vector<snell::SourceRay> clean;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 600; ++i) clean.push_back({{u(rng), u(rng), -1.9}, {u(rng) * 0.3, u(rng) * 0.3, 1}});
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<snell::SourceRay> bad{{{0, 0, -1.9}, {nan, 0, 1}},
                                          {{0, 0, -1.9}, {0, 0, 0}},
                                          {{0, 0, -1.9}, {0, inf, 1}},
                                          {{nan, 0, -1.9}, {0, 0, 1}}};
  std::vector<snell::SourceRay> mixed;
  std::vector<std::size_t> clean_index;  // of each mixed ray; SIZE_MAX for a bad one
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (i % 97 == 0) {
      mixed.push_back(bad[(i / 97) % bad.size()]);
      clean_index.push_back(SIZE_MAX);
    }
    mixed.push_back(clean[i]);
    clean_index.push_back(i);
  }
  snell::TraceOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const snell::TraceResult reference = tracer.trace(clean, one);
  ASSERT_EQ(reference.stats.refused, 0u);
  for (const snell::TraceOptions& options : {one, two}) {
    const snell::TraceResult m = tracer.trace(mixed, options);
    EXPECT_EQ(m.stats.refused, 7u) << "threads " << options.threads;
    EXPECT_EQ(m.stats.segments, reference.stats.segments);
    EXPECT_TRUE(same_bits(m.stats.escaped_weight, reference.stats.escaped_weight));
    for (std::size_t k = 0; k < mixed.size(); ++k) {
      const snell::RayRecord& got = m.rays[k];
      if (clean_index[k] == SIZE_MAX) {
        EXPECT_FALSE(got.error.empty()) << "ray " << k;
        EXPECT_NE(got.error.find("ray " + std::to_string(k) + ": "), std::string::npos) << got.error;
        EXPECT_EQ(got.count, 0u);
        continue;
      }
      const std::size_t c = clean_index[k];
      const snell::RayRecord& want = reference.rays[c];
      ASSERT_TRUE(got.error.empty()) << got.error;
      ASSERT_EQ(got.count, want.count) << "ray " << k << ", threads " << options.threads;
      for (std::uint32_t j = 0; j < want.count; ++j) {
        const snell::Segment& a = m.segments[got.first + j];
        const snell::Segment& b = reference.segments[want.first + j];
        const auto relative = [](std::int32_t parent, std::uint32_t first) {
          return parent < 0 ? -1 : parent - static_cast<std::int32_t>(first);
        };
        ASSERT_TRUE(same_bits(a.start, b.start) && same_bits(a.end, b.end) &&
                    same_bits(a.direction, b.direction) && same_bits(a.weight, b.weight) &&
                    same_bits(a.wavelength_um, b.wavelength_um) && a.medium == b.medium &&
                    relative(a.parent, got.first) == relative(b.parent, want.first) &&
                    a.hit_object == b.hit_object && a.ray == k && b.ray == c && a.depth == b.depth &&
                    a.how_started == b.how_started && a.how_ended == b.how_ended)
            << "ray " << k << " segment " << j << ", threads " << options.threads;
      }
    }
  }
}

TEST(Tracer, WavelengthOutsideAMediumIsRefusedForThatRay) {
  snell::Scene scene;
  scene.objects.push_back(mesh_object("water", snell::material("water"), snell::icosphere(1, 1.0)));
  const snell::Tracer tracer(scene);
  const snell::SourceRay ray{{0, 0, -3}, {0, 0, 1}, 2.0};
  const snell::TraceResult r = tracer.trace({&ray, 1});
  EXPECT_NE(r.rays[0].error.find("outside the valid range"), std::string::npos) << r.rays[0].error;
  EXPECT_NE(r.rays[0].error.find("'water'"), std::string::npos) << r.rays[0].error;
}

TEST(Tracer, OpenMeshesAreRefusedNamingTheObjectAndEdge) {
  snell::TriangleMesh open = snell::box({0, 0, 0}, {1, 1, 1});
  open.faces.pop_back();
  snell::Scene scene;
  scene.objects.push_back(mesh_object("lid-less", glass, open));
  try {
    snell::Tracer tracer(scene);
    FAIL() << "an open mesh was accepted";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'lid-less'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not closed: edge"), std::string::npos) << e.what();
  }
}

TEST(Tracer, BadOptionsAreRefused) {
  snell::TraceOptions o;
  o.min_weight = 2;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_weight"), std::string::npos);
  snell::Scene scene;
  const snell::Tracer tracer(scene);
  EXPECT_THROW(tracer.trace(o), snell::InvalidInput);
}

TEST(Tracer, AnalyticSphereAndFineMeshAgreeToTheTessellationError) {
  // The same glass ball, analytic and as an icosphere of 5 subdivisions (20,480 faces, edges
  // about 0.038 r). Its vertices lie on the sphere; a face's centre lies inside it by at most
  // about circumradius²/(2r) = (0.038/√3)² / 2 ≈ 2.4e-4 r: the tessellation error.
  snell::Scene analytic, meshed;
  analytic.objects.push_back(solid_object("ball", glass, snell::SphereShape{1.0}));
  meshed.objects.push_back(mesh_object("ball", glass, snell::icosphere(5, 1.0)));
  std::vector<snell::SourceRay> rays;
  for (int i = 0; i < 21; ++i) rays.push_back({{0, -0.6 + 0.06 * i, -3}, {0, 0, 1}});
  snell::TraceOptions refracted_only;
  refracted_only.fresnel_reflections = false;
  const snell::TraceResult a = snell::Tracer(analytic).trace(rays, refracted_only);
  const snell::TraceResult m = snell::Tracer(meshed).trace(rays, refracted_only);
  ASSERT_EQ(a.segments.size(), m.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const snell::Segment &sa = a.segments[i], &sm = m.segments[i];
    EXPECT_EQ(sa.medium, sm.medium);
    if (sa.depth == 0) {
      // The entry point: along a ray at incidence θ (cos θ >= 0.8 here) the surfaces differ by
      // at most the tessellation error / cos θ = 3e-4.
      EXPECT_LT(snell::norm(sa.end - sm.end), 3e-4) << i;
    } else if (sa.how_ended == SegmentEnd::escaped) {
      // An escaped segment is drawn escape_length long, so compare where it points: each of the
      // two refractions turns a facet's tilt (<= 0.02 rad) into a direction error of at most
      // (n − 1) · tilt = 0.01 rad, so 0.03 rad in all leaves room.
      EXPECT_LT(snell::norm(sa.direction - sm.direction), 0.03) << i;
    } else {
      // Beyond it the facet normals (tilted up to ~half the edge angle, 0.02 rad) steer the ray;
      // over ~2 mm of glass that moves the exit point by at most ~0.05 mm.
      EXPECT_LT(snell::norm(sa.end - sm.end), 0.05) << i;
    }
  }
}

TEST(Tracer, AnalyticSolidsAndTheirTessellationsAgreeToTheTolerance) {
  // Each solid traced analytically and as tessellate(solid, tolerance): where a ray first meets
  // it the two surfaces are at most `tolerance` apart along the normal, so the entry points
  // differ by at most tolerance / cos θ (θ the incidence; rays within 78° of grazing are
  // compared) plus rounding; both paths make the same decisions (same media, same number of
  // segments).
  const double tolerance = 1e-4;
  const snell::RigidTransform placed = snell::RigidTransform::axis_angle({1, 1, 0}, 20, {0.3, -0.2, 0.1});
  const std::vector<snell::AnalyticSolid> solids = {
      snell::AnalyticSolid(snell::SphereShape{2.0}, placed),
      snell::AnalyticSolid(snell::CylinderShape{1.5, -1, 1}, placed),
      snell::AnalyticSolid(snell::LensShape{{0.2, 0}, {-0.25, -1.5}, 1.2, 1.8}, placed)};
  snell::TessellationOptions t;
  t.tolerance = tolerance;
  for (const snell::AnalyticSolid& solid : solids) {
    snell::Scene analytic, meshed;
    analytic.objects.push_back({"solid", glass, 0, solid});
    meshed.objects.push_back({"solid", glass, 0, snell::tessellate(solid, t)});
    std::vector<snell::SourceRay> rays;
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j)
        rays.push_back({{-0.7 + 0.1 * i, -0.7 + 0.1 * j, -6}, {0.01 * i, -0.005 * j, 1}});
    snell::TraceOptions refracted_only;
    refracted_only.fresnel_reflections = false;
    const snell::TraceResult a = snell::Tracer(analytic).trace(rays, refracted_only);
    const snell::TraceResult m = snell::Tracer(meshed).trace(rays, refracted_only);
    int compared = 0;
    for (std::size_t r = 0; r < rays.size(); ++r) {
      ASSERT_EQ(a.rays[r].count, m.rays[r].count) << solid << " ray " << r;
      const Segment& sa = a.segments[a.rays[r].first];
      const Segment& sm = m.segments[m.rays[r].first];
      if (sa.how_ended != SegmentEnd::interface) continue;
      // The analytic normal is parallel to n2 d2 − n1 d1 (Snell's law in vector form).
      const Segment& inside = a.segments[a.rays[r].first + 1];
      const Vec3d normal = snell::normalized(1.5 * inside.direction - 1.0 * sa.direction);
      const double cos_theta = std::abs(snell::dot(sa.direction, normal));
      if (cos_theta < 0.2) continue;  // near grazing the bound grows without limit
      EXPECT_LT(snell::norm(sa.end - sm.end), tolerance / cos_theta + 1e-12)
          << solid << " ray " << r << ", cos θ = " << cos_theta;
      for (std::uint32_t k = 0; k < a.rays[r].count; ++k)
        EXPECT_EQ(a.segments[a.rays[r].first + k].medium, m.segments[m.rays[r].first + k].medium);
      ++compared;
    }
    EXPECT_GT(compared, 50) << solid;
  }
}

}  // namespace
