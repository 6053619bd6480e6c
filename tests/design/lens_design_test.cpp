// Tests of core/real_ray.hpp (the templated conic trace) and design/lens_design.hpp
// (optimize_lens): agreement with trace_real_ray, Jacobians against Ridders' differences, and
// oracles with closed-form optima, each from a generic start far from the answer.
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/real_ray.hpp>
#include <snell/core/sequential.hpp>
#include <snell/design/lens_design.hpp>
#include <snell/design/paraxial_residual.hpp>
#include <snell/design/transverse_ray_residual.hpp>

#include <ceres/cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/jet.h>

#include <gtest/gtest.h>

#include "scaled_cost.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using snell::LensParameter;
using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;
using snell::Vec3d;

// trace_conic_ray<double> performs the same operations as trace_real_ray in the same order with
// the same certified refraction kernel, so the points should be bit-identical; 1e-15 relative
// (≈ 4.5 u) is the brief's bound and leaves room for a compiler contracting a·b + c differently in
// the inlined template than in sequential.cpp.
constexpr double kTraceAgreement = 1e-15;
// GradientChecker compares the Jet Jacobian with Ridders' extrapolated central differences, whose
// own error for this smooth trace (a few closed-form roots and refractions) is ~1e-10 relative;
// 1e-7 is the brief's bound, far below any real derivative bug (a wrong term is an O(1) error).
constexpr double kGradientCheckPrecision = 1e-7;
// Oracle tolerances. The convergence criterion is |ΔK| ≤ 1e-8 and RMS spot ≤ 1e-9 f.
// The converged residual is the rounding of the traced image point, ~u·z_image ≈ 2e-14 mm; the
// sensitivity of the marginal ray's landing point to K is ~h⁴c³/8·(n−1)/n·(z/R) ≈ 1e-2 mm per
// unit K, so K is determined to ~1e-12 and c to ~1e-15 relative. The bounds below (1e-8 for K,
// 1e-10 relative for R, 1e-9·f for the RMS spot) are the and leave 3–4 orders of margin.
constexpr double kConicTolerance = 1e-8;
constexpr double kRadiusRelativeTolerance = 1e-10;
constexpr double kRmsSpotPerFocal = 1e-9;
constexpr int kMaxIterations = 50;

SequentialSurface surface(double c, double k, double thickness, Medium after) {
  SequentialSurface s;
  s.curvature = c, s.conic = k, s.thickness = thickness, s.medium_after = std::move(after);
  return s;
}

double relative(double a, double b) {
  return std::fabs(a - b) / std::max(std::fabs(b), std::numeric_limits<double>::min());
}

// ---------------------------------------------------------------------------------------------
// trace_conic_ray

SequentialLens random_lens(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> radius(8, 200), conic(-3, 1), thick(2, 10), index(1.4, 1.9);
  std::bernoulli_distribution sign(0.5), flat(0.15);
  SequentialLens lens;
  const int n = 1 + static_cast<int>(rng() % 6);
  for (int i = 0; i < n; ++i) {
    const double c = flat(rng) ? 0.0 : (sign(rng) ? 1 : -1) / radius(rng);
    const Medium after = i % 2 == 0 ? Medium::constant(index(rng)) : Medium();
    lens.surfaces.push_back(surface(c, conic(rng), thick(rng), after));
  }
  return lens;
}

/// trace_conic_ray<double> against trace_real_ray on 200 random lenses × 50 rays (origins within
/// ±max_height, slopes within ±max_slope): the same fate and surface, and the image point and
/// direction within kTraceAgreement (and, for conics, the same z). Both outcomes must be exercised
/// (> 1000 arrived, > 100 stopped) for the agreement to mean something.
void expect_conic_trace_agrees(SequentialLens (*make_lens)(std::mt19937_64&), std::uint64_t seed,
                               double max_height, double max_slope, bool same_z, const char* label) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> height(-max_height, max_height), slope(-max_slope, max_slope), z0(-5, 0);
  int arrived = 0, stopped = 0, identical = 0;
  for (int lens_case = 0; lens_case < 200; ++lens_case) {
    const SequentialLens lens = make_lens(rng);
    const auto surfaces = snell::conic_surfaces(lens, 0.5875618);
    double z_image = 0;
    for (const auto& s : lens.surfaces) z_image += s.thickness;
    z_image += 10 * snell::final_direction_sign(lens);  // beyond the last vertex, in the light's way
    for (int ray = 0; ray < 50; ++ray) {
      const Vec3d o{height(rng), height(rng), z0(rng)};
      const Vec3d d{slope(rng), slope(rng), 1};
      const snell::RealRay want = snell::trace_real_ray(lens, 0.5875618, o, d, z_image);
      const auto got = snell::trace_conic_ray<double>(surfaces, 1.0, o, d, z_image);
      ASSERT_EQ(static_cast<int>(got.fate), static_cast<int>(want.fate)) << "lens " << lens_case;
      ASSERT_EQ(got.surface, want.surface);
      if (want.fate != snell::RayFate::arrived) {
        ++stopped;
        continue;
      }
      ++arrived;
      identical += got.point == want.point && got.direction == want.direction;
      const double scale = std::max(1.0, std::hypot(want.point.x, want.point.y));
      EXPECT_LE(std::fabs(got.point.x - want.point.x), kTraceAgreement * scale) << got.point;
      EXPECT_LE(std::fabs(got.point.y - want.point.y), kTraceAgreement * scale) << got.point;
      if (same_z) {
        EXPECT_EQ(got.point.z, want.point.z);
      }
      EXPECT_LE(std::fabs(got.direction.x - want.direction.x), kTraceAgreement);
      EXPECT_LE(std::fabs(got.direction.y - want.direction.y), kTraceAgreement);
    }
  }
  std::cout << label << arrived << " rays arrived (" << identical << " bit-identical to trace_real_ray), "
            << stopped << " stopped (same fate and surface)\n";
  EXPECT_GT(arrived, 1000);
  EXPECT_GT(stopped, 100);
}

TEST(TraceConicRay, AgreesWithTraceRealRayForDouble) {
  expect_conic_trace_agrees(random_lens, 20261215, 11, 0.2, true, "");
}

// A random lens of random_lens's kind in which each surface is a mirror with probability 1/3: its
// medium_after is then the medium before it, and the thicknesses after it change sign (Zemax's
// convention: negative while the light travels towards −z). Mirrors of any curvature and conic,
// one or several, in air or inside glass (a Mangin mirror).
SequentialLens random_mirror_lens(std::mt19937_64& rng) {
  SequentialLens lens = random_lens(rng);
  double sign = 1;
  Medium before = lens.object_medium;
  for (SequentialSurface& s : lens.surfaces) {
    if (rng() % 3 == 0) {
      s.mirror = true;
      s.medium_after = before;
      sign = -sign;
    }
    s.thickness = sign * std::fabs(s.thickness);
    before = s.medium_after;
  }
  return lens;
}

// With mirrors, trace_conic_ray<double> reflects by the same certified snell::reflect as
// trace_real_ray: the same fates and bit-identical points (the same kTraceAgreement bound).
TEST(TraceConicRay, AgreesWithTraceRealRayForDoubleWithMirrors) {
  expect_conic_trace_agrees(random_mirror_lens, 20261218, 11, 0.2, true, "mirrors: ");
}

TEST(TraceConicRay, JetValuesAreTheDoubleTrace) {
  using J = ceres::Jet<double, 2>;
  SequentialLens lens;
  lens.surfaces = {surface(1 / 40.0, -0.7, 6, Medium::constant(1.6)), surface(-1 / 90.0, 2, 80, Medium())};
  const auto sd = snell::conic_surfaces(lens, 0.55);
  std::vector<snell::ConicSurface<J>> sj;
  for (const auto& s : sd) sj.push_back({J(s.curvature), J(s.conic), J(s.thickness), s.index_after, 0, {}});
  sj[0].curvature = J(sd[0].curvature, 0), sj[1].conic = J(sd[1].conic, 1);
  const auto rd = snell::trace_conic_ray<double>(sd, 1.0, Vec3d{0, 7, 0}, Vec3d{0, 0.05, 1}, 86);
  const auto rj = snell::trace_conic_ray<J>(sj, 1.0, {J(0), J(7), J(0)}, {J(0), J(0.05), J(1)}, 86);
  ASSERT_EQ(rd.fate, snell::RayFate::arrived);
  ASSERT_EQ(rj.fate, snell::RayFate::arrived);
  // The Jet's value comes from the generic (uncertified) refraction algebra, cancellation-free,
  // so within a few u per operation of the certified double: 1e-13 relative over two surfaces.
  EXPECT_NEAR(rj.point.y.a, rd.point.y, 1e-13 * std::fabs(rd.point.y));
  EXPECT_TRUE(std::isfinite(rj.point.y.v[0]) && std::isfinite(rj.point.y.v[1]));
}

// The Jet trace through mirrors: snell::reflect<Jet> is the generic d − 2 (d·n)/|n|² n (a few u per
// operation), so the values agree with the certified double trace to ~1e-13 relative, as for
// refraction; the derivatives are finite. A Cassegrain (paraboloid primary, hyperboloid
// secondary) and a Mangin mirror (refraction, reflection inside the glass, refraction).
TEST(TraceConicRay, JetValuesThroughMirrorsAreTheDoubleTrace) {
  using J = ceres::Jet<double, 2>;
  SequentialLens cassegrain;
  SequentialSurface primary = surface(-1 / 400.0, -1, -150, Medium());
  SequentialSurface secondary = surface(-1 / 133.33333333333334, -2.5, 200, Medium());
  primary.mirror = secondary.mirror = true;
  cassegrain.surfaces = {primary, secondary};
  SequentialLens mangin;
  const Medium glass = Medium::constant(1.5);
  SequentialSurface back = surface(-1 / 250.0, 0, -5, glass);
  back.mirror = true;
  mangin.surfaces = {surface(-1 / 300.0, 0, 5, glass), back, surface(-1 / 300.0, 0, -100, Medium())};
  for (const auto& [lens, z] : {std::pair{&cassegrain, 50.0}, std::pair{&mangin, -100.0}}) {
    const auto sd = snell::conic_surfaces(*lens, 0.55);
    std::vector<snell::ConicSurface<J>> sj;
    for (const auto& s : sd)
      sj.push_back({J(s.curvature), J(s.conic), J(s.thickness), s.index_after, 0, {}, s.mirror});
    sj[0].curvature = J(sd[0].curvature, 0), sj[1].conic = J(sd[1].conic, 1);
    for (const double h : {3.0, 20.0, -35.0}) {
      const auto rd = snell::trace_conic_ray<double>(sd, 1.0, Vec3d{0, h, 0}, Vec3d{0, 0.01, 1}, z);
      const snell::RealRay rr = snell::trace_real_ray(*lens, 0.55, Vec3d{0, h, 0}, Vec3d{0, 0.01, 1}, z);
      const auto rj = snell::trace_conic_ray<J>(sj, 1.0, {J(0), J(h), J(0)}, {J(0), J(0.01), J(1)}, z);
      ASSERT_EQ(rd.fate, snell::RayFate::arrived);
      ASSERT_EQ(rj.fate, snell::RayFate::arrived);
      EXPECT_EQ(rd.point, rr.point);
      EXPECT_EQ(rd.direction, rr.direction);
      EXPECT_NEAR(rj.point.y.a, rd.point.y, 1e-13 * std::max(1.0, std::fabs(rd.point.y)));
      EXPECT_NEAR(rj.direction.z.a, rd.direction.z, 1e-15);
      EXPECT_TRUE(std::isfinite(rj.point.y.v[0]) && std::isfinite(rj.point.y.v[1]));
    }
  }
}

// A random lens of random_lens's kind whose surfaces carry A4, A6, A8 terms with sags of up to
// ~0.2 mm at r = 10 mm, either sign (about a third of the surfaces stay plain conics).
SequentialLens random_aspheric_lens(std::mt19937_64& rng) {
  SequentialLens lens = random_lens(rng);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (SequentialSurface& s : lens.surfaces) {
    if (rng() % 3 == 0) continue;
    s.aspheric = {2e-5 * unit(rng), 2e-7 * unit(rng), 2e-9 * unit(rng)};
  }
  return lens;
}

// trace_conic_ray<double> meets an aspheric surface through intersect_surface itself (the
// certified Newton of trace_real_ray), so with aspheres too it must be bit-identical (the same
// 1e-15 bound as for conics, for the same reason).
TEST(TraceConicRay, AgreesWithTraceRealRayForDoubleAspheres) {
  expect_conic_trace_agrees(random_aspheric_lens, 20261216, 9, 0.15, false, "aspheres: ");
}

