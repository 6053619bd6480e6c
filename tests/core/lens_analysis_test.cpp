// Lens analyses (lens_analysis.hpp), each against a closed form computed here: the perfect
// refracting ellipsoid (k = −1/n²), third-order (Seidel) spherical aberration from a paraxial trace
// written out in this file, the thin-lens chromatic shift, and the exact OPD of a defocused
// perfect spherical wave.
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <sstream>
#include <vector>

namespace {

using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;
using snell::Vec3d;

constexpr double kWavelength = 0.5875618;  // µm; constant media ignore it

// A collimated beam at a field angle through the paraxial entrance pupil of `stop`, not aimed.
snell::Beam beam(const SequentialLens& lens, double field_deg, double epd, int stop = 1) {
  return snell::Beam(lens, kWavelength, snell::Field::angle(field_deg), epd, {.stop_surface = stop});
}

SequentialSurface surface(double curvature, double conic, double thickness, double n_after) {
  SequentialSurface s;
  s.curvature = curvature, s.conic = conic, s.thickness = thickness;
  s.medium_after = Medium::constant(n_after);
  return s;
}

// A single refracting surface from vacuum into glass n with conic k = −1/n² (an ellipsoid of
// eccentricity 1/n): a collimated axial beam converges to its far focus, z = R n/(n − 1), with no
// aberration at all (the Cartesian oval for an object at infinity).
constexpr double kPerfectN = 1.5, kPerfectR = 30;
SequentialLens perfect_surface() {
  SequentialLens lens;
  lens.surfaces = {surface(1 / kPerfectR, -1 / (kPerfectN * kPerfectN), 100, kPerfectN)};
  return lens;
}
constexpr double kPerfectFocus = kPerfectR * kPerfectN / (kPerfectN - 1);  // 90 mm

// The shared singlet's shape (biconvex, R = ±102.4, t = 3.6, n = 1.5168): spherical surfaces, so
// spherical aberration, undercorrected (the marginal focus lies before the paraxial one).
SequentialLens singlet() {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 102.4, 0, 3.6, 1.5168), surface(-1 / 102.4, 0, 98.5, 1)};
  return lens;
}

/// Seidel S_I (mm) from the paraxial marginal ray of height h at surface 1, u = 0 (Welford,
/// "Aberrations of Optical Systems", §7): S_I = −Σ A² h Δ(u/n), A = n i = n (h c + u). Welford's
/// wavefront coefficient is W040 = S_I/8, measured from the reference sphere to the wavefront.
double seidel_spherical(const SequentialLens& lens, double h) {
  double n = lens.object_medium.index(kWavelength), u = 0, S = 0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const SequentialSurface& s = lens.surfaces[i];
    const double n2 = s.medium_after.index(kWavelength);
    const double A = n * (h * s.curvature + u);
    const double u2 = (n * u - h * s.curvature * (n2 - n)) / n2;
    S += -A * A * h * (u2 / n2 - u / n);
    u = u2, n = n2;
    if (i + 1 < lens.surfaces.size()) h += s.thickness * u;
  }
  return S;
}

// ---------------------------------------------------------------------------------------------
// Through focus and best focus

TEST(BestFocus, PerfectConicFocusesAtItsGeometricFocus) {
  // The rays meet at one point to rounding: intercepts of ~5 mm rounded at ~1e-15 mm, so the RMS
  // about the centroid at best focus is ~1e-15 mm; 1e-12 mm allows 1000×. The plane is fixed to
  // rms/|δslope| ≈ 1e-15/0.03 mm; 1e-10 mm leaves a wide margin.
  constexpr double kRms = 1e-12, kZ = 1e-10;
  const snell::BestFocus b =
      snell::best_focus(perfect_surface(), beam(perfect_surface(), 0, 10), snell::gaussian_quadrature(6, 12));
  EXPECT_EQ(b.rays, 72);
  EXPECT_TRUE(b.converged);
  EXPECT_NEAR(b.z, kPerfectFocus, kZ) << b;
  EXPECT_LE(b.rms, kRms) << b;
  // And a plane 1 mm away sees the cone: RMS = 1 mm · RMS slope, far from 0.
  const auto tf = snell::through_focus(perfect_surface(), beam(perfect_surface(), 0, 10), snell::gaussian_quadrature(6, 12), kPerfectFocus - 1, kPerfectFocus + 1, 2);
  ASSERT_EQ(tf.size(), 3u);
  EXPECT_GT(tf[0].rms, 1e-2);
  EXPECT_LE(tf[1].rms, kRms) << tf[1];
  EXPECT_NEAR(tf[0].rms, tf[2].rms, 1e-12);  // a perfect cone is symmetric about its apex
}

