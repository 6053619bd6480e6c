// Realistic lens-design runs (issue 6 §5), examples that are also tests: a best-form N-BK7
// singlet and its best even asphere, and a cemented achromatic doublet over the F, d and C lines.
// Each prints its figures; docs/DESIGN.md ("Realistic runs") quotes them.
#include <snell/core/lens_analysis.hpp>
#include <snell/core/medium.hpp>
#include <snell/core/sequential.hpp>
#include <snell/design/lens_design.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

namespace {

using snell::LensParameter;
using snell::LensQuantity;
using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;

constexpr double kD = 0.5875618, kF = 0.4861327, kC = 0.6562725;

SequentialSurface surface(double c, double thickness, Medium after) {
  SequentialSurface s;
  s.curvature = c, s.thickness = thickness, s.medium_after = std::move(after);
  return s;
}

double relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

double shape_factor(double c1, double c2) { return (c1 + c2) / (c1 - c2); }

// The lenses below sit behind a flat air-to-air plane at z = 0 (surface 1, the stop), whose gap to
// the lens is a variable: moving the lens along z against the merit's fixed image plane is the
// focus. The beam is collimated and on axis, so where the stop sits does not matter.
constexpr double kFrontGap = 20;

// The image plane at the lens's paraxial focus (d line), and the last gap ending there.
void focus_at_paraxial(SequentialLens& lens, snell::LensDesignProblem& p) {
  const double z = snell::paraxial(lens, kD).z_image;
  double z_last = 0;
  for (std::size_t i = 0; i + 1 < lens.surfaces.size(); ++i) z_last += lens.surfaces[i].thickness;
  lens.surfaces.back().thickness = z - z_last;
  p.merit.z_image = z;
}

// The runs' budget: 100 iterations, not the oracles' 50. Their optima have non-zero residuals
// whose derivative along the shape vanishes there (the spot is least, not zero, at the best
// shape: as for oracle (d), ∂r/∂q = 0 at q_opt, so JᵀJ has no curvature along q and
// Levenberg–Marquardt converges linearly there), and the EFL operand is a stiff penalty whose
// curved valley costs more iterations the stiffer it is (docs/DESIGN.md, "Realistic runs").
snell::LensDesignOptions run_options() {
  snell::LensDesignOptions o;
  o.max_num_iterations = 100;
  return o;
}
constexpr int kRunIterations = 100;

void print(const char* what, const snell::LensDesign& d) {
  std::cout << what << ": " << d.summary << '\n';
}

// ---------------------------------------------------------------------------------------------
// A biconvex N-BK7 singlet, f = 100 mm, F/4 (EPD 25), d line, centre thickness 5 mm.
TEST(DesignRuns, BestFormSingletThenBestAsphere) {
  const Medium bk7 = snell::material("N-BK7");
  const double n = bk7.index(kD), f = 100, t = 5;
  const double r0 = 2 * (n - 1) * f;  // thin equiconvex lens of focal length f
  snell::LensDesignProblem p;
  p.lens.surfaces = {surface(0, kFrontGap, Medium()), surface(1 / r0, t, bk7),
                     surface(-1 / r0, 0, Medium())};
  focus_at_paraxial(p.lens, p);
  p.merit.epd = 25;
  // Weight 10/mm: the EFL settles g/w² ≈ 2e-7 mm off (measured), the best form's spot pulling.
  const snell::LensOperand efl{LensQuantity::efl, f, 10};

  // 0. The equiconvex start at its best focus (only the lens position varies).
  p.variables = {{1, LensParameter::thickness}};
  const snell::LensDesign start = snell::optimize_lens(p, run_options());
  print("equiconvex, focus only", start);
  ASSERT_EQ(start.summary.termination, snell::LensDesignTermination::convergence) << start.summary;

  // 1. Best form: both curvatures and the focus, the EFL held at f.
  p.variables = {{1, LensParameter::thickness}, {2, LensParameter::curvature},
                 {3, LensParameter::curvature}};
  p.operands = {efl};
  const snell::LensDesign form = snell::optimize_lens(p, run_options());
  print("best form", form);
  ASSERT_EQ(form.summary.termination, snell::LensDesignTermination::convergence) << form.summary;
  const double c1 = form.lens.surfaces[1].curvature, c2 = form.lens.surfaces[2].curvature;
  const double q = shape_factor(c1, c2), q_thin = 2 * (n * n - 1) / (n + 2);
  const double efl_form = snell::paraxial(form.lens, kD).efl;

  // The same thick lens's Seidel optimum (S_I and EFL operands only): separates the effect of
  // the thickness (q_seidel vs q_thin) from that of the real rays' higher orders (q vs q_seidel).
  snell::LensDesignProblem seidel = p;
  seidel.merit.weight = 0;
  seidel.variables = {{2, LensParameter::curvature}, {3, LensParameter::curvature}};
  seidel.operands = {{LensQuantity::seidel_spherical}, {LensQuantity::efl, f, 100}};
  snell::LensDesignOptions fine;
  fine.function_tolerance = 0;
  fine.max_num_iterations = 200;
  const snell::LensDesign s_i = snell::optimize_lens(seidel, fine);
  print("thick-lens Seidel optimum", s_i);
  EXPECT_EQ(s_i.summary.termination, snell::LensDesignTermination::convergence) << s_i.summary;
  const double q_seidel =
      shape_factor(s_i.lens.surfaces[1].curvature, s_i.lens.surfaces[2].curvature);

  // 2. The best even asphere: A4 and A6 of the lens's rear surface join.
  p.lens = form.lens;
  p.variables.push_back({.surface = 3, .parameter = LensParameter::aspheric, .order = 4});
  p.variables.push_back({.surface = 3, .parameter = LensParameter::aspheric, .order = 6});
  const snell::LensDesign asphere = snell::optimize_lens(p, run_options());
  print("best asphere", asphere);
  ASSERT_EQ(asphere.summary.termination, snell::LensDesignTermination::convergence)
      << asphere.summary;

  char line[600];
  std::snprintf(line, sizeof line,
                "singlet N-BK7 n_d = %.7f, f = 100, F/4, t = 5:\n"
                "  equiconvex at best focus: RMS %.4e mm (at its paraxial focus %.4e)\n"
                "  best form: R1 = %.4f, R2 = %.4f, q = %.5f, thin-lens q* = %.5f (%+.2f%%), thick "
                "lens Seidel q = %.5f (%+.2f%% of q*); EFL %.9f; RMS %.4e mm (%.2fx smaller)\n"
                "  best asphere: A4 = %.6e, A6 = %.6e; RMS %.4e mm (%.0fx below the best form, "
                "%.0fx below the equiconvex); EFL %.9f\n",
                n, start.summary.final_rms, start.summary.initial_rms, 1 / c1, 1 / c2, q, q_thin,
                100 * (q / q_thin - 1), q_seidel, 100 * (q_seidel / q_thin - 1), efl_form,
                form.summary.final_rms, start.summary.final_rms / form.summary.final_rms,
                asphere.lens.surfaces[2].aspheric[0], asphere.lens.surfaces[2].aspheric[1],
                asphere.summary.final_rms, form.summary.final_rms / asphere.summary.final_rms,
                start.summary.final_rms / asphere.summary.final_rms,
                snell::paraxial(asphere.lens, kD).efl);
  std::cout << line;
  for (const snell::LensDesign* d : {&start, &form, &asphere})
    EXPECT_LE(d->summary.iterations, kRunIterations) << d->summary;
  EXPECT_LE(std::fabs(efl_form - f), 1e-6);
  EXPECT_LE(std::fabs(snell::paraxial(asphere.lens, kD).efl - f), 1e-6);
  // The thick lens's optimum differs from the thin lens's q*: by the thickness (t/f = 0.05; the
  // thick lens's own Seidel optimum is −2.07 % off q*, oracle (d) measured ≈ 0.43 t/f ≈ 2.2 % to
  // first order), and by the real rays' higher orders balanced against the focus at F/4 (a further
  // −0.37 %). Bounds: 3 % of q* and 1 % from the thick lens's Seidel optimum.
  EXPECT_LE(std::fabs(q / q_thin - 1), 0.03);
  EXPECT_LE(std::fabs(q / q_seidel - 1), 0.01);
  EXPECT_LT(form.summary.final_rms, start.summary.final_rms / 1.4);  // measured 1.55×
  EXPECT_LT(asphere.summary.final_rms, form.summary.final_rms / 1e3);  // measured 1.7e4×
  EXPECT_LT(asphere.summary.final_rms, 5e-6);                           // measured 2.0e-6 mm
}

// ---------------------------------------------------------------------------------------------
// A cemented achromatic doublet, f = 100 mm, F/5 (EPD 20), N-BK7 then N-SF5, F, d and C lines.
TEST(DesignRuns, CementedAchromat) {
  const Medium crown = snell::material("N-BK7"), flint = snell::material("N-SF5");
  const double f = 100;
  snell::LensDesignProblem p;
  // A start that is not achromatic: equiconvex crown R = ±50 cemented to a plano-concave flint.
  p.lens.surfaces = {surface(0, kFrontGap, Medium()), surface(1 / 50.0, 6, crown),
                     surface(-1 / 50.0, 3, flint), surface(0, 0, Medium())};
  focus_at_paraxial(p.lens, p);
  p.merit.epd = 20;
  p.merit.wavelengths = {{kD}, {kF}, {kC}};
  p.variables = {{1, LensParameter::thickness}, {2, LensParameter::curvature},
                 {3, LensParameter::curvature}, {4, LensParameter::curvature}};
  // Weight 1/mm: the EFL settles ~6e-8 mm off; 10/mm holds it to 1e-9 mm but takes 171 iterations
  // instead of 61 (measured: 0.3 → 38, 1 → 61, 3 → 103, 10 → 171; the same answer to 1e-4 mm in R).
  p.operands = {{LensQuantity::efl, f, 1}};
  const std::vector<snell::ChromaticFocus> before = snell::chromatic_focal_shift(p.lens, {kD, kF, kC});
  const snell::LensDesign d = snell::optimize_lens(p, run_options());
  print("achromat", d);
  ASSERT_EQ(d.summary.termination, snell::LensDesignTermination::convergence) << d.summary;
  const std::vector<snell::ChromaticFocus> after = snell::chromatic_focal_shift(d.lens, {kD, kF, kC});
  const double fc_before = before[1].shift - before[2].shift, fc_after = after[1].shift - after[2].shift;

  // The polychromatic RMS from core's spot(), independently of the merit's accounting.
  std::vector<snell::Beam> beams;
  for (const double w : {kD, kF, kC}) beams.emplace_back(d.lens, w, snell::Field::angle(0), 20);
  const snell::SpotFigures spot =
      snell::spot(d.lens, beams, snell::gaussian_quadrature(4, 6), p.merit.z_image);
  // Each colour's best focus (least RMS about its centroid, closed form).
  const double z_best_f = snell::best_focus(d.lens, beams[1], snell::gaussian_quadrature(4, 6)).z;
  const double z_best_c = snell::best_focus(d.lens, beams[2], snell::gaussian_quadrature(4, 6)).z;
  const double best_fc = z_best_f - z_best_c;
  std::printf("  best focus z_F - z_C: %.4e mm\n", best_fc);
  char line[600];
  std::snprintf(line, sizeof line,
                "achromat N-BK7 + N-SF5, f = 100, F/5: R1 = %.4f, R2 = %.4f, R3 = %.4f; EFL(d) "
                "%.9f\n  z_F - z_C: %.4e mm before, %.4e mm after; z_d - z_F = %.4e mm "
                "(paraxial)\n  polychromatic RMS %.4e -> %.4e mm (spot(): %.4e); %d "
                "iterations, %.2f ms\n",
                1 / d.lens.surfaces[1].curvature, 1 / d.lens.surfaces[2].curvature,
                1 / d.lens.surfaces[3].curvature, snell::paraxial(d.lens, kD).efl, fc_before,
                fc_after, -after[1].shift, d.summary.initial_rms, d.summary.final_rms,
                spot.rms_chief, d.summary.iterations, 1e3 * d.summary.total_time_in_seconds);
  std::cout << line;
  EXPECT_LE(d.summary.iterations, kRunIterations) << d.summary;
  EXPECT_LE(std::fabs(snell::paraxial(d.lens, kD).efl - f), 1e-6);
  EXPECT_LE(relative(spot.rms_chief, d.summary.final_rms), 1e-12);
  // Achromatic: the paraxial F and C foci within 0.1 mm of each other, from 1.45 mm at the start
  // (a singlet of this power has f/V ≈ 1.6 mm). The merit is the polychromatic RMS spot over the
  // whole pupil, so it does not make the paraxial foci coincide: with spherochromatism (the F
  // and C marginal zones focus differently), its optimum leaves them 0.075 mm apart (measured)
  // while each colour's own best focus (least RMS about its centroid, a pupil average) lies
  // 0.0049 mm from the other's: bound 0.01 mm, a third of the depth of focus ±2λN² = ±0.029 mm.
  EXPECT_LE(std::fabs(fc_after), 0.1);
  EXPECT_LE(std::fabs(best_fc), 0.01);
  EXPECT_LT(d.summary.final_rms, d.summary.initial_rms / 20);  // measured 30×
  EXPECT_LT(d.summary.final_rms, 2.5e-3);  // measured 1.9e-3 mm; the Airy radius is 3.6e-3 mm
}

}  // namespace