// The Jet trace's values through aspheres: intersect_surface's certified root, then one Newton
// step in Jets. At a certified root |f(t₀)| ≤ e_f ≈ γ32·Σ|terms of f| ≈ 3.6e-15 × (a few mm), so
// the end step moves t by ≤ e_f/|f′| ≈ 1e-14 mm; with the generic refraction algebra's few u per
// operation (1e-13 relative over two surfaces in JetValuesAreTheDoubleTrace) and up to six
// surfaces and ~100 mm of lever arm to the image plane, the image point agrees to ~1e-13 mm;
// kJetAsphereAgreement = 1e-11 (relative to max(1 mm, |point|)) leaves two orders of margin and is
// still 9 orders below what a wrong intersection (a step to the wrong root, a sag term missing)
// would give.
constexpr double kJetAsphereAgreement = 1e-11;
TEST(TraceConicRay, JetValuesThroughAspheresAreTheDoubleTrace) {
  using J = ceres::Jet<double, 2>;
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> height(-9, 9), slope(-0.15, 0.15);
  int arrived = 0;
  double worst = 0;
  for (int lens_case = 0; lens_case < 100; ++lens_case) {
    const SequentialLens lens = random_aspheric_lens(rng);
    const auto sd = snell::conic_surfaces(lens, 0.5875618);
    std::vector<snell::ConicSurface<J>> sj;
    for (const auto& s : sd) {
      snell::ConicSurface<J>& t = sj.emplace_back();
      t.curvature = J(s.curvature), t.conic = J(s.conic), t.thickness = J(s.thickness, 1);
      t.index_after = s.index_after, t.semi_diameter = s.semi_diameter;
      for (std::size_t k = 0; k < s.aspheric.size(); ++k)
        t.aspheric.push_back(k == 0 ? J(s.aspheric[k], 0) : J(s.aspheric[k]));
    }
    double z_image = 0;
    for (const auto& s : lens.surfaces) z_image += s.thickness;
    for (int ray = 0; ray < 20; ++ray) {
      const Vec3d o{height(rng), height(rng), 0};
      const Vec3d d{slope(rng), slope(rng), 1};
      const snell::RealRay want = snell::trace_real_ray(lens, 0.5875618, o, d, z_image + 10);
      const auto got = snell::trace_conic_ray<J>(sj, 1.0, {J(o.x), J(o.y), J(o.z)},
                                                 {J(d.x), J(d.y), J(d.z)}, z_image + 10);
      ASSERT_EQ(static_cast<int>(got.fate), static_cast<int>(want.fate)) << "lens " << lens_case;
      if (want.fate != snell::RayFate::arrived) continue;
      ++arrived;
      const double scale = std::max(1.0, std::hypot(want.point.x, want.point.y));
      const double error =
          std::max(std::fabs(got.point.x.a - want.point.x), std::fabs(got.point.y.a - want.point.y));
      worst = std::max(worst, error / scale);
      EXPECT_LE(error, kJetAsphereAgreement * scale) << "lens " << lens_case;
      EXPECT_TRUE(std::isfinite(got.point.y.v[0]) && std::isfinite(got.point.y.v[1]));
    }
  }
  std::cout << "aspheres, Jets: " << arrived << " rays arrived, largest |Jet − double| "
            << worst << " (relative to max(1 mm, |point|))\n";
  EXPECT_GT(arrived, 500);
}

TEST(TraceConicRay, MissAndTotalInternalReflectionAreFates) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 5.0, 0, 5, Medium::constant(1.5))};  // R = 5, ray at h = 8 misses
  auto r = snell::trace_conic_ray<double>(snell::conic_surfaces(lens, 0.55), 1.0, Vec3d{0, 8, 0},
                                          Vec3d{0, 0, 1}, 50);
  EXPECT_EQ(r.fate, snell::RayFate::missed_surface);
  EXPECT_EQ(r.surface, 1);
  lens.surfaces = {surface(0, 0, 5, Medium::constant(1.5)), surface(-1 / 11.0, 0, 20, Medium())};
  r = snell::trace_conic_ray<double>(snell::conic_surfaces(lens, 0.55), 1.0, Vec3d{0, 10, 0},
                                     Vec3d{0, 0, 1}, 50);  // sin θ = 10/11 > 1/1.5
  EXPECT_EQ(r.fate, snell::RayFate::total_internal_reflection);
  EXPECT_EQ(r.surface, 2);
}

// ---------------------------------------------------------------------------------------------
// TransverseRayResidual

using Cost = ceres::DynamicAutoDiffCostFunction<snell::TransverseRayResidual, 4>;

Cost* make_cost(const SequentialLens& lens, std::vector<snell::LensVariableSlot> slots, Vec3d o,
                Vec3d d, double z_image, double weight) {
  auto* cost = new Cost(new snell::TransverseRayResidual(snell::conic_surfaces(lens, 0.55), 1.0,
                                                         slots, {o, d}, {{0, 0, 0}, d}, z_image,
                                                         weight));
  cost->AddParameterBlock(static_cast<int>(slots.size()));
  cost->SetNumResiduals(2);
  return cost;
}

TEST(TransverseRayResidual, GradientCheckerAgreesWithJets) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)),
                   surface(-1 / 120.0, 1.5, 70, Medium())};
  const std::vector<snell::LensVariableSlot> slots = {{0, LensParameter::curvature},
                                                      {0, LensParameter::conic},
                                                      {1, LensParameter::curvature},
                                                      {1, LensParameter::conic}};
  // An off-axis field and a skew ray, so that both residual components and all four variables
  // have non-zero derivatives.
  const Vec3d d{0, std::sin(0.08), std::cos(0.08)};
  for (const Vec3d& o : {Vec3d{3, 6, 0}, Vec3d{-7, 2, 0}, Vec3d{0, -9, 0}}) {
    std::unique_ptr<Cost> cost(make_cost(lens, slots, o, d, 76, 0.3));
    const double x[] = {1 / 45.0, -0.5, -1 / 120.0, 1.5};
    const double* parameters[] = {x};
    ceres::NumericDiffOptions numeric;
    numeric.ridders_relative_initial_step_size = 1e-3;  // stays well inside the traced region
    const ceres::GradientChecker checker(
        cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
    EXPECT_LE(results.maximum_relative_error, kGradientCheckPrecision);
    std::cout << "GradientChecker: maximum relative error " << results.maximum_relative_error << '\n';
  }
}

using snell::testing::ScaledCost;

// The same check for the new variables: aspheric coefficients (implicit differentiation through
// one Newton step from intersect_surface's root) and thicknesses (the vertices after the gap
// move), on a lens with aspheres on both surfaces, an off-axis field and skew rays.
TEST(TransverseRayResidual, GradientCheckerAgreesForAspheresAndThicknesses) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)),
                   surface(-1 / 120.0, 1.5, 8, Medium()),
                   surface(1 / 80.0, 0, 4, Medium::constant(1.7)),
                   surface(0, 0, 60, Medium())};
  lens.surfaces[0].aspheric = {-3e-6, 2e-8};
  lens.surfaces[1].aspheric = {5e-6};
  const std::vector<snell::LensVariableSlot> slots = {{0, LensParameter::aspheric, 0},
                                                      {0, LensParameter::aspheric, 1},
                                                      {1, LensParameter::aspheric, 0},
                                                      {0, LensParameter::thickness},
                                                      {1, LensParameter::thickness},
                                                      {2, LensParameter::thickness}};
  const Vec3d d{0, std::sin(0.08), std::cos(0.08)};
  // Ceres' Ridders differences never step below an absolute 1e-3 (max(√ε,
  // ridders_relative_initial_step_size)), which would throw A4 ~ 1e-6 far off, so the check is on
  // x = scale·y with y of order 1 (the Jacobian columns times scale: the same derivative).
  const std::vector<double> scale = {1e-6, 1e-8, 1e-6, 1, 1, 1};
  for (const Vec3d& o : {Vec3d{3, 6, 0}, Vec3d{-7, 2, 0}, Vec3d{0, -9, 0}}) {
    const ScaledCost cost(make_cost(lens, slots, o, d, 85, 0.3), scale);
    const double x[] = {-3, 2, 5, 6, 8, 4};
    const double* parameters[] = {x};
    ceres::NumericDiffOptions numeric;
    numeric.ridders_relative_initial_step_size = 1e-3;
    const ceres::GradientChecker checker(
        &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
    EXPECT_LE(results.maximum_relative_error, kGradientCheckPrecision);
    std::cout << "GradientChecker, aspheres and thicknesses: maximum relative error "
              << results.maximum_relative_error << '\n';
  }
}

