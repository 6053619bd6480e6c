// Tests of design/wavefront_residual.hpp: the OPD residuals against core's wavefront_error (the
// double analysis, lens_analysis.hpp), their Jets against Ridders' differences, and the
// wavefront-merit oracles (a) and (b), whose answers are the closed-form conics of the transverse
// merit's (lens_design_test.cpp).
#include <snell/core/beam.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>
#include <snell/design/lens_design.hpp>
#include <snell/design/wavefront_residual.hpp>

#include <ceres/cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/gradient_checker.h>

#include <gtest/gtest.h>

#include "scaled_cost.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

namespace {

using snell::LensParameter;
using snell::LensQuantity;
using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;

// The residual's OPD performs wavefront_error's operations on trace_conic_ray<double>'s points
// (bit-identical to trace_real_ray's); what differs is the exit-pupil plane (the y–nu trace from
// the stop here, paraxial_system's matrix there), which moves the reference radius by a rounding,
// and the image-plane intercept, computed from the image-plane point here. OPLs are ~100 mm, so
// their rounding is ~u·100 ≈ 2e-14 mm; the brief's 1e-12 mm leaves a factor 50.
constexpr double kOpdAgreementMm = 1e-12;
// As in lens_design_test.cpp: Ridders' error ~1e-10 relative, the brief's 1e-7.
constexpr double kGradientCheckPrecision = 1e-7;
// The oracles: the issue's |ΔK| ≤ 1e-8, and R to 1e-10 relative (lens_design_test.cpp).
constexpr double kConicTolerance = 1e-8;
constexpr double kRadiusRelativeTolerance = 1e-10;

SequentialSurface surface(double c, double k, double thickness, Medium after) {
  SequentialSurface s;
  s.curvature = c, s.conic = k, s.thickness = thickness, s.medium_after = std::move(after);
  return s;
}

double relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// The start values of problem.variables (curvature, conic, thickness only).
std::vector<double> start_values(const snell::LensDesignProblem& p) {
  std::vector<double> x;
  for (const snell::LensVariable& v : p.variables) {
    const SequentialSurface& s = p.lens.surfaces[v.surface - 1];
    x.push_back(v.parameter == LensParameter::curvature ? s.curvature
                : v.parameter == LensParameter::conic   ? s.conic
                                                        : s.thickness);
  }
  return x;
}

// A doublet with a conic and an asphere, off-axis fields, two wavelengths, a field weight, stop
// on surface 1 or in the air gap (surface 3): every beam's OPDs equal wavefront_error's with the
// image plane at merit.z_image, and Σ r² / (w_f w_λ) its RMS² (in mm²).
TEST(WavefrontResidual, AgreesWithCoresWavefrontError) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 55.0, -0.4, 6, Medium::constant(1.62)),
                   surface(-1 / 180.0, 0, 2, Medium()),
                   surface(0, 0, 2, Medium()),  // a plane in the air gap: the second stop
                   surface(-1 / 70.0, 0, 3, Medium::constant(1.72)),
                   surface(-1 / 300.0, 1.2, 80, Medium())};
  lens.surfaces[1].aspheric = {3e-7, -1e-10};
  double worst = 0, worst_rms = 0;
  for (const int stop : {1, 3}) {
    for (const double object : {std::numeric_limits<double>::infinity(), 400.0}) {
      snell::LensDesignProblem p;
      p.lens = lens;
      p.lens.object_distance = object;
      p.variables = {{1, LensParameter::curvature}, {2, LensParameter::conic}, {4, LensParameter::thickness}};
      p.merit.epd = 16, p.merit.z_image = 91.5, p.merit.stop_surface = stop, p.merit.rings = 4, p.merit.arms = 6;
      const bool heights = std::isfinite(object);
      p.merit.fields = {{heights ? snell::Field::object_height(0) : snell::Field::angle(0), 1},
                        {heights ? snell::Field::object_height(-20) : snell::Field::angle(4), 0.5}};
      p.merit.wavelengths = {{0.5875618, 1}, {0.4861327, 2}};
      const std::vector<snell::WavefrontResidual> residuals = snell::merit_wavefront_residuals(p);
      ASSERT_EQ(residuals.size(), 4u);
      const std::vector<double> x = start_values(p);
      const std::vector<snell::PupilPoint> pupil = snell::gaussian_quadrature(p.merit.rings, p.merit.arms);
      std::size_t k = 0;
      for (const snell::MeritField& f : p.merit.fields)
        for (const snell::MeritWavelength& w : p.merit.wavelengths) {
          const snell::WavefrontResidual& r = residuals[k++];
          const snell::Beam beam(p.lens, w.wavelength_um, f.field, p.merit.epd, {.stop_surface = stop});
          const snell::WavefrontFigures core =
              snell::wavefront_error(p.lens, beam, pupil, {.z_image = p.merit.z_image});
          ASSERT_EQ(core.rays, static_cast<int>(pupil.size()));
          const double wave_mm = w.wavelength_um * 1e-3;
          std::vector<double> opd;
          ASSERT_TRUE(r.opd<double>(x.data(), opd));
          ASSERT_EQ(opd.size(), pupil.size());
          for (std::size_t i = 0; i < pupil.size(); ++i) {
            const double d = std::fabs(opd[i] - core.samples[i].opd_waves * wave_mm);
            worst = std::max(worst, d);
            EXPECT_LE(d, kOpdAgreementMm) << "stop " << stop << " object " << object << " ray " << i;
          }
          std::vector<double> res(pupil.size());
          const double* parameters[] = {x.data()};
          ASSERT_TRUE(r(parameters, res.data()));
          double sum = 0;
          for (const double v : res) sum += v * v;
          const double rms = std::sqrt(sum / (f.weight * w.weight));
          const double d = std::fabs(rms - core.rms_waves * wave_mm);
          worst_rms = std::max(worst_rms, d);
          EXPECT_LE(d, kOpdAgreementMm) << "stop " << stop << " object " << object;
          EXPECT_GT(core.rms_waves, 0.01);  // a real wavefront error, not a trivially zero one
        }
    }
  }
  std::cout << "OPD against wavefront_error: worst |difference| " << worst << " mm per ray, " << worst_rms
            << " mm in the RMS\n";
}