TEST(BestFocus, SphericalSingletLiesBetweenParaxialAndMarginalFocus) {
  const SequentialLens lens = singlet();
  const double epd = 20;  // F/5: spherical aberration of a few tenths of a mm in focus
  const auto pupil = snell::gaussian_quadrature(8, 16);
  const double z_paraxial = snell::paraxial(lens, kWavelength).z_image;
  // The marginal ray's axis crossing, from its final line.
  const snell::RealRay m =
      snell::trace_real_ray(lens, kWavelength, {0, epd / 2, 0}, {0, 0, 1}, z_paraxial);
  ASSERT_EQ(m.fate, snell::RayFate::arrived);
  const double z_marginal = z_paraxial - m.point.y * m.direction.z / m.direction.y;
  const snell::BestFocus b = snell::best_focus(lens, beam(lens, 0, epd), pupil);
  EXPECT_LT(z_marginal, b.z) << b;
  EXPECT_LT(b.z, z_paraxial) << b;
  // Third order: the transverse error is a ρ³ + b ρ (b from defocus); the mean of (aρ³ + bρ)² over
  // the disc is least at b = −2a/3, while the marginal focus has b = −a: the best RMS focus lies
  // 2/3 of the way from the paraxial to the marginal focus. Higher orders (ρ⁵, ∝ (h/f)² ≈ 1 % at
  // F/5 relative to ρ³) move it; measured 0.666, 1 % is their allowance.
  const double fraction = (z_paraxial - b.z) / (z_paraxial - z_marginal);
  EXPECT_NEAR(fraction, 2.0 / 3, 0.01 * 2 / 3) << fraction;

  // The closed form against sampling: 2001 planes over ±0.2 mm. RMS² is exactly quadratic in z:
  // rms(z)² = rms*² + curvature (z − z*)² to rounding (1e-12 relative: sums of ~128 squares); the
  // sampled minimum is within half a step of z* and no sample beats the closed form.
  constexpr double kQuadratic = 1e-12;
  const int steps = 2000;
  const double half = 0.2, step = 2 * half / steps;
  const auto tf = snell::through_focus(lens, beam(lens, 0, epd), pupil, b.z - half, b.z + half, steps);
  ASSERT_EQ(tf.size(), static_cast<std::size_t>(steps + 1));
  const auto best = std::min_element(tf.begin(), tf.end(), [](const auto& a, const auto& c) { return a.rms < c.rms; });
  EXPECT_LE(std::fabs(best->z - b.z), step / 2 + 1e-12) << *best << " " << b;
  for (const snell::FocusSample& s : tf) {
    EXPECT_EQ(s.rays, b.rays);
    EXPECT_GE(s.rms, b.rms * (1 - 1e-14)) << s;
    const double want = b.rms * b.rms + b.curvature * (s.z - b.z) * (s.z - b.z);
    EXPECT_NEAR(s.rms * s.rms, want, kQuadratic * want) << s;
  }
  // Each plane against spot()'s own RMS about the centroid (traced to that plane): 1e-12 relative,
  // the difference between carrying the lines from one plane and tracing to each.
  for (int i : {0, 700, 1000, 2000}) {
    const snell::SpotFigures s = snell::spot(lens, beam(lens, 0, epd), pupil, tf[i].z);
    EXPECT_NEAR(tf[i].rms, s.rms_centroid, 1e-12 * s.rms_centroid) << tf[i];
  }
}