// Through a mirror: a Mangin mirror (the light refracts into the glass, reflects off the silvered
// back, refracts out towards −z), the back's curvature and conic and both (signed) thicknesses as
// variables, an off-axis field and skew rays.
TEST(TransverseRayResidual, GradientCheckerAgreesThroughAMirror) {
  SequentialLens lens;
  const Medium glass = Medium::constant(1.6);
  SequentialSurface back = surface(-1 / 250.0, 0.4, -5, glass);
  back.mirror = true;
  lens.surfaces = {surface(-1 / 300.0, 0, 5, glass), back, surface(-1 / 300.0, -2, -110, Medium())};
  const std::vector<snell::LensVariableSlot> slots = {{1, LensParameter::curvature},
                                                      {1, LensParameter::conic},
                                                      {0, LensParameter::thickness},
                                                      {1, LensParameter::thickness}};
  const Vec3d d{0, std::sin(0.02), std::cos(0.02)};
  const std::vector<double> scale = {0.01, 1, 1, 1};
  for (const Vec3d& o : {Vec3d{3, 6, 0}, Vec3d{-7, 12, 0}, Vec3d{0, -19, 0}}) {
    const ScaledCost cost(make_cost(lens, slots, o, d, -100, 0.3), scale);
    const double x[] = {-100 / 250.0, 0.4, 5, -5};
    const double* parameters[] = {x};
    ceres::NumericDiffOptions numeric;
    numeric.ridders_relative_initial_step_size = 1e-3;
    const ceres::GradientChecker checker(
        &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
    EXPECT_LE(results.maximum_relative_error, kGradientCheckPrecision);
    std::cout << "GradientChecker, through a mirror: maximum relative error "
              << results.maximum_relative_error << '\n';
  }
}

TEST(TransverseRayResidual, ReturnsFalseOnMissAndTotalInternalReflection) {
  SequentialLens lens;
  lens.surfaces = {surface(0, 0, 5, Medium::constant(1.5)), surface(-1 / 40.0, 0, 20, Medium())};
  const std::vector<snell::LensVariableSlot> slots = {{1, LensParameter::curvature}};
  std::unique_ptr<Cost> cost(make_cost(lens, slots, {0, 10, 0}, {0, 0, 1}, 25, 1));
  double residual[2] = {0, 0}, jacobian[2] = {0, 0};
  double* jacobians[] = {jacobian};
  for (const double c : {-1 / 11.0 /* TIR */, -1 / 9.0 /* miss */}) {
    const double* parameters[] = {&c};
    EXPECT_FALSE(cost->Evaluate(parameters, residual, nullptr)) << c;
    EXPECT_FALSE(cost->Evaluate(parameters, residual, jacobians)) << c;
  }
  const double c = -1 / 40.0;
  const double* parameters[] = {&c};
  EXPECT_TRUE(cost->Evaluate(parameters, residual, jacobians));
  EXPECT_TRUE(std::isfinite(residual[1]) && std::isfinite(jacobian[1]));
}

// Whether the undamped Gauss–Newton step from the start (curvature and conic of surface
// `surface`, 0-based) of an on-axis problem lands where some pupil ray cannot be traced.
bool gauss_newton_step_fails(const snell::LensDesignProblem& p, std::size_t surface,
                             std::array<double, 2> x0) {
  std::vector<std::unique_ptr<Cost>> costs;
  const double h = p.merit.epd / 2;
  for (const snell::PupilPoint& pp : snell::gaussian_quadrature(p.merit.rings, p.merit.arms))
    costs.emplace_back(make_cost(p.lens,
                                 {{surface, LensParameter::curvature}, {surface, LensParameter::conic}},
                                 {pp.x * h, pp.y * h, 0}, {0, 0, 1}, p.merit.z_image, pp.weight));
  double jtj[3] = {0, 0, 0}, jtr[2] = {0, 0};  // the normal equations
  for (const auto& cost : costs) {
    const double* parameters[] = {x0.data()};
    double r[2], jac[4];
    double* jacobians[] = {jac};
    if (!cost->Evaluate(parameters, r, jacobians)) return false;  // the start itself fails
    for (int k = 0; k < 2; ++k) {
      const double a = jac[2 * k], b = jac[2 * k + 1];
      jtj[0] += a * a, jtj[1] += a * b, jtj[2] += b * b;
      jtr[0] += a * r[k], jtr[1] += b * r[k];
    }
  }
  const double det = jtj[0] * jtj[2] - jtj[1] * jtj[1];
  const double x1[] = {x0[0] - (jtj[2] * jtr[0] - jtj[1] * jtr[1]) / det,
                       x0[1] - (jtj[0] * jtr[1] - jtj[1] * jtr[0]) / det};
  for (const auto& cost : costs) {
    const double* parameters[] = {x1};
    double r[2];
    if (!cost->Evaluate(parameters, r, nullptr)) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// optimize_lens: oracles

void expect_converged(const snell::LensDesign& d, double focal) {
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  EXPECT_LE(d.summary.iterations, kMaxIterations) << d.summary;
  EXPECT_LE(d.summary.final_rms, kRmsSpotPerFocal * focal) << d.summary;
  EXPECT_TRUE(std::isfinite(d.summary.final_cost));
}

// (a) One refracting surface, air into glass: the ellipsoid K = −1/n², R = f′(n − 1)/n images a
// collimated axial beam without aberration at the vertex distance f′ inside the glass.
TEST(OptimizeLens, OracleSingleSurfaceIntoGlass) {
  const double n = 1.5, f = 100;
  const double want_k = -1 / (n * n), want_r = f * (n - 1) / n;
  for (const double start_c : {1 / 60.0, 0.0}) {  // a sphere of R = 60 (want 33.3), and a flat
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(start_c, 0, f, Medium::constant(n))};
    p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    p.merit.epd = 20, p.merit.z_image = f;
    const snell::LensDesign d = snell::optimize_lens(p);
    std::cout << "oracle (a), start c = " << start_c << ": K = " << d.lens.surfaces[0].conic
              << " (want " << want_k << "), R = " << 1 / d.lens.surfaces[0].curvature << " (want "
              << want_r << "), |dK| = " << std::fabs(d.lens.surfaces[0].conic - want_k)
              << ", |dR|/R = " << relative(1 / d.lens.surfaces[0].curvature, want_r) << "\n  "
              << d.summary << '\n';
    expect_converged(d, f);
    EXPECT_LE(std::fabs(d.lens.surfaces[0].conic - want_k), kConicTolerance);
    EXPECT_LE(relative(1 / d.lens.surfaces[0].curvature, want_r), kRadiusRelativeTolerance);
  }
}

// (b) Plano-convex, flat face to the beam: the hyperboloid K = −n², R = −(n − 1) f_b (convex to
// the image) focuses the collimated beam at f_b behind the curved vertex, whatever the thickness.
TEST(OptimizeLens, OraclePlanoConvexFlatFaceFirst) {
  const double n = 1.5, fb = 100;
  const double want_k = -n * n, want_r = -(n - 1) * fb;
  for (const double thickness : {4.0, 25.0}) {
    for (const double start_c : {-1 / 100.0, 0.0}) {  // a sphere of R = −100 (want −50), a flat
      snell::LensDesignProblem p;
      p.lens.surfaces = {surface(0, 0, thickness, Medium::constant(n)),
                         surface(start_c, 0, fb, Medium())};
      p.variables = {{2, LensParameter::curvature}, {2, LensParameter::conic}};
      p.merit.epd = 20, p.merit.z_image = thickness + fb;
      const snell::LensDesign d = snell::optimize_lens(p);
      std::cout << "oracle (b), thickness " << thickness << ", start c = " << start_c
                << ": K = " << d.lens.surfaces[1].conic << " (want " << want_k << "), R = "
                << 1 / d.lens.surfaces[1].curvature << " (want " << want_r << "), |dK| = "
                << std::fabs(d.lens.surfaces[1].conic - want_k) << ", |dR|/R = "
                << relative(1 / d.lens.surfaces[1].curvature, want_r) << "\n  " << d.summary
                << '\n';
      expect_converged(d, fb);
      EXPECT_LE(std::fabs(d.lens.surfaces[1].conic - want_k), kConicTolerance);
      EXPECT_LE(relative(1 / d.lens.surfaces[1].curvature, want_r), kRadiusRelativeTolerance);
      EXPECT_EQ(d.lens.surfaces[0].curvature, 0);  // frozen
    }
  }
}

// A bound that is active at the optimum: K ∈ [−0.3, 0.5] keeps the ellipsoid's −0.444 out of
// reach, so the answer is K = −0.3 with the curvature that is best for that K, found independently
// by a run with K frozen at −0.3. Ceres alone (projected Levenberg–Marquardt steps) stalls here and
// stops on parameter_tolerance with the curvature 2e-4 relative off and the RMS 1 % too large,
// after 76 iterations; optimize_lens's active set holds K on its bound and solves for c.
TEST(OptimizeLens, BoundedConicStopsOnItsBound) {
  const double n = 1.5, f = 100;
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, f, Medium::constant(n))};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic, -0.3, 0.5}};
  p.merit.epd = 20, p.merit.z_image = f;
  const snell::LensDesign d = snell::optimize_lens(p);
  std::cout << "bounded: K = " << d.lens.surfaces[0].conic << ", c = "
            << d.lens.surfaces[0].curvature << "\n  " << d.summary << '\n';
  EXPECT_TRUE(d.summary.IsSolutionUsable()) << d.summary;
  EXPECT_EQ(d.lens.surfaces[0].conic, -0.3);  // on the bound, exactly (projection)
  EXPECT_LT(d.summary.final_rms, d.summary.initial_rms);
  EXPECT_GE(d.summary.active_set_rounds, 2);
  EXPECT_LE(d.summary.iterations, kMaxIterations);

  snell::LensDesignProblem frozen = p;
  frozen.lens.surfaces[0].conic = -0.3;
  frozen.variables = {{1, LensParameter::curvature}};
  const snell::LensDesign reference = snell::optimize_lens(frozen);
  ASSERT_TRUE(reference.summary.IsSolutionUsable()) << reference.summary;
  // A non-zero-residual least-squares optimum: the cost is flat to second order there, so the
  // curvature is determined to about √(cost rounding) ≈ √(1e-16) = 1e-8 relative; 1e-6 is safe.
  EXPECT_NEAR(d.lens.surfaces[0].curvature, reference.lens.surfaces[0].curvature,
              1e-6 * std::fabs(reference.lens.surfaces[0].curvature));
  EXPECT_NEAR(d.summary.final_rms, reference.summary.final_rms, 1e-9 * reference.summary.final_rms);
}

TEST(OptimizeLens, StartWhoseRaysMissIsAFailureNotANaN) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 5.0, 0, 100, Medium::constant(1.5))};  // R = 5 < h = 10
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
  p.merit.epd = 20, p.merit.z_image = 100;
  const snell::LensDesign d = snell::optimize_lens(p);
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::failure);
  EXPECT_FALSE(d.summary.IsSolutionUsable());
  EXPECT_EQ(d.lens.surfaces[0].curvature, 1 / 5.0);  // the start, untouched
  EXPECT_NE(d.summary.BriefReport().find("FAILURE"), std::string::npos);
}

TEST(OptimizeLens, StartWithTotalInternalReflectionIsAFailure) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(0, 0, 5, Medium::constant(1.5)), surface(-1 / 11.0, 0, 100, Medium())};
  p.variables = {{2, LensParameter::curvature}, {2, LensParameter::conic}};
  p.merit.epd = 20, p.merit.z_image = 105;
  const snell::LensDesign d = snell::optimize_lens(p);
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::failure) << d.summary;
}

// Starts from which the undamped Gauss–Newton step (Ceres' first Levenberg–Marquardt step, its
// initial trust region being 1e4) overshoots to shapes where marginal rays miss the surface: the
// cost function returns false, Ceres rejects the step and shrinks the trust region, and the run
// still reaches the oracle's answer. (a) from a nearly flat sphere, R = 1000 mm; (b) from a
// concave (diverging) hyperboloid-like start, R = +100 mm, K = 3, the wrong sign of power.
TEST(OptimizeLens, RecoversFromStepsThatMakeRaysMiss) {
  const double n = 1.5, f = 100;
  {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(1 / 1000.0, 0, f, Medium::constant(n))};
    p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    p.merit.epd = 20, p.merit.z_image = f;
    ASSERT_TRUE(gauss_newton_step_fails(p, 0, {1 / 1000.0, 0}));
    const snell::LensDesign d = snell::optimize_lens(p);
    std::cout << "recovery (a): |dK| = " << std::fabs(d.lens.surfaces[0].conic + 1 / (n * n))
              << ", |dR|/R = " << relative(1 / d.lens.surfaces[0].curvature, f * (n - 1) / n)
              << "\n  " << d.summary << '\n';
    expect_converged(d, f);
    EXPECT_LE(std::fabs(d.lens.surfaces[0].conic + 1 / (n * n)), kConicTolerance);
    EXPECT_LE(relative(1 / d.lens.surfaces[0].curvature, f * (n - 1) / n), kRadiusRelativeTolerance);
  }
  {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(0, 0, 5, Medium::constant(n)), surface(1 / 100.0, 3, f, Medium())};
    p.variables = {{2, LensParameter::curvature}, {2, LensParameter::conic}};
    p.merit.epd = 20, p.merit.z_image = 5 + f;
    ASSERT_TRUE(gauss_newton_step_fails(p, 1, {1 / 100.0, 3}));
    const snell::LensDesign d = snell::optimize_lens(p);
    std::cout << "recovery (b): |dK| = " << std::fabs(d.lens.surfaces[1].conic + n * n)
              << ", |dR|/R = " << relative(1 / d.lens.surfaces[1].curvature, -(n - 1) * f)
              << "\n  " << d.summary << '\n';
    expect_converged(d, f);
    EXPECT_LE(std::fabs(d.lens.surfaces[1].conic + n * n), kConicTolerance);
    EXPECT_LE(relative(1 / d.lens.surfaces[1].curvature, -(n - 1) * f), kRadiusRelativeTolerance);
  }
}

// Robustness (issue 6, §3): 100 random starts per oracle, fixed seed. A start is a conic with
// |R| log-uniform in [1.5 h, 20 f] (h the beam's semi-diameter), either sign, and K uniform in
// [−1, 1], redrawn until every pupil ray can be traced (a start whose rays miss is a reported
// failure, tested above, not a convergence failure). Converged: the criterion, |ΔK| ≤ 1e-8
// and RMS spot ≤ 1e-9 f within 50 iterations. The issue asks for ≥ 95 %.
TEST(OptimizeLens, RandomStartsConverge) {
  const double n = 1.5, f = 100, h = 10;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> log_r(std::log(1.5 * h), std::log(20 * f)), conic(-1, 1);
  std::bernoulli_distribution sign(0.5);
  for (const char oracle : {'a', 'b'}) {
    int converged = 0, tried = 0;
    double worst_time = 0;
    while (tried < 100) {
      const double c = (sign(rng) ? 1 : -1) * std::exp(-log_r(rng)), k = conic(rng);
      snell::LensDesignProblem p;
      std::size_t surface_index = 0;
      if (oracle == 'a') {
        p.lens.surfaces = {surface(c, k, f, Medium::constant(n))};
        p.merit.z_image = f;
      } else {
        p.lens.surfaces = {surface(0, 0, 5, Medium::constant(n)), surface(c, k, f, Medium())};
        p.merit.z_image = 5 + f;
        surface_index = 1;
      }
      const int number = static_cast<int>(surface_index) + 1;
      p.variables = {{number, LensParameter::curvature}, {number, LensParameter::conic}};
      p.merit.epd = 2 * h;
      const snell::LensDesign d = snell::optimize_lens(p);
      if (d.summary.termination == snell::LensDesignTermination::failure &&
          d.summary.initial_cost == 0)
        continue;  // the start itself cannot be traced: redraw
      ++tried;
      const double want_k = oracle == 'a' ? -1 / (n * n) : -n * n;
      const auto& s = d.lens.surfaces[surface_index];
      const bool ok = d.summary.IsSolutionUsable() && d.summary.iterations <= kMaxIterations &&
                      std::fabs(s.conic - want_k) <= kConicTolerance &&
                      d.summary.final_rms <= kRmsSpotPerFocal * f;
      converged += ok;
      worst_time = std::max(worst_time, d.summary.total_time_in_seconds);
      EXPECT_TRUE(std::isfinite(s.conic) && std::isfinite(s.curvature));
      if (!ok)
        std::cout << "oracle (" << oracle << ") start c = " << c << ", K = " << k << ": K -> "
                  << s.conic << ", R -> " << 1 / s.curvature << "\n  " << d.summary << '\n';
    }
    std::cout << "oracle (" << oracle << "): " << converged << " of " << tried
              << " random starts converged; slowest run " << 1e3 * worst_time << " ms\n";
    EXPECT_GE(converged, 95);
  }
}

