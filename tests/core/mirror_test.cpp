// Mirrors in the sequential model (SequentialSurface::mirror, sequential.hpp): each against a
// closed form or exact geometry computed here, independently of sequential.cpp. Conventions
// (Zemax's): after a mirror light travels towards −z and the thicknesses are negative; a concave
// mirror facing light along +z has c < 0 (centre of curvature at smaller z) and EFL = −R/2 > 0.
#include <snell/core/beam.hpp>
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/real_ray.hpp>
#include <snell/core/sequential.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using snell::Medium;
using snell::RayFate;
using snell::SequentialLens;
using snell::SequentialSurface;
using snell::Vec3d;

constexpr double kWavelength = 0.5875618;  // µm; constant media ignore it

SequentialSurface surface(double curvature, double conic, double thickness, Medium after,
                          bool mirror = false) {
  SequentialSurface s;
  s.curvature = curvature, s.conic = conic, s.thickness = thickness;
  s.medium_after = std::move(after);
  s.mirror = mirror;
  return s;
}
SequentialSurface mirror(double curvature, double conic, double thickness,
                         Medium in = Medium::constant(1)) {
  return surface(curvature, conic, thickness, std::move(in), true);
}

// A concave mirror of radius R = −200 mm (centre at z = −200), focal length 100 mm.
constexpr double kRadius = -200, kFocal = -kRadius / 2;

// ---------------------------------------------------------------------------------------------
// Paraxial figures

TEST(MirrorParaxial, ConcaveMirrorHasEflMinusRHalf) {
  SequentialLens lens;
  lens.surfaces = {mirror(1 / kRadius, 0, -kFocal, Medium::constant(1))};
  const snell::ParaxialFigures f = snell::paraxial(lens, kWavelength);
  // EFL = 1/φ, φ = c (n′ − n) = −2c with n′ = −1: −R/2 = 100, positive for a concave mirror.
  EXPECT_NEAR(f.efl, kFocal, 1e-13 * kFocal) << f;
  // The focus lies R/2 before the vertex, at z = −100: bfl is signed along z.
  EXPECT_NEAR(f.bfl, -kFocal, 1e-13 * kFocal);
  EXPECT_NEAR(f.z_image, -kFocal, 1e-13 * kFocal);
  // Front and rear foci coincide; both principal planes lie on the vertex.
  EXPECT_NEAR(f.ffl, kFocal, 1e-13 * kFocal);
  EXPECT_NEAR(f.z_front_focus, -kFocal, 1e-13 * kFocal);
  EXPECT_NEAR(f.z_front_principal, 0, 1e-13 * kFocal);
  EXPECT_NEAR(f.z_rear_principal, 0, 1e-13 * kFocal);
  // Petzval Σ φ/(n n′) = φ/(1·(−1)) = −1/f.
  EXPECT_NEAR(f.petzval_sum, -1 / kFocal, 1e-15);

  // A convex mirror (R = +200): EFL −100, the virtual focus 100 mm behind it, at z = +100.
  lens.surfaces[0].curvature = -1 / kRadius;
  const snell::ParaxialFigures g = snell::paraxial(lens, kWavelength);
  EXPECT_NEAR(g.efl, -kFocal, 1e-13 * kFocal) << g;
  EXPECT_NEAR(g.z_image, kFocal, 1e-13 * kFocal);
}

TEST(MirrorParaxial, FocusDoesNotDependOnTheMedium) {
  // In water (n = 1.333) the mirror's power is −2 n c, so EFL = R/(−2n), but the focus is where
  // the rays meet, R/2 before the vertex, whatever the medium.
  constexpr double n = 1.333;
  SequentialLens lens;
  lens.object_medium = Medium::constant(n);
  lens.surfaces = {mirror(1 / kRadius, 0, -kFocal, Medium::constant(n))};
  const snell::ParaxialFigures f = snell::paraxial(lens, kWavelength);
  EXPECT_NEAR(f.efl, kFocal / n, 1e-13 * kFocal) << f;
  EXPECT_NEAR(f.z_image, -kFocal, 1e-13 * kFocal);
}