// Through mirrors: a Cassegrain whose secondary is a sphere instead of the hyperboloid (a real
// wavefront error), stop on the primary or on the secondary (whose exit pupil is then found by
// the signed-index y–nu trace), on axis and 0.2° off: the OPDs equal core's wavefront_error's.
TEST(WavefrontResidual, AgreesWithCoresWavefrontErrorThroughMirrors) {
  SequentialLens lens;
  lens.surfaces = {surface(-1 / 400.0, -1, -150, Medium()), surface(-1 / 125.0, 0, 250, Medium())};
  lens.surfaces[0].mirror = lens.surfaces[1].mirror = true;
  double worst = 0;
  for (const int stop : {1, 2}) {
    snell::LensDesignProblem p;
    p.lens = lens;
    p.variables = {{1, LensParameter::curvature}, {2, LensParameter::conic}, {1, LensParameter::thickness}};
    p.merit.epd = 100, p.merit.z_image = 100, p.merit.stop_surface = stop;
    p.merit.fields = {{snell::Field::angle(0), 1}, {snell::Field::angle(0.2), 1}};
    const std::vector<snell::WavefrontResidual> residuals = snell::merit_wavefront_residuals(p);
    ASSERT_EQ(residuals.size(), 2u);
    const std::vector<double> x = start_values(p);
    const std::vector<snell::PupilPoint> pupil = snell::gaussian_quadrature(p.merit.rings, p.merit.arms);
    for (std::size_t k = 0; k < 2; ++k) {
      const snell::Beam beam(p.lens, p.merit.wavelength_um, p.merit.fields[k].field, p.merit.epd,
                             {.stop_surface = stop});
      const snell::WavefrontFigures core = snell::wavefront_error(p.lens, beam, pupil, {.z_image = 100});
      ASSERT_EQ(core.rays, static_cast<int>(pupil.size()));
      EXPECT_GT(core.rms_waves, 0.01);
      std::vector<double> opd;
      ASSERT_TRUE(residuals[k].opd<double>(x.data(), opd));
      const double wave_mm = p.merit.wavelength_um * 1e-3;
      for (std::size_t i = 0; i < pupil.size(); ++i) {
        const double d = std::fabs(opd[i] - core.samples[i].opd_waves * wave_mm);
        worst = std::max(worst, d);
        EXPECT_LE(d, kOpdAgreementMm) << "stop " << stop << " field " << k << " ray " << i;
      }
    }
  }
  std::cout << "mirrors: OPD against wavefront_error: worst |difference| " << worst << " mm per ray\n";
}

using snell::testing::ScaledCost;