// (c) The aplanatic points of a sphere. A sphere of radius ρ between glass (n, inside) and air
// images a point inside the glass at distance ρ/n from its centre — on the side away from the
// vertex the light leaves through — perfectly, to all orders (spherical aberration zero, the sine
// condition holds), to the virtual point at distance n ρ from the centre on the same side
// (Born & Wolf §4.2.3; Welford, Aberrations of Optical Systems §5.4: from the vertex
// L = R (n + n′)/n, L′ = R (n + n′)/n′, here n′ = 1). The merit is collimated, so the point source
// inside the glass is made by oracle (a)'s answer in front: the ellipsoid R1 = 10, K = −1/n²
// focuses the axial beam perfectly at f′ = n R1/(n − 1) = 30 mm, and the rays diverge from there
// (a cone of 18°) to surface 2, the sphere R2 = −ρ = −10 (convex to the image) at z = t, its centre
// at t − ρ. The image plane is fixed at the virtual aplanatic image z_I = f′ − ρ (n − 1/n).
// Variables: t (surface 1's thickness: where the object point sits in the sphere) and K2 (the
// shape of surface 2). Zero spot at z_I needs the paraxial image there, f′ = t − ρ − ρ/n, so
// t = f′ + ρ (1 + 1/n) = 46.667, and no spherical aberration at any order, which for these
// conjugates the sphere gives: K2 = 0 (the Cartesian oval of the aplanatic pair is the sphere
// itself). Both are found from generic starts; the paraxial condition alone fixes neither K2 nor,
// with K2 ≠ 0, a zero spot. (Curvature and thickness together, z_I fixed, make a curved
// Rosenbrock-like valley — the paraxial focus — along which Levenberg–Marquardt crawls: 2 of 100
// random starts converged within 50 iterations; docs/DESIGN.md.)
struct AplanaticOracle {
  double n = 1.5, r1 = 10, f = 30, rho = 10;
  double z_image() const { return f - rho * (n - 1 / n); }
  double thickness() const { return f + rho * (1 + 1 / n); }
  snell::LensDesignProblem problem(double t, double k2) const {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(1 / r1, -1 / (n * n), t, Medium::constant(n)),
                       surface(-1 / rho, k2, 0, Medium())};
    p.variables = {{1, LensParameter::thickness}, {2, LensParameter::conic}};
    p.merit.epd = 20, p.merit.z_image = z_image();
    return p;
  }
};
// Converged: t to 1e-8 relative and |K2| ≤ 1e-8 (the issue's), RMS spot ≤ 1e-9 f′ (f′ = 30 mm,
// the front surface's focal length, the system's scale) within 50 iterations. Achievable: the
// spot is first order in Δt (defocus, ~NA·Δt ≈ 0.3 Δt) and ~1e-2 mm per unit K2, against the
// ~1e-14 mm rounding floor, so t is determined to ~1e-15 relative and K2 to ~1e-12.
constexpr double kAplanaticRelativeTolerance = 1e-8;

TEST(OptimizeLens, OracleAplanaticSphere) {
  const AplanaticOracle o;
  for (const auto& [t, k2] : {std::pair{40.0, 0.5}, std::pair{58.0, -1.0}, std::pair{35.0, -0.5}}) {
    const snell::LensDesign d = snell::optimize_lens(o.problem(t, k2));
    const double got_t = d.lens.surfaces[0].thickness, got_k = d.lens.surfaces[1].conic;
    std::cout << "oracle (c), start t = " << t << ", K2 = " << k2 << ": t = " << got_t << " (want "
              << o.thickness() << "), K2 = " << got_k << " (want 0), |dt|/t = "
              << relative(got_t, o.thickness()) << "\n  " << d.summary << '\n';
    expect_converged(d, o.f);
    EXPECT_LE(relative(got_t, o.thickness()), kAplanaticRelativeTolerance);
    EXPECT_LE(std::fabs(got_k), kConicTolerance);
    EXPECT_EQ(d.lens.surfaces[1].curvature, -1 / o.rho);  // frozen
  }
}

// 100 random starts: t uniform in [31, 41] ∪ [52, 62] mm (the object point 1–11 mm from the answer
// 46.667 either way; beyond 62 the marginal rays miss the sphere), K2 uniform in ±[0.2, 1],
// redrawn until every pupil ray can be traced.
TEST(OptimizeLens, OracleAplanaticSphereFromRandomStarts) {
  const AplanaticOracle o;
  std::mt19937_64 rng(63);
  std::uniform_real_distribution<double> offset(1, 11), conic(0.2, 1);
  std::bernoulli_distribution sign(0.5);
  int converged = 0, tried = 0, worst_iterations = 0;
  double worst_time = 0, total_time = 0, total_iterations = 0, worst_dt = 0, worst_k = 0;
  while (tried < 100) {
    const double t = o.thickness() + (sign(rng) ? 1 : -1) * offset(rng);
    const double k2 = (sign(rng) ? 1 : -1) * conic(rng);
    const snell::LensDesign d = snell::optimize_lens(o.problem(t, k2));
    if (d.summary.termination == snell::LensDesignTermination::failure && d.summary.initial_cost == 0)
      continue;
    ++tried;
    const double dt = relative(d.lens.surfaces[0].thickness, o.thickness());
    const double dk = std::fabs(d.lens.surfaces[1].conic);
    const bool ok = d.summary.IsSolutionUsable() && d.summary.iterations <= kMaxIterations &&
                    dt <= kAplanaticRelativeTolerance && dk <= kConicTolerance &&
                    d.summary.final_rms <= kRmsSpotPerFocal * o.f;
    converged += ok;
    if (ok) {
      worst_iterations = std::max(worst_iterations, d.summary.iterations);
      worst_dt = std::max(worst_dt, dt), worst_k = std::max(worst_k, dk);
    } else {
      std::cout << "oracle (c) start t = " << t << ", K2 = " << k2 << ": t -> "
                << d.lens.surfaces[0].thickness << ", K2 -> " << d.lens.surfaces[1].conic
                << "\n  " << d.summary << '\n';
    }
    worst_time = std::max(worst_time, d.summary.total_time_in_seconds);
    total_time += d.summary.total_time_in_seconds;
    total_iterations += d.summary.iterations;
  }
  std::cout << "oracle (c): " << converged << " of " << tried << " random starts converged; "
            << "iterations mean " << total_iterations / tried << ", worst " << worst_iterations
            << "; worst |dt|/t " << worst_dt << ", worst |K2| " << worst_k << "; mean run "
            << 1e3 * total_time / tried << " ms, slowest " << 1e3 * worst_time << " ms\n";
  EXPECT_GE(converged, 95);
}

// ---------------------------------------------------------------------------------------------
// Paraxial operands: EFL and Seidel's S_I

// S_I's conic term is checked by the surfaces that have no spherical aberration at any order:
// oracle (a)'s ellipsoid and (b)'s hyperboloid give S_I = 0; the sphere term alone is the sum
// h⁴c³(n−1)/n² ≈ 1e-3 mm for (a), so the cancellation leaves ~u·1e-3; the bound 1e-17 mm is 100 u
// of that term and 14 orders below the sphere's S_I. EFL: paraxial()'s, to the last bits (the
// same y–nu operations), here 1e-15 relative.
TEST(ParaxialOperands, SeidelSphericalVanishesForTheCartesianConicsAndEflIsParaxials) {
  const double n = 1.5;
  SequentialLens a;
  a.surfaces = {surface(n / ((n - 1) * 100), -1 / (n * n), 100, Medium::constant(n))};
  SequentialLens b;
  b.surfaces = {surface(0, 0, 5, Medium::constant(n)), surface(-1 / 50.0, -n * n, 100, Medium())};
  for (const SequentialLens* lens : {&a, &b}) {
    const auto s = snell::conic_surfaces(*lens, 0.5875618);
    const double si = snell::seidel_spherical<double>(s, 1.0, 10);
    auto sphere = s;
    for (auto& x : sphere) x.conic = 0;
    const double si_sphere = snell::seidel_spherical<double>(sphere, 1.0, 10);
    std::cout << "S_I = " << si << " mm (the same surfaces as spheres: " << si_sphere << ")\n";
    EXPECT_LE(std::fabs(si), 1e-17);
    EXPECT_GT(si_sphere, 1e-4);  // the sphere is under-corrected: S_I > 0
    EXPECT_LE(relative(1 / snell::paraxial_power<double>(s, 1.0), snell::paraxial(*lens, 0.5875618).efl), 1e-15);
  }
}

// A mirror in air, stop on it, object at infinity (Welford §8.4, indices signed, n′ = −1):
// S_I = −2 c³ h⁴ (1 + K): the paraboloid 0, the sphere 2 h⁴/|R|³ > 0 (under-corrected, like a
// positive lens; the wavefront error is twice the sphere's r⁴/(8|R|³) departure from the
// paraboloid, W040 = S_I/8 = h⁴/(4|R|³)). Checked against the real ray: its transverse error on
// the paraxial image plane, S_I/(2 n′ u′) to third order (u′ = dy/dz), at h = 2 mm on R = −200 (the fifth
// order is (h/R)² ≈ 1e-4 relative of it). EFL: paraxial()'s −R/2.
TEST(ParaxialOperands, SeidelSphericalOfAMirror) {
  const double R = -200, h = 2;
  SequentialLens lens;
  lens.surfaces = {surface(1 / R, 0, R / 2, Medium())};
  lens.surfaces[0].mirror = true;
  auto s = snell::conic_surfaces(lens, 0.5875618);
  const double c = 1 / R;
  const double si_sphere = snell::seidel_spherical<double>(s, 1.0, h);
  EXPECT_NEAR(si_sphere, -2 * c * c * c * h * h * h * h, 1e-15 * std::fabs(si_sphere));
  EXPECT_GT(si_sphere, 0);
  const snell::RealRay r = snell::trace_real_ray(lens, 0.5875618, {0, h, 0}, {0, 0, 1}, R / 2);
  ASSERT_EQ(r.fate, snell::RayFate::arrived);
  // n′u′ = −1 · (−2 h c) with u′ = dy/dz (the trace's convention, in which the transverse
  // aberration is +S_I/(2 n′u′); Welford's u′ = −dy/dz gives his −S_I/(2 n′u′)). Measured: the
  // real ray lands 2.25e-4 relative beyond the third order.
  const double n_u = -1 * (-2 * h * c);
  EXPECT_NEAR(r.point.y, si_sphere / (2 * n_u), 1e-3 * std::fabs(si_sphere / (2 * n_u)));
  s[0].conic = -1;
  EXPECT_LE(std::fabs(snell::seidel_spherical<double>(s, 1.0, h)), 1e-20);
  s[0].conic = -3;
  EXPECT_NEAR(snell::seidel_spherical<double>(s, 1.0, h), -2 * si_sphere, 1e-15 * std::fabs(si_sphere));
  EXPECT_NEAR(1 / snell::paraxial_power<double>(s, 1.0), -R / 2, 1e-13);
  EXPECT_EQ(1 / snell::paraxial_power<double>(s, 1.0), snell::paraxial(lens, 0.5875618).efl);
}

// A thickness hinge after a mirror measures the physical gap: the thickness is −50 (the next
// vertex 50 mm before the mirror), the gap 50 mm, on axis and at a height (with the sags).
TEST(ThicknessHingeResidual, GapAfterAMirrorIsPhysical) {
  SequentialLens lens;
  lens.surfaces = {surface(-1 / 200.0, 0, -50, Medium()), surface(0, 0, 0, Medium())};
  lens.surfaces[0].mirror = true;
  const auto s = snell::conic_surfaces(lens, 0.55);
  double gap = 0;
  ASSERT_TRUE(snell::gap_at_height<double>(s, 0, 0, gap));
  EXPECT_EQ(gap, 50);
  ASSERT_TRUE(snell::gap_at_height<double>(s, 0, 10, gap));
  // The mirror's sag at 10 mm is z = −(200 − √(200² − 100)) ≈ −0.25 mm: the gap there is 50 − 0.25.
  EXPECT_NEAR(gap, 50 - (200 - std::sqrt(200.0 * 200 - 100)), 1e-12);
}

// The BFL is paraxial()'s: the same y–nu operations on the ray (1, 0), so equal to the last bits
// (1e-15 relative leaves room for contraction), on oracle (b)'s lens and on a thick meniscus pair.
TEST(ParaxialOperands, BflIsParaxials) {
  SequentialLens b;
  b.surfaces = {surface(0, 0, 5, Medium::constant(1.5)), surface(-1 / 50.0, -2.25, 100, Medium())};
  SequentialLens pair;
  pair.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)), surface(-1 / 120.0, 0, 3, Medium()),
                   surface(-1 / 60.0, 0, 2, Medium::constant(1.7)), surface(1 / 200.0, 0, 50, Medium())};
  for (const SequentialLens* lens : {&b, &pair}) {
    const double bfl = snell::paraxial_bfl<double>(snell::conic_surfaces(*lens, 0.5875618), 1.0);
    const double want = snell::paraxial(*lens, 0.5875618).bfl;
    std::cout << "BFL " << bfl << " mm, paraxial() " << want << " mm\n";
    EXPECT_LE(relative(bfl, want), 1e-15);
  }
  EXPECT_NEAR(snell::paraxial_bfl<double>(snell::conic_surfaces(b, 0.5875618), 1.0), 100, 1e-12);
  // With a mirror: paraxial()'s signed BFL, −100 for the concave mirror R = −200 (the focus 100 mm
  // before its vertex), and the same from the Cassegrain's secondary (+250).
  SequentialLens mirror;
  mirror.surfaces = {surface(-1 / 200.0, 0, -100, Medium())};
  mirror.surfaces[0].mirror = true;
  EXPECT_NEAR(snell::paraxial_bfl<double>(snell::conic_surfaces(mirror, 0.5875618), 1.0), -100, 1e-12);
  SequentialLens cassegrain;
  cassegrain.surfaces = {surface(-1 / 400.0, -1, -150, Medium()), surface(-1 / 125.0, -2.25, 250, Medium())};
  cassegrain.surfaces[0].mirror = cassegrain.surfaces[1].mirror = true;
  for (const SequentialLens* lens : {&mirror, &cassegrain}) {
    const double bfl = snell::paraxial_bfl<double>(snell::conic_surfaces(*lens, 0.5875618), 1.0);
    EXPECT_LE(relative(bfl, snell::paraxial(*lens, 0.5875618).bfl), 1e-15) << bfl;
  }
  EXPECT_NEAR(snell::paraxial_bfl<double>(snell::conic_surfaces(cassegrain, 0.5875618), 1.0), 250, 1e-9);
}