TEST(MirrorParaxial, PlaneMirrorImagesAnObjectBehindIt) {
  // A plane mirror is afocal; an object 50 mm before it images 50 mm behind it, erect, m = +1.
  SequentialLens lens;
  lens.surfaces = {mirror(0, 0, -50)};
  EXPECT_THROW((void)snell::paraxial(lens, kWavelength), snell::InvalidInput);
  lens.object_distance = 50;
  const snell::ParaxialSystem sys = snell::paraxial_system(lens, kWavelength, 1, 10);
  EXPECT_TRUE(sys.afocal);
  EXPECT_DOUBLE_EQ(sys.conjugates.z_image, 50);
  EXPECT_DOUBLE_EQ(sys.conjugates.magnification, 1);
}

// The paraxial figures of a mirror system against real rays close to the axis: the marginal ray
// at h = 1e-4 mm crosses the axis at the paraxial focus (to the third-order shift ~h²/f ~ 1e-10
// mm) and its final slope gives φ = −n′u′/h, n′ = ±n the signed final index.
void expect_paraxial_matches_near_axis_rays(const SequentialLens& lens) {
  const snell::ParaxialFigures f = snell::paraxial(lens, kWavelength);
  const double h = 1e-4;
  const snell::RealRay r = snell::trace_real_ray(lens, kWavelength, {0, h, -1}, {0, 0, 1}, f.z_image);
  ASSERT_EQ(r.fate, RayFate::arrived);
  const int sign = snell::final_direction_sign(lens);
  EXPECT_EQ(sign * r.direction.z > 0, true);
  EXPECT_NEAR(r.point.y, 0, 1e-9 * h) << "paraxial focus " << f.z_image;
  const double n_final = sign * lens.surfaces.back().medium_after.index(kWavelength);
  const double efl_real = -h / (n_final * (r.direction.y / r.direction.z));
  EXPECT_NEAR(efl_real, f.efl, 1e-8 * std::fabs(f.efl)) << f;
}

TEST(MirrorParaxial, CassegrainAndManginMatchNearAxisRays) {
  // Cassegrain: primary R1 = −400 at z = 0, secondary (convex to the light, c < 0 too) 150 mm in
  // front of it, the image 200 mm behind the secondary, back beyond the primary (z = +50).
  SequentialLens cassegrain;
  cassegrain.surfaces = {mirror(-1 / 400.0, -1, -150), mirror(-1 / 133.33333333333334, -2.5, 200)};
  expect_paraxial_matches_near_axis_rays(cassegrain);
  EXPECT_EQ(snell::final_direction_sign(cassegrain), 1);
  // The mirror equation for the secondary: virtual object 50 mm beyond it, image 200 mm before
  // it: 1/s′ + 1/s = 2/R with R = 133.33 (convex); the image lies at z = −150 + 200 = +50.
  EXPECT_NEAR(snell::paraxial(cassegrain, kWavelength).z_image, 50, 1e-9);
  // System EFL: f1 = 200 times the secondary's magnification 200/50 = 4.
  EXPECT_NEAR(snell::paraxial(cassegrain, kWavelength).efl, 800, 1e-9);

  // Mangin mirror: a meniscus of glass silvered on its back; the light crosses the glass twice.
  SequentialLens mangin;
  const Medium glass = Medium::constant(1.5);
  mangin.surfaces = {surface(-1 / 300.0, 0, 5, glass), mirror(-1 / 250.0, 0, -5, glass),
                     surface(-1 / 300.0, 0, -100, Medium())};
  expect_paraxial_matches_near_axis_rays(mangin);
  EXPECT_EQ(snell::final_direction_sign(mangin), -1);
}

// ---------------------------------------------------------------------------------------------
// Real rays

