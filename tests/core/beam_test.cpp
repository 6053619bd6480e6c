// Beams (beam.hpp): objects at a finite distance, field heights, ray aiming and polychromatic
// spots, each against a closed form computed here — Newton's conjugate equation on paraxial()'s
// focal planes, the aplanatic points of a refracting sphere and its centre of curvature (stigmatic
// for every ray), the parallel-axis theorem for pooled spots, and the stop crossing that aiming
// promises.
#include <snell/core/beam.hpp>
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/medium.hpp>
#include <snell/core/sequential.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using snell::Beam;
using snell::BeamOptions;
using snell::Field;
using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;
using snell::Vec3d;

constexpr double kWavelength = 0.5875618;  // µm, the d line

SequentialSurface surface(double curvature, double thickness, const Medium& after) {
  SequentialSurface s;
  s.curvature = curvature, s.thickness = thickness, s.medium_after = after;
  return s;
}

// A thick biconvex N-BK7 singlet (f ≈ 49 mm) and an air gap to a flat dummy surface.
SequentialLens thick_singlet(double object_distance) {
  SequentialLens lens;
  lens.surfaces = {surface(1 / 50.0, 6, snell::material("N-BK7")),
                   surface(-1 / 50.0, 60, Medium::constant(1))};
  lens.object_distance = object_distance;
  return lens;
}

// Where a ray of `beam` crosses the stop surface (its point relative to the vertex).
Vec3d stop_crossing(const SequentialLens& lens, const Beam& beam, double px, double py) {
  const int stop = beam.options().stop_surface;
  SequentialLens before = lens;
  before.surfaces.resize(static_cast<std::size_t>(stop - 1));
  double z_stop = 0;
  for (int i = 0; i + 1 < stop; ++i) z_stop += lens.surfaces[static_cast<std::size_t>(i)].thickness;
  const auto launch = beam.ray(px, py);
  EXPECT_TRUE(launch.has_value());
  Vec3d p = launch->origin, d = launch->direction;
  if (stop > 1) {
    const snell::RealRay r = snell::trace_real_ray(before, kWavelength, p, d, z_stop);
    p = r.point, d = r.direction;
  }
  const auto hit = snell::intersect_surface(lens.surfaces[static_cast<std::size_t>(stop - 1)],
                                            {p.x, p.y, p.z - z_stop}, d);
  EXPECT_TRUE(hit.has_value());
  return hit->point;
}

// ---------------------------------------------------------------------------------------------
// Finite objects

TEST(FiniteObject, ParaxialImageObeysNewtonsEquation) {
  // Newton's form of the conjugate equation, in air on both sides: x x' = −f² with x = z_object −
  // z_front_focus and x' = z_image − z_rear_focus, and m = f/x (f the rear focal length, the EFL:
  // an object beyond the front focus, x < 0, gives an inverted image). It uses only paraxial()'s focal
  // planes, computed by other arithmetic than the conjugate trace: 1e-12 relative (a few
  // roundings of ~1e2 mm quantities, each ~1e-16, amplified by the 1/x at most ~20).
  for (double d : {30.0, 98.0, 250.0, 1e4, -40.0}) {
    const SequentialLens lens = thick_singlet(d);
    const snell::ParaxialFigures f = snell::paraxial(lens, kWavelength);
    const snell::ParaxialSystem sys = snell::paraxial_system(lens, kWavelength, 1, 10);
    const double x = -d - f.z_front_focus;
    const double x_image = -f.efl * f.efl / x;
    EXPECT_NEAR(sys.conjugates.z_image, f.z_image + x_image, 1e-12 * std::fabs(f.z_image + x_image)) << d;
    EXPECT_NEAR(sys.conjugates.magnification, f.efl / x, 1e-12 * std::fabs(f.efl / x)) << d;
    EXPECT_EQ(sys.conjugates.z_object, -d);
  }
  // At infinity the image is the rear focus, magnification 0.
  const snell::ParaxialSystem inf = snell::paraxial_system(thick_singlet(INFINITY), kWavelength, 1, 10);
  EXPECT_EQ(inf.conjugates.z_image, inf.figures.z_image);
  EXPECT_EQ(inf.conjugates.magnification, 0);
}