TEST(ParaxialOperands, GradientCheckerAgreesWithJets) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)),
                   surface(-1 / 120.0, 1.5, 70, Medium())};
  lens.surfaces[1].aspheric = {2e-6};
  const auto surfaces = snell::conic_surfaces(lens, 0.55);
  const std::vector<snell::LensVariableSlot> slots = {{0, LensParameter::curvature},
                                                      {0, LensParameter::conic},
                                                      {1, LensParameter::curvature},
                                                      {0, LensParameter::thickness},
                                                      {1, LensParameter::aspheric, 0}};
  using PCost = ceres::DynamicAutoDiffCostFunction<snell::ParaxialOperandResidual, 4>;
  for (const auto quantity : {snell::LensQuantity::efl, snell::LensQuantity::seidel_spherical,
                              snell::LensQuantity::bfl}) {
    auto* inner = new PCost(new snell::ParaxialOperandResidual(surfaces, 1.0, slots, quantity, 80, 1, 10));
    inner->AddParameterBlock(static_cast<int>(slots.size()));
    inner->SetNumResiduals(1);
    const ScaledCost cost(inner, {0.01, 1, 0.01, 1, 1e-6});
    const double x[] = {100 / 45.0, -0.5, -100 / 120.0, 6, 2};
    const double* parameters[] = {x};
    ceres::NumericDiffOptions numeric;
    numeric.ridders_relative_initial_step_size = 1e-3;
    const ceres::GradientChecker checker(
        &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
    std::cout << "GradientChecker, " << quantity << ": maximum relative error "
              << results.maximum_relative_error << '\n';
  }
}

// (e) A paraboloid mirror. One mirror in air, a collimated axial beam (EPD 20 mm), the image plane
// fixed at z = −f = −100 mm (after the mirror the light travels towards −z, Zemax's convention,
// sequential.hpp): the only surface that images the axial beam without aberration onto that plane
// is the paraboloid K = −1 with its focus there, R = −2f = −200 (concave to the beam, c < 0; EFL
// −R/2 = f). Variables: the mirror's curvature and conic, as in (a) — the image plane fixes the
// focus, so the curvature needs no EFL operand. Converged (the issue's): |K + 1| ≤ 1e-8 and RMS
// spot ≤ 1e-9 f within 50 iterations, and |ΔR|/R ≤ 1e-10 as for (a) and (b). Achievable: the
// marginal ray's landing point moves by ~h⁴|c|³/4 · f/h ≈ 3e-3 mm per unit K (twice a refracting
// surface's, as a mirror doubles the sag's effect), against the ~1e-14 mm rounding of the image
// point: K to ~1e-11, R to ~1e-15.
struct ParaboloidOracle {
  double f = 100, epd = 20;
  double radius() const { return -2 * f; }
  snell::LensDesignProblem problem(double c, double k) const {
    snell::LensDesignProblem p;
    SequentialSurface m = surface(c, k, -f, Medium());
    m.mirror = true;
    p.lens.surfaces = {m};
    p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    p.merit.epd = epd, p.merit.z_image = -f;
    return p;
  }
  bool converged(const snell::LensDesign& d) const {
    const SequentialSurface& s = d.lens.surfaces[0];
    return d.summary.IsSolutionUsable() && d.summary.iterations <= kMaxIterations &&
           std::fabs(s.conic + 1) <= kConicTolerance &&
           relative(1 / s.curvature, radius()) <= kRadiusRelativeTolerance &&
           d.summary.final_rms <= kRmsSpotPerFocal * f;
  }
};

TEST(OptimizeLens, OracleParaboloidMirror) {
  const ParaboloidOracle o;
  // Spheres of R = −300, −150 and −1000 (want −200), a flat mirror, and a convex hyperboloid.
  for (const auto& [c, k] : {std::pair{-1 / 300.0, 0.0}, std::pair{-1 / 150.0, 0.0},
                             std::pair{-1 / 1000.0, 0.0}, std::pair{0.0, 0.0},
                             std::pair{1 / 200.0, -3.0}}) {
    const snell::LensDesign d = snell::optimize_lens(o.problem(c, k));
    const SequentialSurface& s = d.lens.surfaces[0];
    std::cout << "oracle (e), start c = " << c << ", K = " << k << ": K = " << s.conic
              << " (want -1), R = " << 1 / s.curvature << " (want " << o.radius()
              << "), |dK| = " << std::fabs(s.conic + 1)
              << ", |dR|/R = " << relative(1 / s.curvature, o.radius()) << "\n  " << d.summary << '\n';
    expect_converged(d, o.f);
    EXPECT_LE(std::fabs(s.conic + 1), kConicTolerance);
    EXPECT_LE(relative(1 / s.curvature, o.radius()), kRadiusRelativeTolerance);
    EXPECT_TRUE(s.mirror);
    // The answer images the beam perfectly, as core's own spot() sees it.
    const snell::Beam beam(d.lens, 0.5875618, snell::Field::angle(0), o.epd);
    const snell::SpotFigures spot = snell::spot(d.lens, beam, snell::square_grid(21), -o.f);
    EXPECT_LE(spot.rms_centroid, kRmsSpotPerFocal * o.f) << spot;
  }
}

// 100 random starts, fixed seed: |R| log-uniform in [15, 2000] mm (the beam's semi-diameter is 10),
// either sign (concave or convex); half of them spheres (K = 0), half generic conics, K uniform in
// [−3, 1]; redrawn while the start's rays cannot be traced (as for (a) to (d)).
TEST(OptimizeLens, OracleParaboloidMirrorFromRandomStarts) {
  const ParaboloidOracle o;
  std::mt19937_64 rng(65);
  std::uniform_real_distribution<double> log_r(std::log(15.0), std::log(2000.0)), conic(-3, 1);
  std::bernoulli_distribution sign(0.5), sphere(0.5);
  int converged = 0, tried = 0, worst_iterations = 0, redrawn = 0;
  double worst_time = 0, total_time = 0, total_iterations = 0, worst_dk = 0, worst_dr = 0;
  while (tried < 100) {
    const double c = (sign(rng) ? 1 : -1) * std::exp(-log_r(rng));
    const double k = sphere(rng) ? 0.0 : conic(rng);
    const snell::LensDesign d = snell::optimize_lens(o.problem(c, k));
    if (d.summary.termination == snell::LensDesignTermination::failure && d.summary.initial_cost == 0) {
      ++redrawn;
      continue;
    }
    ++tried;
    const SequentialSurface& s = d.lens.surfaces[0];
    EXPECT_TRUE(std::isfinite(s.conic) && std::isfinite(s.curvature));
    const bool ok = o.converged(d);
    converged += ok;
    if (ok) {
      worst_iterations = std::max(worst_iterations, d.summary.iterations);
      worst_dk = std::max(worst_dk, std::fabs(s.conic + 1));
      worst_dr = std::max(worst_dr, relative(1 / s.curvature, o.radius()));
    } else {
      std::cout << "oracle (e) start c = " << c << ", K = " << k << ": K -> " << s.conic
                << ", R -> " << 1 / s.curvature << "\n  " << d.summary << '\n';
    }
    worst_time = std::max(worst_time, d.summary.total_time_in_seconds);
    total_time += d.summary.total_time_in_seconds;
    total_iterations += d.summary.iterations;
  }
  std::cout << "oracle (e): " << converged << " of " << tried << " random starts converged ("
            << redrawn << " redrawn); iterations mean " << total_iterations / tried
            << ", worst converged " << worst_iterations << "; worst |K + 1| " << worst_dk
            << ", worst |dR|/R " << worst_dr << "; mean run " << 1e3 * total_time / tried
            << " ms, slowest " << 1e3 * worst_time << " ms\n";
  EXPECT_GE(converged, 95);
}

// A thickness variable after a mirror (negative): the classical Cassegrain — paraboloid primary
// R1 = −400, hyperboloid secondary R2 = −125, K2 = −((m + 1)/(m − 1))² = −2.25 for m = 5 — images
// the axial beam perfectly only with the secondary at z = −150 (then the image lies 250 mm behind
// it, at z = +100, where the merit's plane is fixed). From the secondary 10 mm off (t1 = −140 or
// −165) with K2 free too, the optimiser must bring both back: t1 to 1e-10 relative, K2 to 1e-8, RMS
// ≤ 1e-9 f (f = 1000).
TEST(OptimizeLens, CassegrainSecondarySpacingAndConicFromOffsets) {
  for (const auto& [t1, k2] : {std::pair{-140.0, -2.0}, std::pair{-165.0, -2.6}}) {
    snell::LensDesignProblem p;
    SequentialSurface primary = surface(-1 / 400.0, -1, t1, Medium());
    SequentialSurface secondary = surface(-1 / 125.0, k2, 250, Medium());
    primary.mirror = secondary.mirror = true;
    p.lens.surfaces = {primary, secondary};
    p.variables = {{1, LensParameter::thickness}, {2, LensParameter::conic}};
    p.merit.epd = 100, p.merit.z_image = 100;
    const snell::LensDesign d = snell::optimize_lens(p);
    std::cout << "Cassegrain, start t1 = " << t1 << ", K2 = " << k2 << ": t1 = "
              << d.lens.surfaces[0].thickness << ", K2 = " << d.lens.surfaces[1].conic << "\n  "
              << d.summary << '\n';
    expect_converged(d, 1000);
    EXPECT_LE(relative(d.lens.surfaces[0].thickness, -150), kRadiusRelativeTolerance);
    EXPECT_LE(std::fabs(d.lens.surfaces[1].conic + 2.25), kConicTolerance);
  }
}

// (d) The best-form thin singlet under Seidel's spherical aberration: a thin lens in air, object
// at infinity, stop at the lens, has S_I = (h⁴φ³/4)[(n/(n−1))² + (n+2)/(n(n−1)²)(q − q*)² − n/(n+2)]
// (Welford §7.5; conjugate factor −1), least at the shape factor q = (c1 + c2)/(c1 − c2) =
// q* = 2(n² − 1)/(n + 2); n = 1.5: q* = 5/7, R1 = 7f/12 = 58.33, R2 = −3.5 f = −350 for f = 100.
// S_I > 0 for every shape (a singlet cannot be corrected), so minimising S_I² is minimising S_I.
// The merit is paraxial only (merit.weight = 0): the S_I operand (target 0) and the EFL operand,
// target f, weight 100/mm. The EFL is then off by S_I ∂S_I/∂φ /(w² f²) ≈ 0.021 × 6.4 / 1e8 ≈ 1.4e-9
// mm (1.4e-11 relative), and the thin lens's q* does not depend on φ, so q is not moved by it.
// How well q can be found: the merit has a non-zero minimum, S_I = S0 + ½ S″ Δq², so the cost
// S_I² changes by 2 S″/(2 S0) Δq² relative, and Levenberg–Marquardt, accepting steps by the cost
// falling, cannot tell Δq apart once that is below the cost's rounding (a few u, ~1e-15): with
// S0/S″ = [(n/(n−1))² − n/(n+2)] / [2 (n+2)/(n(n−1)²)] = 0.46 (in q), Δq ≳ √(1e-15 · 0.46) ≈ 2e-8,
// 3e-8 relative to q*. So the 1e-8 is below what this merit resolves (73 of 100 random
// starts land within it); the test's bound is kBestFormTolerance = 1e-7, 3× that floor. (Ceres'
// function_tolerance is set to 0 here: the default 1e-14 stops at Δq ~ 1e-7 already.)
// Thickness 0 makes the lens thin exactly; at t = 1e-6 f the optimum is measured 4.3e-7 relative
// off q* (first order in t/f, as the thick lens's S_I is: ~0.43 t/f), so t ≲ 2e-8 f would keep
// that shift under 1e-8; the t = 1e-6 f run is checked at 1e-6 (the measured shift plus the
// floor), the t = 0 runs at kBestFormTolerance.
constexpr double kBestFormTolerance = 1e-7;
struct BestFormOracle {
  double n = 1.5, f = 100, h = 10;
  double q() const { return 2 * (n * n - 1) / (n + 2); }
  snell::LensDesignOptions options() const {
    snell::LensDesignOptions opt;
    opt.function_tolerance = 0;
    return opt;
  }
  snell::LensDesignProblem problem(double c1, double c2, double t) const {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(c1, 0, t, Medium::constant(n)), surface(c2, 0, f, Medium())};
    p.variables = {{1, LensParameter::curvature}, {2, LensParameter::curvature}};
    p.merit.epd = 2 * h, p.merit.weight = 0;
    p.operands = {{snell::LensQuantity::efl, f, 100}, {snell::LensQuantity::seidel_spherical}};
    return p;
  }
};
double shape_factor(const SequentialLens& lens) {
  const double c1 = lens.surfaces[0].curvature, c2 = lens.surfaces[1].curvature;
  return (c1 + c2) / (c1 - c2);
}