TEST(BestFocus, OffAxisAndBadArguments) {
  // Off axis the closed form still equals spot() at the plane it names, and no nearby plane is
  // better (the quadratic's minimum).
  const SequentialLens lens = singlet();
  const auto pupil = snell::gaussian_quadrature(6, 12);
  const snell::BestFocus b = snell::best_focus(lens, beam(lens, 5, 10), pupil);
  const snell::SpotFigures at = snell::spot(lens, beam(lens, 5, 10), pupil, b.z);
  EXPECT_NEAR(b.rms, at.rms_centroid, 1e-12 * at.rms_centroid) << b;
  for (double dz : {-1e-3, 1e-3})
    EXPECT_GT(snell::spot(lens, beam(lens, 5, 10), pupil, b.z + dz).rms_centroid, b.rms);
  EXPECT_THROW(snell::through_focus(lens, beam(lens, 0, 10), pupil, 90, 110, 0), snell::InvalidInput);
  std::ostringstream os;
  os << b << snell::FocusSample{};
  EXPECT_NE(os.str().find("curvature="), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Transverse ray fans

TEST(TransverseRayFan, SmallApertureSingletIsOddAndCubic) {
  // F/25: third-order spherical aberration dominates. At the paraxial focus the fan has no linear
  // term, so ey(py) = a py³ + a5 py⁵ + …, with a5/a ∝ (h/f)² ≈ 4e-4.
  const SequentialLens lens = singlet();
  const double epd = 4, z = snell::paraxial(lens, kWavelength).z_image;
  const int n = 21;
  const snell::TransverseRayFan fan = snell::transverse_ray_fan(lens, beam(lens, 0, epd), z, n);
  ASSERT_EQ(fan.tangential.size(), static_cast<std::size_t>(n));
  ASSERT_TRUE(fan.chief_arrived);
  EXPECT_EQ(fan.tangential[n / 2].pupil, 0.0);
  // Odd: mirror rays are traced by mirrored operations (measured: bit for bit); 1e-17 mm is a few
  // ulps of the ~1e-3 mm errors.
  constexpr double kOdd = 1e-17;
  for (int i = 0; i < n; ++i) {
    const snell::FanPoint& p = fan.tangential[i];
    const snell::FanPoint& q = fan.tangential[n - 1 - i];
    EXPECT_EQ(p.pupil, -q.pupil);
    EXPECT_NEAR(p.ey, -q.ey, kOdd) << p << q;
    EXPECT_EQ(p.ex, 0.0) << p;
  }
  // Cubic: ey(p)/(ey(1) p³) = (1 + r p²)/(1 + r) with r = a5/a ∝ (h/f)²; measured within
  // 1.1e-3 of 1, and 1e-2 allows 9×.
  const double e1 = fan.tangential.back().ey;
  EXPECT_LT(e1, 0);  // undercorrected: the marginal ray has crossed the axis before the focus
  for (const snell::FanPoint& p : fan.tangential) {
    if (p.pupil <= 0) continue;
    EXPECT_NEAR(p.ey / (e1 * p.pupil * p.pupil * p.pupil), 1, 1e-2) << p;
  }
  // Against Seidel: the transverse spherical aberration at the paraxial focus is S_I/(2 n' u')
  // in magnitude (Welford §8.2), u' the marginal ray's final angle h/f. Measured 0.11 % apart;
  // 2 % is the ρ⁵ term's room.
  const double h = epd / 2, f = snell::paraxial(lens, kWavelength).efl;
  const double seidel = seidel_spherical(lens, h) / (2 * 1.0 * (h / f));
  EXPECT_NEAR(std::fabs(e1), std::fabs(seidel), 0.02 * std::fabs(seidel)) << e1 << " " << seidel;
  // On axis, the sagittal fan is the tangential fan turned by 90°: the same errors (x for y).
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(fan.sagittal[i].pupil, fan.tangential[i].pupil);
    EXPECT_NEAR(fan.sagittal[i].ex, fan.tangential[i].ey, kOdd) << fan.sagittal[i];
    EXPECT_EQ(fan.sagittal[i].ey, 0.0);
  }
  EXPECT_THROW(snell::transverse_ray_fan(lens, beam(lens, 0, epd), z, 1), snell::InvalidInput);
}

TEST(TransverseRayFan, VignettedRaysAreMarked) {
  SequentialLens lens = singlet();
  lens.surfaces[0].semi_diameter = 3;
  const snell::TransverseRayFan fan = snell::transverse_ray_fan(lens, beam(lens, 0, 10), 100, 5);
  // p = ±1 (5 mm) and ±0.5 (2.5 mm) against a 3 mm aperture.
  EXPECT_FALSE(fan.tangential[0].arrived);
  EXPECT_TRUE(std::isnan(fan.tangential[0].ey));
  EXPECT_TRUE(fan.tangential[1].arrived);
  EXPECT_FALSE(fan.sagittal[4].arrived);
}

// ---------------------------------------------------------------------------------------------
// Chromatic focal shift

TEST(ChromaticFocalShift, ThinSingletAgainstTheLensmakersFormula) {
  // t = 0 in vacuum: z_image = f(λ) = 1/((n(λ) − 1)(c1 − c2)) exactly, so the shift is
  // −f_d (n − n_d)/(n − 1), to rounding (1e-12 relative of f). The first-order form
  // −f_d (n − n_d)/(n_d − 1) differs from it by exactly the factor (n − 1)/(n_d − 1), i.e. by
  // (n − n_d)/(n_d − 1) relative: 0.47 % at C, 0.18 % at e and 1.08 % at F for N-BK7. So the
  // first-order form is within 1e-2 at C and e but not at F; there it is held to its own
  // remainder, 1.1 × |n − n_d|/(n_d − 1).
  SequentialLens lens;
  SequentialSurface a, b;
  a.curvature = 1 / 60.0, a.medium_after = snell::material("N-BK7");
  b.curvature = -1 / 90.0, b.thickness = 100;
  lens.surfaces = {a, b};
  const Medium glass = snell::material("N-BK7");
  const double nd = glass.index(snell::lambda_d_um), fd = 1 / ((nd - 1) * (1 / 60.0 + 1 / 90.0));
  const std::vector<double> waves{snell::lambda_d_um, snell::lambda_F_um, snell::lambda_C_um, 0.546074};
  const auto shifts = snell::chromatic_focal_shift(lens, waves);
  ASSERT_EQ(shifts.size(), waves.size());
  EXPECT_EQ(shifts[0].shift, 0.0);
  for (std::size_t i = 0; i < waves.size(); ++i) {
    const double n = glass.index(waves[i]);
    const double exact = -fd * (n - nd) / (n - 1), first = -fd * (n - nd) / (nd - 1);
    EXPECT_EQ(shifts[i].wavelength_um, waves[i]);
    EXPECT_NEAR(shifts[i].shift, exact, 1e-12 * fd) << shifts[i];
    const double remainder = std::fabs(n - nd) / (nd - 1);
    EXPECT_NEAR(shifts[i].shift, first, 1.1 * remainder * std::fabs(first) + 1e-15) << shifts[i];
    if (remainder < 1e-2) {
      EXPECT_NEAR(shifts[i].shift, first, 1e-2 * std::fabs(first)) << shifts[i];
    }
  }
  EXPECT_LT(shifts[1].shift, 0);  // blue focuses shorter
  EXPECT_GT(shifts[2].shift, 0);
  EXPECT_THROW(snell::chromatic_focal_shift(lens, {}), snell::InvalidInput);
}

TEST(ChromaticFocalShift, EqualsParaxialPerWavelength) {
  // A thick N-BK7 singlet: each entry is paraxial()'s focus, bit for bit.
  SequentialLens lens = singlet();
  lens.surfaces[0].medium_after = snell::material("N-BK7");
  const std::vector<double> waves{snell::lambda_d_um, snell::lambda_F_um, snell::lambda_C_um, 0.4, 0.9};
  const auto shifts = snell::chromatic_focal_shift(lens, waves);
  const double z0 = snell::paraxial(lens, waves[0]).z_image;
  for (std::size_t i = 0; i < waves.size(); ++i) {
    const double z = snell::paraxial(lens, waves[i]).z_image;
    EXPECT_EQ(shifts[i].z_image, z);
    EXPECT_EQ(shifts[i].shift, z - z0);
  }
}

// ---------------------------------------------------------------------------------------------
// OPD and wavefront error

TEST(Wavefront, PerfectConicHasNoWavefrontError) {
  // Every ray's optical path to the focus is the same (Fermat), so its path to any sphere about the
  // focus is too. Paths of ~135 mm are summed with ~1e-14 mm rounding: ~2e-11 waves at 0.588 µm.
  // 1e-9 waves leaves 50×.
  constexpr double kWaves = 1e-9;
  const snell::WavefrontFigures w =
      snell::wavefront_error(perfect_surface(), beam(perfect_surface(), 0, 10), snell::gaussian_quadrature(6, 12));
  EXPECT_EQ(w.rays, 72);
  EXPECT_LE(w.rms_waves, kWaves) << w;
  EXPECT_LE(w.peak_to_valley_waves, kWaves) << w;
  for (const snell::OpdSample& s : w.samples) EXPECT_NEAR(s.opd_waves, 0, kWaves);
  // Stop at surface 1: the exit pupil is its vertex, so the radius is the focus distance.
  EXPECT_NEAR(w.reference_radius, kPerfectFocus, 1e-12);
  EXPECT_NEAR(w.reference_centre.z, kPerfectFocus, 1e-12);
}

TEST(Wavefront, StopInsideTheGlassLaunchesFromAVirtualPupil) {
  // The perfect surface followed by a dummy flat surface at z = 40 in the same glass (no
  // refraction), which is the stop: the entrance pupil is its image through surface 1, at
  // z_E = t/(n − t φ1) > 0 behind surface 1, so each ray's first segment is virtual (t < 0, a
  // negative optical path) — and the wavefront is still perfect, against a sphere of radius
  // 90 − 40 = 50 about the focus. Same 1e-9 waves as above.
  constexpr double kWaves = 1e-9;
  SequentialLens lens = perfect_surface();
  lens.surfaces[0].thickness = 40;
  lens.surfaces.push_back(surface(0, 0, 50, kPerfectN));
  const double zE = snell::paraxial_system(lens, kWavelength, 2, 10).pupils.z_entrance;
  EXPECT_NEAR(zE, 40 / (kPerfectN - 40 * (kPerfectN - 1) / kPerfectR), 1e-12);
  ASSERT_GT(zE, 0);
  const snell::WavefrontFigures w =
      snell::wavefront_error(lens, beam(lens, 0, 10, 2), snell::gaussian_quadrature(6, 12));
  EXPECT_EQ(w.rays, 72);
  EXPECT_NEAR(w.reference_radius, kPerfectFocus - 40, 1e-12) << w;
  EXPECT_LE(w.rms_waves, kWaves) << w;
  EXPECT_LE(w.peak_to_valley_waves, kWaves) << w;
}

TEST(Wavefront, ConcentricSurfaceOffAxisIsTheAxialWavefrontRotated) {
  // A spherical surface (R = 30, into n = 1.5) with the stop at its centre of curvature C (a dummy
  // flat surface at z = 30 in the same glass): the entrance pupil is C itself (C images onto C),
  // the exit pupil too, and the system looks the same from every field, so a beam at angle a is
  // the axial beam turned by a about C. Its reference sphere is the axial one turned, when the image
  // plane passes through the turned image point: z = 30 + 60 cos a. The pupil points are on the
  // plane z = 30, so across the beam (px, py) stands at (px, py cos a): OPD_a(px, py) =
  // OPD_0(px, py cos a), ray for ray. The off-axis rays start on the launch plane at different
  // distances along the beam, n·py·(epd/2)·sin a (≈ 0.65 mm at the edge): this tests that term.
  // The two sides are traced through different operations: 1e-8 waves (6e-12 mm); measured 2.4e-11.
  constexpr double kWaves = 1e-8;
  const double n = kPerfectN, R = kPerfectR, a_deg = 10, a = a_deg * std::numbers::pi / 180;
  SequentialLens lens;
  lens.surfaces = {surface(1 / R, 0, R, n), surface(0, 0, 2 * R, n)};
  snell::WavefrontOptions axial, field;
  axial.z_image = R + 2 * R;
  field.z_image = R + 2 * R * std::cos(a);
  const auto pupil = snell::gaussian_quadrature(4, 10);
  std::vector<snell::PupilPoint> squeezed = pupil;
  for (snell::PupilPoint& p : squeezed) p.y *= std::cos(a);
  const snell::WavefrontFigures w0 = snell::wavefront_error(lens, beam(lens, 0, 10, 2), squeezed, axial);
  const snell::WavefrontFigures wa = snell::wavefront_error(lens, beam(lens, a_deg, 10, 2), pupil, field);
  EXPECT_NEAR(wa.reference_radius, 2 * R, 1e-12) << wa;
  EXPECT_NEAR(w0.reference_radius, 2 * R, 1e-12) << w0;
  ASSERT_EQ(w0.rays, 40);
  ASSERT_EQ(wa.rays, 40);
  double worst = 0;
  for (std::size_t i = 0; i < pupil.size(); ++i) {
    EXPECT_NEAR(wa.samples[i].opd_waves, w0.samples[i].opd_waves, kWaves) << pupil[i];
    worst = std::max(worst, std::fabs(wa.samples[i].opd_waves - w0.samples[i].opd_waves));
  }
  EXPECT_GT(w0.rms_waves, 0.1);  // a sphere, not the ellipsoid: real spherical aberration
  std::ostringstream worst_text;
  worst_text << worst;
  RecordProperty("worst_difference_waves", worst_text.str());
}

TEST(Wavefront, DefocusedPerfectWaveMatchesTheExactSphereDistance) {
  // A perfect spherical wave converging to F = (0, 0, 90), measured against the reference sphere
  // about I = F + δ ẑ through E = 0 (radius R = 90 + δ). A ray through F with unit direction d
  // meets that sphere at F − L d with |−δ ẑ − L d| = R: L = −δ d_z + √(R² − δ² (1 − d_z²)); its
  // path to the sphere is the common path to F minus n L, so OPD = n (L_chief − L), L_chief = R − δ.
  // Exact (not the ρ² defocus approximation). Same rounding argument as above: 1e-9 waves.
  constexpr double kWaves = 1e-9;
  const SequentialLens lens = perfect_surface();
  const auto pupil = snell::gaussian_quadrature(4, 8);
  for (double delta : {-0.5, 0.2}) {
    snell::WavefrontOptions o;
    o.z_image = kPerfectFocus + delta;
    const snell::WavefrontFigures w = snell::wavefront_error(lens, beam(lens, 0, 10), pupil, o);
    const double R = kPerfectFocus + delta, Lc = R - delta;
    ASSERT_EQ(w.samples.size(), pupil.size());
    for (const snell::OpdSample& s : w.samples) {
      const Vec3d d = snell::trace_real_ray(lens, kWavelength, {s.pupil.x * 5, s.pupil.y * 5, 0}, {0, 0, 1}, 0).direction;
      const double L = -delta * d.z + std::sqrt(R * R - delta * delta * (1 - d.z * d.z));
      const double want = kPerfectN * (Lc - L) / (kWavelength * 1e-3);
      EXPECT_NEAR(s.opd_waves, want, kWaves) << delta << " " << s.pupil;
    }
    // A real defocus: W020 ≈ n δ (h/f)²/2 ≈ 1.2e-3 mm (2 waves) at δ = −0.5 mm.
    EXPECT_GT(w.rms_waves, 0.1) << w;
  }
}

TEST(Wavefront, SphericalSingletAgainstSeidel) {
  // F/10 on axis, stop at surface 1, reference sphere about the paraxial focus: third order gives
  // OPD(ρ) = −W040 ρ⁴ (this OPD is minus Welford's W), W040 = S_I/8, whose RMS over the disc after
  // piston removal is |W040| √(1/5 − 1/9) = |W040| 2/(3√5). The real wavefront differs by the
  // higher orders (W060 ρ⁶ ∝ (h/f)² W040 ≈ 0.25 %, and the real pupil coordinate against the
  // paraxial one): measured 0.15 % apart (RMS and marginal OPD) at F/10. 2 % leaves 13× — tighter
  // than the ~10 % the brief allowed, which is what a lens at F/3 would need.
  constexpr double kSeidel = 0.02;
  const SequentialLens lens = singlet();
  const double epd = 10;
  const double W040 = seidel_spherical(lens, epd / 2) / 8 / (kWavelength * 1e-3);  // waves
  const snell::WavefrontFigures w =
      snell::wavefront_error(lens, beam(lens, 0, epd), snell::gaussian_quadrature(6, 12));
  const double rms_seidel = std::fabs(W040) * 2 / (3 * std::sqrt(5.0));
  EXPECT_NEAR(w.rms_waves, rms_seidel, kSeidel * rms_seidel) << w << " W040=" << W040;
  EXPECT_GT(std::fabs(W040), 0.3);  // ≈ 0.43 waves: a real aberration, not rounding
  // The marginal ray's OPD (a ray of its own) against −W040.
  const snell::WavefrontFigures m =
      snell::wavefront_error(lens, beam(lens, 0, epd), {{0, 1, 1}, {0, 0, 1}});
  EXPECT_NEAR(m.samples[0].opd_waves, -W040, kSeidel * std::fabs(W040)) << m.samples[0].opd_waves;
  EXPECT_EQ(m.samples[1].opd_waves, 0.0);  // the chief ray against itself
  // On axis the wavefront is symmetric: removing tilt removes nothing.
  snell::WavefrontOptions tilt;
  tilt.remove_tilt = true;
  const snell::WavefrontFigures t =
      snell::wavefront_error(lens, beam(lens, 0, epd), snell::gaussian_quadrature(6, 12), tilt);
  EXPECT_NEAR(t.rms_waves, w.rms_waves, 1e-9);
  EXPECT_NEAR(t.tilt_y_waves, 0, 1e-9);
}

TEST(Wavefront, TiltRemovalIsALeastSquaresFit) {
  // Off axis (3°) the singlet's wavefront has coma and astigmatism, and, about the chief ray's
  // image point, some tilt (the centroid is not on the chief ray). remove_tilt fits a + tx Px + ty Py
  // by weighted least squares: the RMS cannot grow, the x tilt vanishes by the y–z mirror
  // symmetry, and the residual's own fit finds no further tilt (orthogonality, checked below).
  const SequentialLens lens = singlet();
  const auto pupil = snell::gaussian_quadrature(6, 12);
  snell::WavefrontOptions tilt;
  tilt.remove_tilt = true;
  const snell::WavefrontFigures a = snell::wavefront_error(lens, beam(lens, 3, 10), pupil);
  const snell::WavefrontFigures b = snell::wavefront_error(lens, beam(lens, 3, 10), pupil, tilt);
  EXPECT_LE(b.rms_waves, a.rms_waves + 1e-12) << a << b;
  EXPECT_EQ(a.tilt_y_waves, 0.0);
  EXPECT_NE(b.tilt_y_waves, 0.0);
  EXPECT_NEAR(b.tilt_x_waves, 0, 1e-9);  // symmetric in x
  // Orthogonality of the residual e = W − a − tx Px − ty Py to Py (weighted): Σ w e Py ≈ 0.
  double s_e_py = 0, s_py2 = 0;
  for (const snell::OpdSample& s : b.samples) {
    const double e = s.opd_waves - b.piston_waves - b.tilt_x_waves * s.pupil.x - b.tilt_y_waves * s.pupil.y;
    s_e_py += s.pupil.weight * e * s.pupil.y, s_py2 += s.pupil.weight * s.pupil.y * s.pupil.y;
  }
  EXPECT_NEAR(s_e_py / s_py2, 0, 1e-9);
  std::ostringstream os;
  os << b;
  EXPECT_NE(os.str().find("reference_radius="), std::string::npos);
}

}  // namespace