TEST(FiniteObject, AplanaticPointsOfASphereImageEveryRayPerfectly) {
  // A sphere of radius R into glass n: light converging on the point n R beyond the centre (a
  // virtual object, object_distance = −R (1 + n)) refracts onto the point R/n beyond the centre,
  // for every ray (the aplanatic points; Born & Wolf §4.2.3). Real rays at F/1.2: the RMS spot
  // about the point is rounding only. 1e-13 mm: ~30 roundings of 1e2 mm coordinates.
  const double R = 20, n = 1.5;
  SequentialLens lens;
  lens.surfaces = {surface(1 / R, 50, Medium::constant(n))};
  lens.object_distance = -R * (1 + n);
  const double z_point = R + R / n;
  const Beam beam(lens, kWavelength, Field::angle(0), 16);
  EXPECT_NEAR(beam.z_image(), z_point, 1e-12);  // the paraxial image is that point too
  const snell::SpotFigures s = snell::spot(lens, beam, snell::gaussian_quadrature(6, 12), z_point);
  EXPECT_EQ(s.rays, 72);
  EXPECT_LE(s.rms_centroid, 1e-13) << s;
  EXPECT_LE(s.max_chief, 1e-13) << s;
  // The marginal ray really converges steeply (this is not a paraxial test): its slope is ~0.16.
  const auto marginal = beam.ray(0, 1);
  ASSERT_TRUE(marginal);
  EXPECT_GT(std::fabs(marginal->direction.y), 0.15);
  EXPECT_LT(marginal->path, 0);  // the virtual object lies ahead: the origin is before it
}

TEST(FiniteObject, ObjectAtTheCentreOfCurvatureIsNotRefracted) {
  // Every ray from the centre of a spherical surface meets it normally and goes straight on: the
  // image is the centre itself (virtual), with no aberration, for any aperture. 1e-13 mm as above.
  const double R = 25;
  SequentialLens lens;
  lens.surfaces = {surface(-1 / R, 10, Medium::constant(1.7))};
  lens.object_distance = R;  // the centre is at z = −R, the object there
  const Beam beam(lens, kWavelength, Field::angle(0), 30);
  EXPECT_NEAR(beam.z_image(), -R, 1e-12);
  const snell::SpotFigures s = snell::spot(lens, beam, snell::with_unit_weights(snell::hexapolar(5)), -R);
  EXPECT_EQ(s.rays, 91);
  EXPECT_LE(s.max_centroid, 1e-13) << s;
}

TEST(FiniteObject, SmallObjectHeightsImageAtTheParaxialMagnification) {
  // The chief ray of a small object height h lands at m h (m the paraxial magnification) up to
  // third-order distortion, O(h³): at h = 1e-3 mm the relative difference is below 1e-8 (measured
  // ~1e-9; the real-ray rounding, 1e-16 mm / 1e-3 mm, is far below).
  const SequentialLens lens = thick_singlet(150);
  const double h = 1e-3;
  const Beam beam(lens, kWavelength, Field::object_height(h), 10);
  const double m = beam.paraxial().conjugates.magnification;
  ASSERT_LT(m, 0);  // a real, inverted image
  const snell::SpotFigures s = snell::spot(lens, beam, {{0, 0, 1}}, beam.z_image());
  EXPECT_NEAR(s.chief_y / (m * h), 1, 1e-8) << s;
  EXPECT_EQ(beam.object_point().y, h);
  EXPECT_EQ(beam.object_point().z, -150);
}

TEST(FiniteObject, AFieldAngleIsTheChiefRaysAngleThroughTheEntrancePupil) {
  // With the stop at surface 2 the entrance pupil is not at surface 1; the object point of a field
  // angle a is where the line through the pupil's centre at angle a meets the object plane, so the
  // beam's chief ray leaves the object point at exactly that angle (to rounding, 1e-15).
  const SequentialLens lens = thick_singlet(200);
  const double a_deg = 4, a = a_deg * std::numbers::pi / 180;
  const Beam beam(lens, kWavelength, Field::angle(a_deg), 10, {.stop_surface = 2});
  const double zE = beam.paraxial().pupils.z_entrance;
  EXPECT_NEAR(beam.object_point().y, std::tan(a) * (-200 - zE), 1e-12);
  const auto chief = beam.ray(0, 0);
  ASSERT_TRUE(chief);
  EXPECT_NEAR(chief->direction.y, std::sin(a), 1e-15);
  EXPECT_NEAR(chief->direction.z, std::cos(a), 1e-15);
  // The same object point given as a height launches the same rays.
  const Beam same(lens, kWavelength, Field::object_height(beam.object_point().y), 10, {.stop_surface = 2});
  const auto other = same.ray(0.3, -0.7), mine = beam.ray(0.3, -0.7);
  EXPECT_EQ(other->origin.y, mine->origin.y);
  EXPECT_EQ(other->direction.z, mine->direction.z);
}