TEST(OptimizeLens, OracleBestFormSingletSeidel) {
  const BestFormOracle o;
  for (const double t : {0.0, 1e-6 * o.f}) {
    for (const auto& [c1, c2] : {std::pair{1 / 200.0, 0.0}, std::pair{0.0, -1 / 200.0},
                                 std::pair{1 / 50.0, 1 / 100.0}}) {
      const snell::LensDesign d = snell::optimize_lens(o.problem(c1, c2, t), o.options());
      const double q = shape_factor(d.lens), efl = snell::paraxial(d.lens, 0.5875618).efl;
      std::cout << "oracle (d), t = " << t << ", start c1 = " << c1 << ", c2 = " << c2
                << ": q = " << q << " (want " << o.q() << "), |dq|/q = " << relative(q, o.q())
                << ", R1 = " << 1 / d.lens.surfaces[0].curvature << ", R2 = "
                << 1 / d.lens.surfaces[1].curvature << ", |dEFL|/f = " << relative(efl, o.f)
                << "\n  " << d.summary << '\n';
      EXPECT_TRUE(d.summary.IsSolutionUsable()) << d.summary;
      EXPECT_LE(d.summary.iterations, kMaxIterations);
      EXPECT_LE(relative(q, o.q()), t == 0 ? kBestFormTolerance : 1e-6);
      EXPECT_LE(relative(efl, o.f), 1e-10);
    }
  }
}

// 100 random starts: c1, c2 each flat (1 in 5) or a sphere of |R| log-uniform in [0.3 f, 20 f],
// either sign (any power, including negative and afocal-near), thickness 0.
TEST(OptimizeLens, OracleBestFormSingletFromRandomStarts) {
  const BestFormOracle o;
  std::mt19937_64 rng(64);
  std::uniform_real_distribution<double> log_r(std::log(0.3 * o.f), std::log(20 * o.f));
  std::bernoulli_distribution sign(0.5), flat(0.2);
  const auto draw = [&] { return flat(rng) ? 0.0 : (sign(rng) ? 1 : -1) * std::exp(-log_r(rng)); };
  int converged = 0, tried = 0, worst_iterations = 0, within_1e8 = 0;
  double total_time = 0, worst_time = 0, total_iterations = 0, worst_dq = 0;
  while (tried < 100) {
    const double c1 = draw(), c2 = draw();
    if (c1 == c2) continue;  // afocal: the shape factor is undefined
    const snell::LensDesign d = snell::optimize_lens(o.problem(c1, c2, 0), o.options());
    ++tried;
    const double dq = relative(shape_factor(d.lens), o.q());
    const bool ok = d.summary.IsSolutionUsable() && d.summary.iterations <= kMaxIterations &&
                    dq <= kBestFormTolerance &&
                    relative(snell::paraxial(d.lens, 0.5875618).efl, o.f) <= 1e-10;
    converged += ok;
    within_1e8 += ok && dq <= 1e-8;
    if (ok) {
      worst_iterations = std::max(worst_iterations, d.summary.iterations);
      worst_dq = std::max(worst_dq, dq);
    } else {
      std::cout << "oracle (d) start c1 = " << c1 << ", c2 = " << c2 << ": q -> "
                << shape_factor(d.lens) << "\n  " << d.summary << '\n';
    }
    total_time += d.summary.total_time_in_seconds;
    worst_time = std::max(worst_time, d.summary.total_time_in_seconds);
    total_iterations += d.summary.iterations;
  }
  std::cout << "oracle (d): " << converged << " of " << tried << " random starts converged; "
            << "iterations mean " << total_iterations / tried << ", worst " << worst_iterations
            << "; worst |dq|/q " << worst_dq << " (" << within_1e8 << " within 1e-8); mean run " << 1e3 * total_time / tried
            << " ms, slowest " << 1e3 * worst_time << " ms\n";
  EXPECT_GE(converged, 95);
}

// ---------------------------------------------------------------------------------------------
// Thickness hinges

// The thickness variable of ThicknessAndAsphericVariablesRecoverKnownAnswers (plano-convex, R and
// K at oracle (b)'s answer, image plane at 4 + f_b, so the unconstrained optimum is t = 4) with a
// hinge. Inactive (centre ≥ 2, ≤ 10; edge ≥ 2): t → 4 exactly as without it (1e-10 relative).
// Active: centre ≥ 6, or edge ≥ 5 at h = 10 (edge = t + sag2(10), sag2(10) = −0.98780 mm, so
// t ≥ 5.98780), or centre ≤ 3, weight 1e4/mm. The spot pulls t back towards 4 with a gradient
// g = ∂cost/∂t ≈ (NA ≈ 0.1)² × (Δt ≈ 2) ≈ 0.02 /mm at the limit, which the hinge balances with a
// violation g/w² ≈ 2e-10 mm; the bound 1e-8 mm leaves a factor 50.
// Started on the violating side (t = 5 for the minima, 9 for the maximum) the hinge is active, its
// Jacobian is in the Gauss–Newton model, and the solve converges in a few steps. Started on the
// feasible side (t = 9 for the minimum 6) it does not: the inactive hinge has a zero Jacobian, so
// the model, blind to it, keeps proposing t = 4, each step is cut back by the trust region, and the
// iterate crawls down onto the limit from above, ending near it without converging (measured:
// NO_CONVERGENCE after 50 iterations, 1.4e-7 mm above; checked: within [−1e-8, 1e-6] mm of the
// limit, feasible). A limitation of one-sided hinges under Levenberg–Marquardt (docs/DESIGN.md).
// A BFL target with an EFL target: a thick singlet (n = 1.5, t = 8) whose two curvatures are the
// variables, merit.weight = 0 (paraxial only). EFL = 100 and BFL = 94 fix both powers: for a
// thick lens in air BFL = f (1 − t φ1 / n), so φ1 = (1 − BFL/f) n / t = 1/88.9, and φ2 follows
// from φ = φ1 + φ2 − t φ1 φ2 / n. Two equations, two unknowns: a zero-residual problem, so both
// targets are met to the rounding floor (~u·f); the test bounds them at 1e-9 mm, and checks the
// closed-form c1.
TEST(OptimizeLens, BflTargetIsReached) {
  const double n = 1.5, t = 8, f = 100, bfl = 94;
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 150.0, 0, t, Medium::constant(n)), surface(-1 / 150.0, 0, 90, Medium())};
  p.variables = {{1, LensParameter::curvature}, {2, LensParameter::curvature}};
  p.merit.epd = 20, p.merit.z_image = t + 90, p.merit.weight = 0;
  p.operands = {{snell::LensQuantity::efl, f, 1}, {snell::LensQuantity::bfl, bfl, 1}};
  const snell::LensDesign d = snell::optimize_lens(p);
  const snell::ParaxialFigures fig = snell::paraxial(d.lens, p.merit.wavelength_um);
  const double want_c1 = (1 - bfl / f) * n / t / (n - 1);
  std::cout << "BFL target: EFL " << fig.efl << " BFL " << fig.bfl << " c1 " << d.lens.surfaces[0].curvature
            << " (want " << want_c1 << ")\n  " << d.summary << '\n';
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  EXPECT_NEAR(fig.bfl, bfl, 1e-9);
  EXPECT_NEAR(fig.efl, f, 1e-9);
  EXPECT_LE(relative(d.lens.surfaces[0].curvature, want_c1), 1e-10);
  // The start is far from it: BFL 150-ish, so the target moved it.
  EXPECT_GT(std::fabs(snell::paraxial(p.lens, p.merit.wavelength_um).bfl - bfl), 10);
}

TEST(OptimizeLens, ThicknessHingesHoldTheirLimits) {
  const double n = 1.5, fb = 100;
  const auto run = [&](double start, std::vector<snell::LensOperand> hinges) {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(0, 0, start, Medium::constant(n)),
                       surface(-1 / 50.0, -n * n, fb, Medium())};
    p.variables = {{1, LensParameter::thickness, 0.5, 50}};
    p.merit.epd = 20, p.merit.z_image = 4 + fb;
    p.operands = std::move(hinges);
    return snell::optimize_lens(p);
  };
  using Q = snell::LensQuantity;
  {
    const snell::LensDesign d = run(9, {{Q::centre_thickness_min, 2, 1e4, 1},
                                        {Q::centre_thickness_max, 10, 1e4, 1},
                                        {Q::edge_thickness_min, 2, 1e4, 1, 10}});
    std::cout << "hinges inactive: t = " << d.lens.surfaces[0].thickness << "\n  " << d.summary << '\n';
    expect_converged(d, fb);
    EXPECT_LE(relative(d.lens.surfaces[0].thickness, 4), 1e-10);
  }
  const SequentialSurface back = surface(-1 / 50.0, -n * n, fb, Medium());
  const double edge_want = 5 - snell::sag(back, 10);
  const struct {
    const char* name;
    double start;
    snell::LensOperand hinge;
    double want;
  } cases[] = {{"centre >= 6", 5, {Q::centre_thickness_min, 6, 1e4, 1}, 6},
               {"edge >= 5 at h = 10", 5, {Q::edge_thickness_min, 5, 1e4, 1, 10}, edge_want},
               {"centre <= 3", 9, {Q::centre_thickness_max, 3, 1e4, 1}, 3}};
  for (const auto& c : cases) {
    const snell::LensDesign d = run(c.start, {c.hinge});
    const double t = d.lens.surfaces[0].thickness;
    std::cout << c.name << ", from t = " << c.start << ": t = " << t << " (want " << c.want
              << ", t - want = " << t - c.want << ")\n  " << d.summary << '\n';
    EXPECT_TRUE(d.summary.IsSolutionUsable()) << d.summary;
    EXPECT_LE(d.summary.iterations, kMaxIterations);
    EXPECT_NEAR(t, c.want, 1e-8);
  }
  {
    const snell::LensDesign d = run(9, {{Q::centre_thickness_min, 6, 1e4, 1}});
    const double t = d.lens.surfaces[0].thickness;
    std::cout << "centre >= 6, from the feasible side t = 9: t - 6 = " << t - 6 << "\n  "
              << d.summary << '\n';
    EXPECT_GE(t - 6, -1e-8);
    EXPECT_LE(t - 6, 1e-6);
  }
}

TEST(ThicknessHingeResidual, GradientCheckerAgreesWithJets) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)),
                   surface(-1 / 120.0, 1.5, 70, Medium())};
  lens.surfaces[1].aspheric = {2e-6};
  const std::vector<snell::LensVariableSlot> slots = {{0, LensParameter::curvature},
                                                      {0, LensParameter::conic},
                                                      {1, LensParameter::curvature},
                                                      {0, LensParameter::thickness},
                                                      {1, LensParameter::aspheric, 0}};
  using HCost = ceres::DynamicAutoDiffCostFunction<snell::ThicknessHingeResidual, 4>;
  // Edge thickness at h = 10 is 6 − 2.3 − 0.4 ≈ 3.3: a minimum of 5 is violated (active).
  auto* inner = new HCost(new snell::ThicknessHingeResidual(snell::conic_surfaces(lens, 0.55), slots,
                                                            0, 10, true, 5, 1));
  inner->AddParameterBlock(static_cast<int>(slots.size()));
  inner->SetNumResiduals(1);
  const ScaledCost cost(inner, {0.01, 1, 0.01, 1, 1e-6});
  const double x[] = {100 / 45.0, -0.5, -100 / 120.0, 6, 2};
  const double* parameters[] = {x};
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
  EXPECT_GT(results.residuals[0], 0);  // active
  std::cout << "GradientChecker, edge-thickness hinge: maximum relative error "
            << results.maximum_relative_error << '\n';
}

// ---------------------------------------------------------------------------------------------
// validation

TEST(LensDesignOptions, IsValidNamesTheField) {
  snell::LensDesignOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.max_num_iterations = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_num_iterations"), std::string::npos);
  o = {};
  o.function_tolerance = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("function_tolerance"), std::string::npos);
}

TEST(OptimizeLens, BadProblemsThrow) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 100, Medium::constant(1.5))};
  p.merit.epd = 20, p.merit.z_image = 100;
  p.variables = {{2, LensParameter::curvature}};
  EXPECT_THROW(snell::optimize_lens(p), snell::InvalidInput);
  p.variables = {{1, LensParameter::conic}, {1, LensParameter::conic}};
  EXPECT_THROW(snell::optimize_lens(p), snell::InvalidInput);
  p.variables = {{1, LensParameter::conic, 0.5, 1}};  // start 0 outside [0.5, 1]
  EXPECT_THROW(snell::optimize_lens(p), snell::InvalidInput);
  p.variables = {{1, LensParameter::conic}};
  p.merit.epd = 0;
  EXPECT_THROW(snell::optimize_lens(p), snell::InvalidInput);
  p.merit.epd = 20;
  p.lens.surfaces[0].aspheric.assign(8, 0.0);  // more than A4 … A16
  EXPECT_THROW(snell::optimize_lens(p), snell::InvalidInput);
  p.lens.surfaces[0].aspheric.clear();
  snell::LensDesignOptions o;
  o.max_num_iterations = -1;
  EXPECT_THROW(snell::optimize_lens(p, o), snell::InvalidInput);
}