TEST(MirrorRealRay, ParaboloidImagesAnAxialBeamPerfectly) {
  // K = −1 with focus f = R/2: every ray parallel to the axis passes exactly through the focus.
  // F/2: EPD = f/2 = 50 mm. RMS spot ≤ 1e-12·f (the rounding of ~100 mm paths is ~1e-14 mm).
  SequentialLens lens;
  lens.surfaces = {mirror(1 / kRadius, -1, -kFocal)};
  const snell::Beam beam(lens, kWavelength, snell::Field::angle(0), kFocal / 2);
  EXPECT_NEAR(beam.z_image(), -kFocal, 1e-12);
  const auto pupil = snell::square_grid(41);
  const snell::SpotFigures s = snell::spot(lens, beam, pupil, -kFocal);
  EXPECT_EQ(s.rays, static_cast<int>(pupil.size()));
  EXPECT_LE(s.rms_centroid, 1e-12 * kFocal) << s;
  EXPECT_LE(s.max_chief, 1e-12 * kFocal) << s;
  std::cout << "paraboloid F/2: " << s.rays << " rays, RMS " << s.rms_centroid << " mm, max "
            << s.max_chief << " mm\n";
  // Each ray on its own: through the focus, leaving towards −z.
  for (const snell::PupilPoint& p : pupil) {
    const Vec3d o{p.x * 25, p.y * 25, 0};
    const snell::RealRay r = snell::trace_real_ray(lens, kWavelength, o, {0, 0, 1}, -kFocal);
    ASSERT_EQ(r.fate, RayFate::arrived);
    EXPECT_LT(r.direction.z, 0);
    EXPECT_LE(std::hypot(r.point.x, r.point.y), 1e-12 * kFocal);
    // It met the mirror on its sag z = c r²/2 (a paraboloid's sag is exact in that form).
    const double rho = o.x * o.x + o.y * o.y;
    EXPECT_NEAR(r.last_surface_point.z, rho / (2 * kRadius), 1e-13 * kFocal);
  }
  // The wavefront is a perfect sphere about the focus: OPD ≤ 1e-9 waves (paths of ~100 mm round
  // at ~1e-14 mm, ~2e-11 waves).
  const snell::WavefrontFigures w = snell::wavefront_error(lens, beam, snell::gaussian_quadrature(6, 12));
  EXPECT_EQ(w.rays, 72);
  EXPECT_LE(w.rms_waves, 1e-9);
  EXPECT_LE(w.peak_to_valley_waves, 1e-9);
  std::cout << "paraboloid F/2 wavefront: RMS " << w.rms_waves << ", P-V " << w.peak_to_valley_waves
            << " waves\n";
  // best_focus finds the focus.
  const snell::BestFocus b = snell::best_focus(lens, beam, pupil);
  EXPECT_NEAR(b.z, -kFocal, 1e-9);
}

TEST(MirrorRealRay, SphericalMirrorAberrationIsTheExactGeometry) {
  // A ray parallel to the axis at height h meets the sphere (centre C at z = R = −200, radius
  // ρ = 200) at angle of incidence θ, sin θ = h/ρ, and after reflection crosses the axis at
  // ρ/(2 cos θ) from C (the isosceles triangle C, hit point, crossing: the two angles at the
  // hit point and C are both θ). Longitudinal SA from the paraxial focus ρ/2: ρ/2 (1/cos θ − 1)
  // ≈ h²/(4ρ) towards the mirror.
  SequentialLens lens;
  lens.surfaces = {mirror(1 / kRadius, 0, -kFocal)};
  const double rho = -kRadius;
  for (double h : {0.5, 5.0, 20.0, 40.0, 70.0, 100.0, 150.0}) {
    const snell::RealRay r = snell::trace_real_ray(lens, kWavelength, {0, h, 0}, {0, 0, 1}, -kFocal);
    ASSERT_EQ(r.fate, RayFate::arrived);
    const double z_cross = r.point.z - r.point.y * r.direction.z / r.direction.y;
    const double cos_theta = std::sqrt(1 - (h / rho) * (h / rho));
    const double want = kRadius + rho / (2 * cos_theta);
    EXPECT_NEAR(z_cross, want, 1e-12 * rho) << "h = " << h;
    // The hit point on the sphere's near sheet: z = −ρ + √(ρ² − h²) measured from C, i.e.
    // ρ(cos θ − 1) from the vertex.
    EXPECT_NEAR(r.last_surface_point.z, rho * (cos_theta - 1), 1e-12 * rho);
    if (h <= 5) {
      // Third order: LSA = h²/(4ρ).
      EXPECT_NEAR(z_cross - (-kFocal), h * h / (4 * rho), 1e-3 * h * h / (4 * rho));
    }
  }
}