// ---------------------------------------------------------------------------------------------
// Ray aiming

TEST(RayAiming, AimedRaysCrossTheStopWhereThePupilCoordinatesSay) {
  // Stop at surface 2 of a thick singlet, 15° off axis: the paraxial entrance pupil no longer maps
  // onto the real stop (pupil aberration), aiming makes it so. Aimed: every ray crosses the stop
  // surface at (Px, Py)·r_stop within the aiming tolerance, 1e-12 r_stop (plus the crossing's own
  // rounding, ~1e-16 of its ~10 mm coordinates). Not aimed: the chief ray misses the stop centre
  // by far more (the test of the test).
  const SequentialLens lens = thick_singlet(INFINITY);
  for (double field : {0.0, 15.0}) {
    const Beam aimed(lens, kWavelength, Field::angle(field), 20, {.stop_surface = 2, .aim = true});
    const double r_stop = aimed.paraxial().pupils.stop_semi_diameter;
    for (const snell::PupilPoint& p : snell::gaussian_quadrature(4, 8)) {
      const Vec3d c = stop_crossing(lens, aimed, p.x, p.y);
      EXPECT_NEAR(c.x, p.x * r_stop, 1.1e-12 * r_stop) << field << " " << p;
      EXPECT_NEAR(c.y, p.y * r_stop, 1.1e-12 * r_stop) << field << " " << p;
    }
    const Vec3d chief = stop_crossing(lens, aimed, 0, 0);
    EXPECT_LE(std::hypot(chief.x, chief.y), 1.1e-12 * r_stop) << field;
    if (field > 0) {
      const Beam plain(lens, kWavelength, Field::angle(field), 20, {.stop_surface = 2});
      const Vec3d miss = stop_crossing(lens, plain, 0, 0);
      EXPECT_GT(std::fabs(miss.y), 1e-4) << miss.y;
    }
  }
}

TEST(RayAiming, AFiniteObjectIsAimedToo) {
  const SequentialLens lens = thick_singlet(120);
  const Beam aimed(lens, kWavelength, Field::object_height(12), 20, {.stop_surface = 2, .aim = true});
  const double r_stop = aimed.paraxial().pupils.stop_semi_diameter;
  for (const snell::PupilPoint& p : snell::gaussian_quadrature(3, 6)) {
    const Vec3d c = stop_crossing(lens, aimed, p.x, p.y);
    EXPECT_NEAR(std::hypot(c.x - p.x * r_stop, c.y - p.y * r_stop), 0, 1.1e-12 * r_stop) << p;
    // Every ray still leaves the object point.
    const auto l = aimed.ray(p.x, p.y);
    const Vec3d back = l->origin + (-l->path) * l->direction;
    EXPECT_NEAR(back.y, 12, 1e-12);
    EXPECT_NEAR(back.z, -120, 1e-12);
  }
}

TEST(RayAiming, AtAFlatStopOnSurfaceOneAimingChangesNothing) {
  // The stop is the flat vertex plane itself, where the paraxial entrance pupil lies: the aimed
  // ray is the paraxial one to the aiming tolerance.
  SequentialLens lens;
  lens.surfaces = {surface(0, 2, Medium::constant(1)), surface(1 / 40.0, 5, Medium::constant(1.6)),
                   surface(0, 60, Medium::constant(1))};
  const Beam aimed(lens, kWavelength, Field::angle(10), 10, {.aim = true});
  const Beam plain(lens, kWavelength, Field::angle(10), 10);
  for (const snell::PupilPoint& p : snell::gaussian_quadrature(3, 6)) {
    const auto a = aimed.ray(p.x, p.y), b = plain.ray(p.x, p.y);
    EXPECT_NEAR(a->origin.x, b->origin.x, 1e-11) << p;
    EXPECT_NEAR(a->origin.y, b->origin.y, 1e-11) << p;
  }
}

// ---------------------------------------------------------------------------------------------
// Several wavelengths