// Each bad variable throws InvalidInput whose message names the variable and what is wrong.
TEST(OptimizeLens, BadVariablesThrowNamingWhatAndWhere) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(0, 0, 5, Medium::constant(1.5)), surface(-1 / 50.0, 0, 100, Medium())};
  p.merit.epd = 20, p.merit.z_image = 105;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  const auto message = [&](std::vector<snell::LensVariable> v) -> std::string {
    p.variables = std::move(v);
    try {
      snell::optimize_lens(p);
    } catch (const snell::InvalidInput& e) {
      return e.what();
    }
    return "(no exception)";
  };
  const auto expect = [](const std::string& m, const std::string& a, const std::string& b) {
    EXPECT_NE(m.find(a), std::string::npos) << m;
    EXPECT_NE(m.find(b), std::string::npos) << m;
  };
  expect(message({{0, LensParameter::curvature}}), "variables[0].surface = 0", "1..2");
  expect(message({{3, LensParameter::thickness}}), "variables[0].surface = 3", "1..2");
  expect(message({{.surface = 2, .parameter = LensParameter::aspheric, .order = 18}}),
         "variables[0].order = 18", "surface 2");
  expect(message({{.surface = 2, .parameter = LensParameter::aspheric, .order = 5}}),
         "variables[0].order = 5", "surface 2");
  expect(message({{.surface = 1, .parameter = LensParameter::aspheric}}), "variables[0].order = 0",
         "surface 1");
  expect(message({{1, LensParameter::curvature}, {2, LensParameter::thickness}}),
         "variables[1]", "the thickness of the last surface (2)");
  expect(message({{1, LensParameter::thickness, 6, 3}}), "variables[0]", "[6, 3] are not an interval");
  expect(message({{1, LensParameter::thickness, nan, inf}}), "variables[0]", "not an interval");
  expect(message({{1, LensParameter::thickness, 6, 10}}), "the start 5", "outside its bounds");
  expect(message({{.surface = 2, .parameter = LensParameter::aspheric, .order = 6},
                  {.surface = 2, .parameter = LensParameter::aspheric, .order = 6}}),
         "variables[1]", "repeats variables[0]");
  // A4 and A6 of one surface are two variables, not a repeat.
  EXPECT_EQ(message({{.surface = 2, .parameter = LensParameter::aspheric, .order = 4},
                     {.surface = 2, .parameter = LensParameter::aspheric, .order = 6}}),
            "(no exception)");
}

TEST(OptimizeLens, BadOperandsThrowNamingThem) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 5, Medium::constant(1.5)), surface(-1 / 50.0, 0, 100, Medium())};
  p.merit.epd = 20, p.merit.z_image = 105;
  p.variables = {{1, LensParameter::curvature}};
  const auto message = [&]() -> std::string {
    try {
      snell::optimize_lens(p);
    } catch (const snell::InvalidInput& e) {
      return e.what();
    }
    return "(no exception)";
  };
  p.operands = {{snell::LensQuantity::efl, 0}};
  EXPECT_NE(message().find("operands[0]: an EFL target of 0"), std::string::npos) << message();
  p.operands = {{snell::LensQuantity::efl, 100}, {snell::LensQuantity::seidel_spherical, 0, std::nan("")}};
  EXPECT_NE(message().find("operands[1].weight = nan"), std::string::npos) << message();
  p.operands = {{snell::LensQuantity::seidel_spherical, std::numeric_limits<double>::infinity()}};
  EXPECT_NE(message().find("operands[0].target = inf"), std::string::npos) << message();
  p.operands = {{snell::LensQuantity::centre_thickness_min, 1, 1, 2}};
  EXPECT_NE(message().find("operands[0].surface = 2 has no gap"), std::string::npos) << message();
  p.operands = {{snell::LensQuantity::edge_thickness_min, 1, 1, 1, 0}};
  EXPECT_NE(message().find("operands[0].height = 0 on surface 1"), std::string::npos) << message();
  p.operands = {{snell::LensQuantity::wavefront_rms, 0.01}};
  EXPECT_NE(message().find("operands[0].target = 0.01: the wavefront operand"), std::string::npos) << message();
  p.operands.clear();
  p.merit.weight = 0;
  EXPECT_NE(message().find("nothing to minimise"), std::string::npos) << message();
  p.merit.weight = -1;
  EXPECT_NE(message().find("merit.weight = -1"), std::string::npos) << message();
}

// A thickness variable alone: the plano-convex lens of oracle (b) with its answer's R and K frozen
// focuses at f_b behind the curved vertex, so with the image plane fixed at z = 4 + f_b the only
// zero of the merit is the thickness 4. From 9 mm it must come back to 4 (to 1e-10 relative: the
// spot is first order in the defocus, ~(NA = 0.1) × Δt, against a rounding floor of ~1e-14 mm).
// And aspheric variables: oracle (a)'s answer with A4 and A6 started at non-zero values must
// return them to 0, the ellipsoid being already perfect. A sag error A h⁴ tilts the refracted
// marginal ray by ≈ (n−1)/n · 4 A h³ and moves its landing point by f times that, ≈ 1.3e5·A4 mm
// at h = 10 (≈ 2e7·A6 for A h⁶), against the rounding floor ~1e-14 mm: A4 is determined to
// ~1e-19 and A6 to ~1e-21; the bounds 1e-17 and 1e-19 leave a factor 100.
TEST(OptimizeLens, ThicknessAndAsphericVariablesRecoverKnownAnswers) {
  const double n = 1.5, fb = 100;
  {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(0, 0, 9, Medium::constant(n)), surface(-1 / 50.0, -n * n, fb, Medium())};
    p.variables = {{1, LensParameter::thickness, 0.5, 50}};
    p.merit.epd = 20, p.merit.z_image = 4 + fb;
    const snell::LensDesign d = snell::optimize_lens(p);
    std::cout << "thickness variable: t = " << d.lens.surfaces[0].thickness << " (want 4)\n  "
              << d.summary << '\n';
    expect_converged(d, fb);
    EXPECT_LE(relative(d.lens.surfaces[0].thickness, 4), 1e-10);
  }
  {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(n / ((n - 1) * fb), -1 / (n * n), fb, Medium::constant(n))};
    p.lens.surfaces[0].aspheric = {3e-6};  // A6 is padded in by the variable
    p.variables = {{.surface = 1, .parameter = LensParameter::aspheric, .order = 4},
                   {.surface = 1, .parameter = LensParameter::aspheric, .order = 6}};
    p.merit.epd = 20, p.merit.z_image = fb;
    p.lens.surfaces[0].aspheric.push_back(-2e-8);
    const snell::LensDesign d = snell::optimize_lens(p);
    const auto& a = d.lens.surfaces[0].aspheric;
    ASSERT_EQ(a.size(), 2u);
    std::cout << "aspheric variables: A4 = " << a[0] << ", A6 = " << a[1] << " (want 0)\n  "
              << d.summary << '\n';
    expect_converged(d, fb);
    EXPECT_LE(std::fabs(a[0]), 1e-17);
    EXPECT_LE(std::fabs(a[1]), 1e-19);
  }
}

// ---------------------------------------------------------------------------------------------
// The merit over several fields and wavelengths (merit_ray_residuals)

// Evaluates every residual at x (values, and the Jacobian when `jacobian` is given), in order.
bool evaluate_merit(const std::vector<snell::TransverseRayResidual>& rays, std::vector<double> x,
                    std::vector<double>& r, std::vector<double>* jacobian = nullptr) {
  r.clear();
  if (jacobian) jacobian->clear();
  for (const snell::TransverseRayResidual& ray : rays) {
    Cost cost(new snell::TransverseRayResidual(ray));
    cost.AddParameterBlock(static_cast<int>(x.size()));
    cost.SetNumResiduals(2);
    const double* parameters[] = {x.data()};
    double out[2];
    std::vector<double> jac(2 * x.size());
    double* jacobians[] = {jac.data()};
    if (!cost.Evaluate(parameters, out, jacobian ? jacobians : nullptr)) return false;
    r.insert(r.end(), out, out + 2);
    if (jacobian) jacobian->insert(jacobian->end(), jac.begin(), jac.end());
  }
  return true;
}

// One field and one wavelength, stop at surface 1, object at infinity: the merit launched through
// core's Beam must be the merit before Beam (origins (Px, Py)·EPD/2 on z = 0, the collimated
// direction (0, sin a, cos a), the chief ray through (0, 0, 0)), bit for bit: Beam's origin is the
// entrance-pupil point (z_entrance = 0 exactly for a stop at surface 1) plus (−0/cos a)·d = −0,
// so x + (−0) = x, and Px·EPD/2 = Px·(EPD/2) exactly (a division by 2). Values and Jacobians
// compared with ==.
TEST(MeritRayResiduals, OneFieldOneWavelengthIsTheMeritBeforeBeamBitForBit) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 45.0, -0.5, 6, snell::material("N-BK7")),
                     surface(-1 / 120.0, 1.5, 70, Medium())};
  p.lens.surfaces[1].aspheric = {2e-6, -1e-9};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic},
                 {2, LensParameter::curvature}, {.surface = 2, .parameter = LensParameter::aspheric, .order = 4},
                 {1, LensParameter::thickness}};
  p.merit.epd = 20, p.merit.z_image = 76, p.merit.fields = {{snell::Field::angle(3.5), 1}};
  const std::vector<snell::TransverseRayResidual> now = snell::merit_ray_residuals(p);
  const std::vector<snell::LensVariableSlot> slots = {{0, LensParameter::curvature},
                                                      {0, LensParameter::conic},
                                                      {1, LensParameter::curvature},
                                                      {1, LensParameter::aspheric, 0},
                                                      {0, LensParameter::thickness}};
  const double a = 3.5 * std::numbers::pi / 180, h = p.merit.epd / 2;
  const Vec3d d{0, std::sin(a), std::cos(a)};
  std::vector<snell::TransverseRayResidual> before;
  const auto surfaces = snell::conic_surfaces(p.lens, p.merit.wavelength_um);
  for (const snell::PupilPoint& pp : snell::gaussian_quadrature(p.merit.rings, p.merit.arms))
    before.emplace_back(surfaces, 1.0, slots, snell::TransverseRayResidual::Ray{{pp.x * h, pp.y * h, 0}, d},
                        snell::TransverseRayResidual::Ray{{0, 0, 0}, d}, p.merit.z_image, pp.weight);
  ASSERT_EQ(now.size(), before.size());
  for (const std::vector<double>& x :
       {std::vector<double>{1 / 45.0, -0.5, -1 / 120.0, 2e-6, 6},
        std::vector<double>{1 / 50.0, -0.3, -1 / 100.0, 3e-6, 5.5}}) {
    std::vector<double> r_now, r_before, j_now, j_before;
    ASSERT_TRUE(evaluate_merit(now, x, r_now, &j_now));
    ASSERT_TRUE(evaluate_merit(before, x, r_before, &j_before));
    ASSERT_EQ(r_now.size(), r_before.size());
    for (std::size_t i = 0; i < r_now.size(); ++i) EXPECT_EQ(r_now[i], r_before[i]) << i;
    for (std::size_t i = 0; i < j_now.size(); ++i) EXPECT_EQ(j_now[i], j_before[i]) << i;
  }
}

// Two wavelengths (F and C, weights 0.6 and 0.4) about the chief ray at the primary d line, an
// off-axis field, the stop at surface 2 (so the entrance pupil is not surface 1's plane): the
// merit's cost ½ Σ|r|² must be ½ Σ w_λ × (mean square spot about the d chief ray), that mean
// computed independently by core's spot() (trace_real_rays, the polychromatic spot about the
// primary beam's chief ray; the d beam is given weight 0 so that it is the reference without
// contributing). The traces are bit-identical (trace_conic_ray<double> is trace_real_ray's
// arithmetic); the sums differ in order only, so 1e-13 relative (a few hundred u over 48 terms
// with margin).
TEST(MeritRayResiduals, TwoWavelengthCostIsTheWeightedPolychromaticSpotAboutThePrimaryChief) {
  const double d_line = 0.5875618, f_line = 0.4861327, c_line = 0.6562725;
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 5, snell::material("N-BK7")),
                     surface(-1 / 300.0, 0, 2, Medium()),
                     surface(0, 0, 95, Medium())};
  p.variables = {{1, LensParameter::curvature}, {2, LensParameter::curvature}};
  p.merit.epd = 20, p.merit.z_image = 102, p.merit.stop_surface = 3;
  p.merit.fields = {{snell::Field::angle(2)}};
  p.merit.wavelengths = {{f_line, 0.6}, {c_line, 0.4}};
  const std::vector<snell::TransverseRayResidual> rays = snell::merit_ray_residuals(p);
  ASSERT_EQ(rays.size(), 48u);
  std::vector<double> r;
  ASSERT_TRUE(evaluate_merit(rays, {1 / 60.0, -1 / 300.0}, r));
  double cost = 0;
  for (const double v : r) cost += 0.5 * v * v;

  const std::vector<snell::Beam> beams = {
      snell::Beam(p.lens, d_line, snell::Field::angle(2), 20, {.stop_surface = 3, .weight = 0}),
      snell::Beam(p.lens, f_line, snell::Field::angle(2), 20, {.stop_surface = 3, .weight = 0.6}),
      snell::Beam(p.lens, c_line, snell::Field::angle(2), 20, {.stop_surface = 3, .weight = 0.4})};
  const snell::SpotFigures spot =
      snell::spot(p.lens, beams, snell::gaussian_quadrature(4, 6), p.merit.z_image);
  ASSERT_EQ(spot.rays, 3 * 24);
  const double want = 0.5 * (0.6 + 0.4) * spot.rms_chief * spot.rms_chief;
  std::cout << "two-wavelength merit: cost " << cost << ", from spot() " << want << ", relative "
            << relative(cost, want) << " (RMS about the d chief ray " << spot.rms_chief << " mm)\n";
  EXPECT_LE(relative(cost, want), 1e-13);
  // The same through optimize_lens's own accounting: its initial cost and RMS spot.
  snell::LensDesignOptions one;
  one.max_num_iterations = 1;
  const snell::LensDesign d = snell::optimize_lens(p, one);
  EXPECT_LE(relative(d.summary.initial_cost, want), 1e-13) << d.summary;
  // optimize_lens groups a beam's rays into one residual block (one chief-ray trace): the same
  // residuals as merit_ray_residuals', summed in another order.
  EXPECT_LE(relative(d.summary.initial_cost, cost), 1e-15) << d.summary;
  EXPECT_LE(relative(d.summary.initial_rms, spot.rms_chief), 1e-13) << d.summary;
  EXPECT_EQ(d.summary.rays, 48);
}