TEST(MirrorRealRay, SphericalMirrorWavefrontIsSeidelW040) {
  // The spherical mirror (stop on it, object at infinity) departs from the paraboloid of the same
  // vertex curvature by its r⁴/(8ρ³) sag term; reflection doubles it, so Welford's W040 = S_I/8 =
  // h⁴/(4ρ³) (S_I = 2h⁴/ρ³). This OPD is minus Welford's W (docs/LENSES.md): under-corrected, the
  // rim ray has OPD −W040 against the chief ray on the paraxial image plane, and the RMS after
  // piston removal is |W040|·2/(3√5). At F/10 (h = 10, ρ = 200): W040 = 3.1e-4 mm ≈ 0.53 waves;
  // the higher orders are ~(h/ρ)² ≈ 2.5e-3 relative of it (measured: the rim 1.3e-3, the RMS
  // 1.2e-3 below the third order), so 5e-3 tolerances.
  SequentialLens lens;
  lens.surfaces = {mirror(1 / kRadius, 0, -kFocal)};
  const double h = 10, rho = -kRadius;
  const snell::Beam beam(lens, kWavelength, snell::Field::angle(0), 2 * h);
  const double w040 = h * h * h * h / (4 * rho * rho * rho) / (kWavelength * 1e-3);  // waves
  std::vector<snell::PupilPoint> pupil = snell::gaussian_quadrature(8, 12);
  const snell::WavefrontFigures w = snell::wavefront_error(lens, beam, pupil);
  EXPECT_NEAR(w.rms_waves, w040 * 2 / (3 * std::sqrt(5.0)), 5e-3 * w040 * 2 / (3 * std::sqrt(5.0))) << w;
  const snell::WavefrontFigures rim = snell::wavefront_error(lens, beam, {{0, 1, 1}, {0, 0, 1}});
  ASSERT_TRUE(rim.samples[0].arrived);
  EXPECT_NEAR(rim.samples[0].opd_waves, -w040, 5e-3 * w040) << rim;
  std::cout << "spherical mirror F/10: W040 " << w040 << " waves; rim OPD " << rim.samples[0].opd_waves
            << ", RMS " << w.rms_waves << " (Seidel " << w040 * 2 / (3 * std::sqrt(5.0)) << ")\n";
}