TEST(Polychromatic, PooledSpotIsTheWeightedUnionOfTheMonochromaticOnes) {
  // By the parallel-axis theorem the pooled RMS² about the pooled centroid is
  //   Σ_b W_b (rms_b² + |c_b − c|²) / Σ_b W_b,  c = Σ W_b c_b / Σ W_b,
  // with W_b the beam's weight times its pupil weights. Computed from three monochromatic spots:
  // 1e-12 relative (different summation orders of the same squares).
  const SequentialLens lens = thick_singlet(INFINITY);
  const auto pupil = snell::gaussian_quadrature(5, 12);
  const double waves[] = {0.5875618, 0.4861327, 0.6562725}, weights[] = {2, 1, 1};
  std::vector<Beam> beams;
  for (int i = 0; i < 3; ++i)
    beams.emplace_back(lens, waves[i], Field::angle(5), 12, BeamOptions{.weight = weights[i]});
  const double z = beams[0].z_image();
  const snell::SpotFigures all = snell::spot(lens, beams, pupil, z);
  double W = 0, cx = 0, cy = 0;
  std::vector<snell::SpotFigures> one;
  for (int i = 0; i < 3; ++i) {
    one.push_back(snell::spot(lens, beams[static_cast<std::size_t>(i)], pupil, z));
    W += weights[i], cx += weights[i] * one.back().centroid_x, cy += weights[i] * one.back().centroid_y;
  }
  cx /= W, cy /= W;
  double rms2 = 0;
  for (int i = 0; i < 3; ++i) {
    const snell::SpotFigures& s = one[static_cast<std::size_t>(i)];
    rms2 += weights[i] * (s.rms_centroid * s.rms_centroid + (s.centroid_x - cx) * (s.centroid_x - cx) +
                          (s.centroid_y - cy) * (s.centroid_y - cy));
  }
  EXPECT_EQ(all.rays, 3 * one[0].rays);
  EXPECT_NEAR(all.centroid_y, cy, 1e-12 * std::fabs(cy));
  EXPECT_NEAR(all.rms_centroid, std::sqrt(rms2 / W), 1e-12 * all.rms_centroid);
  EXPECT_EQ(all.chief_y, one[0].chief_y);  // the primary's chief ray
  EXPECT_GT(all.rms_centroid, one[0].rms_centroid);  // colour adds blur to this singlet
  // The polychromatic best focus is the pooled closed form, and beats every nearby plane.
  const snell::BestFocus b = snell::best_focus(lens, beams, pupil);
  for (double dz : {-0.01, 0.01})
    EXPECT_GT(snell::spot(lens, beams, pupil, b.z + dz).rms_centroid, b.rms);
  EXPECT_NEAR(snell::spot(lens, beams, pupil, b.z).rms_centroid, b.rms, 1e-12 * b.rms);
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(BeamInput, WhatCannotBeLaunchedIsRefusedByName) {
  const SequentialLens at_infinity = thick_singlet(INFINITY), finite = thick_singlet(100);
  EXPECT_THROW(Beam(at_infinity, kWavelength, Field::object_height(1), 10), snell::InvalidInput);
  EXPECT_THROW(Beam(at_infinity, kWavelength, Field::angle(90), 10), snell::InvalidInput);
  EXPECT_THROW(Beam(finite, kWavelength, Field::angle(NAN), 10), snell::InvalidInput);
  EXPECT_THROW(Beam(finite, kWavelength, Field::angle(0), 10, {.weight = -1}), snell::InvalidInput);
  EXPECT_THROW(Beam(finite, kWavelength, Field::angle(0), 0), snell::InvalidInput);
  EXPECT_THROW(Beam(finite, kWavelength, Field::angle(0), 10, {.stop_surface = 3}), snell::InvalidInput);
  SequentialLens on_pupil = thick_singlet(0);  // the object on surface 1, the entrance pupil too
  EXPECT_THROW(Beam(on_pupil, kWavelength, Field::angle(0), 10), snell::InvalidInput);
  const Beam ok(finite, kWavelength, Field::angle(1), 10);
  EXPECT_THROW(static_cast<void>(ok.ray(NAN, 0)), snell::InvalidInput);
  EXPECT_THROW(snell::spot(finite, std::span<const Beam>(), snell::gaussian_quadrature(2, 4), 0),
               snell::InvalidInput);
  try {
    Beam(at_infinity, kWavelength, Field::object_height(3), 10);
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("object height 3 mm"), std::string::npos) << e.what();
  }
}

}  // namespace