// The Jets of the OPD residuals (c and K of surface 1, c of surface 2, the thickness of surface
// 1, an aspheric A4 of surface 2) against Ridders' differences, off axis (3°) with the stop behind
// the first surface, so that the exit pupil moves with every variable.
TEST(WavefrontResidual, GradientCheckerAgreesWithJets) {
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(1 / 45.0, -0.5, 6, Medium::constant(1.6)),
                     surface(-1 / 120.0, 1.5, 2, Medium()), surface(0, 0, 70, Medium())};
  p.lens.surfaces[1].aspheric = {2e-6};
  p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}, {2, LensParameter::curvature},
                 {1, LensParameter::thickness}, {.surface = 2, .parameter = LensParameter::aspheric, .order = 4}};
  p.merit.epd = 20, p.merit.z_image = 78, p.merit.stop_surface = 3, p.merit.rings = 3, p.merit.arms = 4;
  p.merit.fields = {{snell::Field::angle(3), 1}};
  const std::vector<snell::WavefrontResidual> residuals = snell::merit_wavefront_residuals(p);
  ASSERT_EQ(residuals.size(), 1u);
  using Cost = ceres::DynamicAutoDiffCostFunction<snell::WavefrontResidual, 4>;
  auto* inner = new Cost(new snell::WavefrontResidual(residuals[0]));
  inner->AddParameterBlock(static_cast<int>(p.variables.size()));
  inner->SetNumResiduals(residuals[0].num_residuals());
  const ScaledCost cost(inner, {0.01, 1, 0.01, 1, 1e-6});
  const double y[] = {100 / 45.0, -0.5, -100 / 120.0, 6, 2};
  const double* parameters[] = {y};
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters, kGradientCheckPrecision, &results)) << results.error_log;
  EXPECT_LE(results.maximum_relative_error, kGradientCheckPrecision);
  std::cout << "GradientChecker, wavefront: maximum relative error " << results.maximum_relative_error
            << " over " << residuals[0].num_residuals() << " residuals\n";
}

// Oracles (a) and (b) of lens_design_test.cpp with a pure wavefront merit (merit.weight = 0, the
// wavefront operand alone): a perfect image is a zero OPD, so the optimum is the same closed-form
// conic, K = −1/n² and K = −n², with the radius that puts the focus on the fixed image plane (the
// chief-ray reference on that plane makes defocus a wavefront error). The transverse merit's run
// from the same start is checked to land on the same conic.
void expect_wavefront_oracle(const snell::LensDesignProblem& p, int surface, double want_k, double want_r) {
  snell::LensDesignProblem wave = p;
  wave.merit.weight = 0;
  wave.operands = {{LensQuantity::wavefront_rms, 0, 1}};
  const snell::LensDesign d = snell::optimize_lens(wave);
  const snell::LensDesign t = snell::optimize_lens(p);
  const SequentialSurface& s = d.lens.surfaces[surface - 1];
  const snell::Beam beam(d.lens, p.merit.wavelength_um, snell::Field::angle(0), p.merit.epd);
  const snell::WavefrontFigures w = snell::wavefront_error(
      d.lens, beam, snell::gaussian_quadrature(p.merit.rings, p.merit.arms), {.z_image = p.merit.z_image});
  std::cout << "wavefront oracle: K = " << s.conic << " (want " << want_k << ", |dK| = " << std::fabs(s.conic - want_k)
            << "; transverse merit |dK| = " << std::fabs(t.lens.surfaces[surface - 1].conic - want_k)
            << "), |dR|/R = " << relative(1 / s.curvature, want_r) << ", RMS wavefront " << w.rms_waves
            << " waves\n  " << d.summary << '\n';
  EXPECT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  EXPECT_LE(d.summary.iterations, 50);
  EXPECT_LE(std::fabs(s.conic - want_k), kConicTolerance);
  EXPECT_LE(relative(1 / s.curvature, want_r), kRadiusRelativeTolerance);
  EXPECT_LE(std::fabs(s.conic - t.lens.surfaces[surface - 1].conic), kConicTolerance);
  EXPECT_LE(w.rms_waves, 1e-8);  // 6e-12 mm at 0.5876 µm, against ~1e-14 mm of OPL rounding
}

TEST(WavefrontMerit, OracleSingleSurfaceIntoGlass) {
  const double n = 1.5, f = 100;
  for (const double start_c : {1 / 60.0, 0.0}) {
    snell::LensDesignProblem p;
    p.lens.surfaces = {surface(start_c, 0, f, Medium::constant(n))};
    p.variables = {{1, LensParameter::curvature}, {1, LensParameter::conic}};
    p.merit.epd = 20, p.merit.z_image = f;
    expect_wavefront_oracle(p, 1, -1 / (n * n), f * (n - 1) / n);
  }
}

TEST(WavefrontMerit, OraclePlanoConvexFlatFaceFirst) {
  const double n = 1.5, fb = 100;
  for (const double thickness : {4.0, 25.0})
    for (const double start_c : {-1 / 100.0, 0.0}) {
      snell::LensDesignProblem p;
      p.lens.surfaces = {surface(0, 0, thickness, Medium::constant(n)), surface(start_c, 0, fb, Medium())};
      p.variables = {{2, LensParameter::curvature}, {2, LensParameter::conic}};
      p.merit.epd = 20, p.merit.z_image = thickness + fb;
      expect_wavefront_oracle(p, 2, -n * n, -(n - 1) * fb);
    }
}

}  // namespace