TEST(MirrorRealRay, RaysTowardsMinusZMeetTheVertexSheet) {
  // After a mirror rays travel towards −z. A line meets a sphere twice; the root is the one on
  // the sheet through the vertex whichever way it travels, also from beyond the centre of
  // curvature, where the root continuous with the vertex plane's is the far sheet's. Sphere c > 0
  // (centre at z = R = 50), rays from z = 3R going −z, on and off the axis, and from z = −R going
  // −z (the vertex sheet behind them: a virtual segment, t < 0).
  const SequentialSurface s = surface(1 / 50.0, 0, 0, Medium());
  const double R = 50;
  for (const double y : {0.0, 10.0, -30.0}) {
    for (const double z0 : {3 * R, -R, 0.5 * R}) {
      const Vec3d p{0, y, z0}, d{0, 0, -1};
      const auto hit = snell::intersect_surface(s, p, d);
      ASSERT_TRUE(hit.has_value());
      const double want_z = R - std::sqrt(R * R - y * y);  // the near (vertex) sheet
      EXPECT_NEAR(hit->point.z, want_z, 1e-13 * R) << "y " << y << ", from z " << z0;
      EXPECT_NEAR(hit->t, z0 - want_z, 1e-13 * R);
    }
  }
  // A skew ray towards −z: the hit lies on the sphere's vertex sheet.
  const Vec3d p{3, -4, 2 * R}, d = snell::normalized(Vec3d{0.1, 0.2, -1});
  const auto hit = snell::intersect_surface(s, p, d);
  ASSERT_TRUE(hit.has_value());
  const double r2 = hit->point.x * hit->point.x + hit->point.y * hit->point.y;
  EXPECT_NEAR(hit->point.z, snell::sag(s, std::sqrt(r2)), 1e-13 * R);
  EXPECT_LT(hit->point.z, R);
}

TEST(MirrorRealRay, PlaneMirrorReversesTheZComponent) {
  SequentialLens lens;
  lens.surfaces = {mirror(0, 0, -50)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d o{10 * u(rng), 10 * u(rng), -10};
    const Vec3d d = snell::normalized(Vec3d{0.5 * u(rng), 0.5 * u(rng), 1});
    const snell::RealRay r = snell::trace_real_ray(lens, kWavelength, o, d, -50);
    ASSERT_EQ(r.fate, RayFate::arrived);
    // The certified reflect: each component within 2⁻⁵³ of the exact d̂ − 2(d̂·ẑ)ẑ, d̂ the trace's
    // own normalisation of d (an ulp from d): 2.5e-16 is about 2 ulps of 1.
    EXPECT_NEAR(r.direction.x, d.x, 2.5e-16);
    EXPECT_NEAR(r.direction.y, d.y, 2.5e-16);
    EXPECT_NEAR(r.direction.z, -d.z, 2.5e-16);
    // Unfolded: the point on z = −50 is where the straight ray would be at z = +50, mirrored.
    const double t = (50 - o.z) / d.z;
    EXPECT_NEAR(r.point.x, o.x + t * d.x, 1e-13);
    EXPECT_NEAR(r.point.y, o.y + t * d.y, 1e-13);
    EXPECT_EQ(r.point.z, -50);
    EXPECT_NEAR(r.optical_path, 10 / d.z, 1e-13);  // to the mirror
  }
}

TEST(MirrorRealRay, BatchTraceIsTheSingleTraceBitForBit) {
  // Random rays through a Cassegrain with an aspheric secondary and a Mangin mirror: mirrors are
  // reflected ray by ray inside trace_real_rays, refractions in the batch kernel, and every
  // result equals trace_real_ray's.
  SequentialLens cassegrain;
  cassegrain.surfaces = {mirror(-1 / 400.0, -1, -150), mirror(-1 / 133.33333333333334, -2.5, 200)};
  cassegrain.surfaces[1].aspheric = {1e-8};
  cassegrain.surfaces[1].semi_diameter = 15;
  SequentialLens mangin;
  const Medium glass = Medium::constant(1.5);
  mangin.surfaces = {surface(-1 / 300.0, 0, 5, glass), mirror(-1 / 250.0, 0, -5, glass),
                     surface(-1 / 300.0, 0, -100, Medium())};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> h(-80, 80), slope(-0.05, 0.05);
  for (const SequentialLens* lens : {&cassegrain, &mangin}) {
    std::vector<Vec3d> origins, directions;
    for (int i = 0; i < 1000; ++i) {
      origins.push_back({h(rng), h(rng), -1});
      directions.push_back({slope(rng), slope(rng), 1});
    }
    const double z = lens == &cassegrain ? 50 : -100;
    std::vector<snell::RealRay> batch;
    snell::trace_real_rays(*lens, kWavelength, origins, directions, z, batch);
    int arrived = 0, stopped = 0;
    for (std::size_t i = 0; i < origins.size(); ++i) {
      const snell::RealRay one = snell::trace_real_ray(*lens, kWavelength, origins[i], directions[i], z);
      ASSERT_EQ(batch[i].fate, one.fate);
      ASSERT_EQ(batch[i].surface, one.surface);
      if (one.fate != RayFate::arrived) {
        ++stopped;
        continue;
      }
      ++arrived;
      EXPECT_EQ(batch[i].point, one.point);
      EXPECT_EQ(batch[i].direction, one.direction);
      EXPECT_EQ(batch[i].optical_path, one.optical_path);
    }
    EXPECT_GT(arrived, 100);
    if (lens == &cassegrain) {
      EXPECT_GT(stopped, 100);  // vignetted by the secondary
    }
  }
}