// A finite object and two weighted fields: each field's rays are measured from its own chief ray,
// and a field of weight 0 adds nothing.
TEST(MeritRayResiduals, FieldWeightsScaleEachFieldsSpot) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 5, snell::material("N-BK7")),
                     surface(-1 / 300.0, 0, 150, Medium())};
  p.lens.object_distance = 300;
  p.variables = {{1, LensParameter::curvature}};
  p.merit.epd = 15, p.merit.z_image = 150;
  const auto cost_of = [&](std::vector<snell::MeritField> fields) {
    p.merit.fields = std::move(fields);
    std::vector<double> r;
    EXPECT_TRUE(evaluate_merit(snell::merit_ray_residuals(p), {1 / 60.0}, r));
    double c = 0;
    for (const double v : r) c += 0.5 * v * v;
    return c;
  };
  const double on = cost_of({{snell::Field::object_height(0)}});
  const double off = cost_of({{snell::Field::object_height(8)}});
  const double both = cost_of({{snell::Field::object_height(0), 0.25}, {snell::Field::object_height(8), 2}});
  EXPECT_LE(relative(both, 0.25 * on + 2 * off), 1e-14);
  EXPECT_EQ(cost_of({{snell::Field::object_height(0)}, {snell::Field::object_height(8), 0}}), on);
  // Independently: the off-axis spot about its own chief ray, from core's spot().
  const snell::Beam beam(p.lens, 0.5875618, snell::Field::object_height(8), 15);
  const snell::SpotFigures spot = snell::spot(p.lens, beam, snell::gaussian_quadrature(4, 6), 150);
  EXPECT_LE(relative(off, 0.5 * spot.rms_chief * spot.rms_chief), 1e-13);
}

TEST(MeritRayResiduals, BadFieldsAndWavelengthsThrowNamingThem) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 5, snell::material("N-BK7")),
                     surface(-1 / 300.0, 0, 95, Medium())};
  p.variables = {{1, LensParameter::curvature}};
  p.merit.epd = 20, p.merit.z_image = 100;
  const auto message = [&]() -> std::string {
    try {
      snell::optimize_lens(p);
    } catch (const snell::InvalidInput& e) {
      return e.what();
    }
    return "(no exception)";
  };
  p.merit.fields = {{snell::Field::angle(0)}, {snell::Field::angle(3), -1}};
  EXPECT_NE(message().find("merit.fields[1].weight = -1"), std::string::npos) << message();
  p.merit.fields = {{snell::Field::angle(0), 0}};
  EXPECT_NE(message().find("no fields"), std::string::npos) << message();
  p.merit.fields = {{snell::Field::angle(95)}};
  EXPECT_NE(message().find("merit.fields[0]: field angle 95"), std::string::npos) << message();
  p.merit.fields = {{snell::Field::object_height(5)}};
  EXPECT_NE(message().find("merit.fields[0]: an object height"), std::string::npos) << message();
  p.merit.fields.clear();
  EXPECT_NE(message().find("merit.fields is empty"), std::string::npos) << message();
  p.merit.fields = {{snell::Field::angle(1)}};
  p.merit.wavelengths = {{0.55}, {std::nan("")}};
  EXPECT_NE(message().find("merit.wavelengths[1].wavelength_um = nan"), std::string::npos) << message();
  p.merit.wavelengths = {{0.55, -0.5}};
  EXPECT_NE(message().find("merit.wavelengths[0].weight = -0.5"), std::string::npos) << message();
  p.merit.wavelengths = {{0.55, 0}};
  EXPECT_NE(message().find("no wavelengths"), std::string::npos) << message();
  p.merit.wavelengths.clear();
  p.merit.wavelength_um = std::nan("");
  EXPECT_NE(message().find("merit.wavelength_um = nan"), std::string::npos) << message();
  p.merit.wavelength_um = 0.55;
  p.merit.stop_surface = 3;
  EXPECT_NE(message().find("merit.stop_surface = 3"), std::string::npos) << message();
}

// The iteration count is Ceres' (its iteration 0, the start's evaluation, is not a step): a run
// stopped by max_num_iterations = 10 reports 10 iterations, not 11.
TEST(OptimizeLens, IterationsAreCappedAtMaxNumIterations) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 1000.0, 0, 100, Medium::constant(1.5))};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
  p.merit.epd = 20, p.merit.z_image = 100;
  snell::LensDesignOptions o;
  o.max_num_iterations = 10;
  const snell::LensDesign d = snell::optimize_lens(p, o);
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::no_convergence) << d.summary;
  EXPECT_EQ(d.summary.iterations, 10) << d.summary;
}

// LensDesignOptions::iteration_callback: called once per iteration (summary.iterations times),
// numbered 1, 2, …, with the current point's cost, unchanged by a rejected step (this start's
// first five steps lose rays: their trial cost is the largest double) and falling on every
// accepted one until the rounding floor (~1e-30 here: residuals ~u·z ≈ 2e-14 mm, where Ceres
// accepts steps that move the cost up or down by its rounding), ending at the summary's final
// cost; elapsed time non-decreasing. Returning false at iteration 12 (after four accepted steps)
// stops the solve there: termination user_stopped, 12 iterations, and the lens is the current
// point, whose cost is the one the callback saw.
TEST(OptimizeLens, IterationCallbackSeesEveryIterationAndCanStop) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 1000.0, 0, 100, Medium::constant(1.5))};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
  p.merit.epd = 20, p.merit.z_image = 100;
  std::vector<snell::LensDesignIteration> seen;
  snell::LensDesignOptions o;
  o.iteration_callback = [&](const snell::LensDesignIteration& it) {
    seen.push_back(it);
    return true;
  };
  const snell::LensDesign d = snell::optimize_lens(p, o);
  ASSERT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  ASSERT_EQ(static_cast<int>(seen.size()), d.summary.iterations) << d.summary;
  ASSERT_GE(seen.size(), 3u);
  double previous = d.summary.initial_cost, time = 0;
  int accepted = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].iteration, static_cast<int>(i) + 1);
    EXPECT_EQ(seen[i].active_set_round, 1);
    if (seen[i].step_is_successful) {
      if (previous > 1e-25) {
        EXPECT_LT(seen[i].cost, previous) << "iteration " << i + 1;
      }
      EXPECT_EQ(seen[i].cost, seen[i].trial_cost);
      EXPECT_GT(seen[i].step_norm, 0);
      ++accepted;
    } else {
      EXPECT_EQ(seen[i].cost, previous) << "iteration " << i + 1;
    }
    EXPECT_GE(seen[i].elapsed_seconds, time);
    previous = seen[i].cost, time = seen[i].elapsed_seconds;
  }
  EXPECT_GE(accepted, 3);
  // At the rounding floor Ceres' final cost is the least it met (6.7e-31 at iteration 28 here),
  // not the last accepted point's (1.0e-30): the same to the floor.
  EXPECT_NEAR(seen.back().cost, d.summary.final_cost, 1e-25);
  std::cout << "iteration callback: " << seen.size() << " iterations, cost " << seen.front().cost
            << " -> " << seen.back().cost << '\n';

  std::vector<double> costs;
  o.iteration_callback = [&](const snell::LensDesignIteration& it) {
    costs.push_back(it.cost);
    return it.iteration < 12;
  };
  const snell::LensDesign stopped = snell::optimize_lens(p, o);
  EXPECT_EQ(stopped.summary.termination, snell::LensDesignTermination::user_stopped) << stopped.summary;
  EXPECT_FALSE(stopped.summary.IsSolutionUsable());
  EXPECT_EQ(stopped.summary.iterations, 12) << stopped.summary;
  EXPECT_EQ(costs.size(), 12u);
  EXPECT_EQ(costs.back(), seen[11].cost);  // the same path as the run that went on
  EXPECT_NE(stopped.summary.message.find("iteration callback"), std::string::npos) << stopped.summary;
  EXPECT_NE(stopped.summary.BriefReport().find("USER_STOPPED"), std::string::npos);
  EXPECT_EQ(stopped.summary.final_cost, costs.back());
  EXPECT_LT(stopped.summary.final_cost, stopped.summary.initial_cost);
  // The lens returned is the point reached: its conic has moved from the start, not yet all the
  // way to the converged answer.
  EXPECT_NE(stopped.lens.surfaces[0].conic, p.lens.surfaces[0].conic);
  EXPECT_NE(stopped.lens.surfaces[0].conic, d.lens.surfaces[0].conic);
}

// Over active-set rounds (the bounded conic above: BoundWatch stops a round, K is held, c solved
// again) the callback is still called once per counted iteration, numbered on across the rounds,
// each round's number non-decreasing, the last the summary's; and the callback does not change
// the path (the same answer as without it, bit for bit).
TEST(OptimizeLens, IterationCallbackCountsAcrossActiveSetRounds) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 100, Medium::constant(1.5))};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic, -0.3, 0.5}};
  p.merit.epd = 20, p.merit.z_image = 100;
  std::vector<snell::LensDesignIteration> seen;
  snell::LensDesignOptions o;
  o.iteration_callback = [&](const snell::LensDesignIteration& it) {
    seen.push_back(it);
    return true;
  };
  const snell::LensDesign d = snell::optimize_lens(p, o);
  const snell::LensDesign plain = snell::optimize_lens(p);
  ASSERT_TRUE(d.summary.IsSolutionUsable()) << d.summary;
  ASSERT_GE(d.summary.active_set_rounds, 2);
  ASSERT_EQ(static_cast<int>(seen.size()), d.summary.iterations);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].iteration, static_cast<int>(i) + 1);
    if (i > 0) {
      EXPECT_GE(seen[i].active_set_round, seen[i - 1].active_set_round);
    }
  }
  EXPECT_EQ(seen.back().active_set_round, d.summary.active_set_rounds);
  EXPECT_EQ(d.lens.surfaces[0].curvature, plain.lens.surfaces[0].curvature);
  EXPECT_EQ(d.summary.iterations, plain.summary.iterations);
}

// A run over two weighted fields (0° and 4°, weights 1 and 0.5) and two wavelengths: its final RMS
// is the weighted RMS over every field and wavelength, √(Σ w_f w_λ rms_fλ² / Σ w_f w_λ), each
// field's polychromatic rms from core's spot() about that field's d chief ray.
TEST(MeritRayResiduals, MultiFieldRunReportsTheWeightedRms) {
  const double d_line = 0.5875618, c_line = 0.6562725;
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 60.0, 0, 5, snell::material("N-BK7")),
                     surface(-1 / 300.0, 0, 95, Medium())};
  p.variables = {{1, LensParameter::curvature}, {2, LensParameter::curvature}};
  p.merit.epd = 12, p.merit.z_image = 100;
  p.merit.fields = {{snell::Field::angle(0), 1}, {snell::Field::angle(4), 0.5}};
  p.merit.wavelengths = {{d_line, 1}, {c_line, 0.25}};
  const snell::LensDesign d = snell::optimize_lens(p);
  std::cout << "two fields, two wavelengths: " << d.summary << '\n';
  ASSERT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  EXPECT_EQ(d.summary.rays, 4 * 24);
  double sum = 0, total = 0;
  for (const snell::MeritField& f : p.merit.fields) {
    const std::vector<snell::Beam> beams = {
        snell::Beam(d.lens, d_line, f.field, 12, {.weight = 1}),
        snell::Beam(d.lens, c_line, f.field, 12, {.weight = 0.25})};
    const snell::SpotFigures spot = snell::spot(d.lens, beams, snell::gaussian_quadrature(4, 6), 100);
    sum += f.weight * 1.25 * spot.rms_chief * spot.rms_chief;
    total += f.weight * 1.25;
  }
  EXPECT_LE(relative(d.summary.final_rms, std::sqrt(sum / total)), 1e-12) << d.summary;
  EXPECT_LT(d.summary.final_rms, d.summary.initial_rms);
}

}  // namespace