TEST(MirrorRealRay, AMirrorMustReflectIntoTheMediumBeforeIt) {
  // A mirror whose medium_after is glass while the light arrives in air: every trace refuses it,
  // naming the surface.
  SequentialLens lens;
  lens.surfaces = {surface(0, 0, 10, Medium::constant(1.5)), mirror(1 / kRadius, 0, -10, Medium::constant(1.6))};
  const auto expect_names_surface_2 = [](auto&& call) {
    try {
      call();
      ADD_FAILURE() << "no InvalidInput";
    } catch (const snell::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("surface 2 is a mirror"), std::string::npos) << e.what();
    }
  };
  expect_names_surface_2([&] { (void)snell::paraxial(lens, kWavelength); });
  expect_names_surface_2([&] { (void)snell::trace_real_ray(lens, kWavelength, {0, 1, 0}, {0, 0, 1}, 0); });
  expect_names_surface_2([&] {
    std::vector<snell::RealRay> out;
    const std::vector<Vec3d> o{{0, 1, 0}}, d{{0, 0, 1}};
    snell::trace_real_rays(lens, kWavelength, o, d, 0, out);
  });
  expect_names_surface_2([&] { (void)snell::conic_surfaces(lens, kWavelength); });
  // The right medium is accepted.
  lens.surfaces[1].medium_after = Medium::constant(1.5);
  EXPECT_NO_THROW((void)snell::paraxial(lens, kWavelength));
}

TEST(MirrorRealRay, RayAimingThroughAMirrorFindsTheStop) {
  // A stop on the secondary of the Cassegrain (behind a mirror): aimed rays cross it at
  // (Px, Py)·r_stop, as for refracting lenses (beam_test's tolerance, 1.1e-12 r_stop).
  SequentialLens lens;
  lens.surfaces = {mirror(-1 / 400.0, -1, -150), mirror(-1 / 133.33333333333334, -2.5, 200)};
  snell::BeamOptions options;
  options.stop_surface = 2;
  options.aim = true;
  const snell::Beam beam(lens, kWavelength, snell::Field::angle(0.3), 100, options);
  const double r_stop = beam.paraxial().pupils.stop_semi_diameter;
  EXPECT_GT(r_stop, 0);
  SequentialLens to_stop;
  to_stop.surfaces = {lens.surfaces[0]};
  for (const auto& [px, py] : {std::pair{0.0, 0.0}, {0.7, 0.0}, {0.0, -0.9}, {0.5, 0.5}}) {
    const auto ray = beam.ray(px, py);
    ASSERT_TRUE(ray.has_value());
    const snell::RealRay r = snell::trace_real_ray(to_stop, kWavelength, ray->origin, ray->direction, -150);
    ASSERT_EQ(r.fate, RayFate::arrived);
    const auto hit = snell::intersect_surface(lens.surfaces[1], {r.point.x, r.point.y, 0}, r.direction);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->point.x, px * r_stop, 1.1e-12 * r_stop);
    EXPECT_NEAR(hit->point.y, py * r_stop, 1.1e-12 * r_stop);
  }
}

}  // namespace
