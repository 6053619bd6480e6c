// Sequential lenses (sequential.hpp): even aspheres, pupil sampling and the paraxial extras,
// each against a closed form computed here, independently of sequential.cpp (in long double
// where the closed form itself would otherwise round as much as the code under test).
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace {

using snell::Medium;
using snell::SequentialLens;
using snell::SequentialSurface;
using snell::Vec3d;
using LD = long double;

constexpr double kWavelength = 0.5875618;  // µm; constant media ignore it

SequentialSurface surface(double curvature, double conic, double thickness, double n_after,
                          std::vector<double> aspheric = {}) {
  SequentialSurface s;
  s.curvature = curvature, s.conic = conic, s.thickness = thickness;
  s.medium_after = Medium::constant(n_after);
  s.aspheric = std::move(aspheric);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Even aspheres

// The series 1 − √(1 − x) = Σ_{j≥1} C_j x^j, C_1 = 1/2, C_{j+1} = C_j (2j − 1)/(2j + 2): a
// sphere's sag is (1/c) Σ C_j (c² r²)^j, so A_{2j} = C_j c^(2j−1) reproduces it term by term.
std::vector<long double> sqrt_series(int terms) {
  std::vector<long double> C{0.5L};
  for (int j = 1; j < terms; ++j) C.push_back(C.back() * (2.0L * j - 1) / (2.0L * j + 2));
  return C;
}

TEST(Asphere, TinyA4IsContinuousWithTheConic) {
  // A4 = 1e-22 moves the sag by ≤ 1e-22 · 10⁴ = 1e-18 mm, below the rounding of z (~1e-16 mm):
  // the Newton path must land on the conic's closed-form root to rounding. 1e-14 mm is ~50 ulps
  // of the ~10 mm coordinates: the conic root and Newton's stopping point are both within a few
  // e_f/|f'| ≈ 1e-15 mm of the exact root.
  constexpr double kPoint = 1e-14, kNormal = 1e-14;
  const SequentialSurface conic = surface(1.0 / 50, -0.6, 5, 1.5);
  SequentialSurface tiny = conic;
  tiny.aspheric = {1e-22};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> h(-10, 10), slope(-0.2, 0.2);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d p{h(rng), h(rng), -3}, d = snell::normalized(Vec3d{slope(rng), slope(rng), 1});
    const auto a = snell::intersect_surface(conic, p, d), b = snell::intersect_surface(tiny, p, d);
    ASSERT_TRUE(a && b) << i;
    EXPECT_EQ(a->iterations, 0);
    EXPECT_LE(b->iterations, 2) << *b;  // the conic's root already satisfies the test
    EXPECT_NEAR(a->point.x, b->point.x, kPoint);
    EXPECT_NEAR(a->point.y, b->point.y, kPoint);
    EXPECT_NEAR(a->point.z, b->point.z, kPoint);
    const Vec3d na = snell::normalized(a->normal), nb = snell::normalized(b->normal);
    EXPECT_NEAR(na.x, nb.x, kNormal);
    EXPECT_NEAR(na.y, nb.y, kNormal);
    EXPECT_NEAR(na.z, nb.z, kNormal);
  }
}

TEST(Asphere, SmallA4MovesTheHitByTheFirstOrderShift) {
  // f_A(t) = f_conic(t) − A4 ρ², so the root moves by Δt = A4 ρ²/f'(t0) + O(A4²): with
  // A4 ρ² ≈ 1e-8 mm the second-order term is ~1e-8 relative; 1e-6 leaves a margin of 100.
  constexpr double kRelative = 1e-6;
  const SequentialSurface conic = surface(1.0 / 40, 0.3, 5, 1.5);
  SequentialSurface a4 = conic;
  a4.aspheric = {1e-12};
  const Vec3d p{0.5, 6, -2}, d = snell::normalized(Vec3d{0.01, -0.05, 1});
  const auto a = snell::intersect_surface(conic, p, d), b = snell::intersect_surface(a4, p, d);
  ASSERT_TRUE(a && b);
  const LD x = a->point.x, y = a->point.y, rho = x * x + y * y;
  const LD c = 1.0L / 40, kk = 1.3L, root = std::sqrt(1 - kk * c * c * rho);
  const LD fp = d.z - c / (2 * root) * 2 * (x * d.x + y * d.y);
  const LD dt = 1e-12L * rho * rho / fp;
  EXPECT_NEAR(b->t - a->t, static_cast<double>(dt), kRelative * std::fabs(static_cast<double>(dt)));
}

TEST(Asphere, PureA4PlateAtNormalIncidenceMatchesSnellInClosedForm) {
  // Surface 1 is z = A4 r⁴ (air → n = 1.5), surface 2 the plane z = 5 (→ air). A ray along +z at
  // height h meets z = A4 h⁴ where the surface's slope is g = 4 A4 h³: incidence α = atan g,
  // refraction sin β = sin α / n, then the ray leaves the plane at sin γ' = n sin(α − β).
  // Tolerances: the hit's z to 4 ulps (Newton stops at the rounding of f); directions to 1e-15
  // (the certified kernel is correct to 2⁻⁵³, the closed form in long double); the image point
  // after 10 mm of travel to 1e-13 mm (the direction's 1e-16 times ~10 mm, with margin).
  constexpr double kDirection = 1e-15, kImage = 1e-13;
  const double a4 = 1e-4, n = 1.5;
  SequentialLens lens;
  lens.surfaces = {surface(0, 0, 5, n, {a4}), surface(0, 0, 5, 1)};
  for (double h : {0.5, 1.0, 2.0, 3.0, 4.0}) {
    const auto hit = snell::intersect_surface(lens.surfaces[0], {0, h, -1}, {0, 0, 1});
    ASSERT_TRUE(hit);
    // The hit's z is p_z + t d_z with p_z = −1: only as precise as that sum's rounding, 2u·(1 + t).
    EXPECT_NEAR(hit->point.z, a4 * h * h * h * h, 2 * std::numeric_limits<double>::epsilon() * (2 + a4 * h * h * h * h));
    EXPECT_LE(hit->iterations, 2) << *hit;  // f is linear in t along the axis: one step, one check
    const snell::RealRay ray = snell::trace_real_ray(lens, kWavelength, {0, h, -1}, {0, 0, 1}, 10);
    ASSERT_EQ(ray.fate, snell::RayFate::arrived);
    const LD hl = h, g = 4 * 1e-4L * hl * hl * hl, alpha = std::atan(g);
    const LD beta = std::asin(std::sin(alpha) / 1.5L), gamma = alpha - beta;
    const LD gamma_out = std::asin(1.5L * std::sin(gamma));
    EXPECT_NEAR(ray.direction.x, 0, kDirection);
    EXPECT_NEAR(ray.direction.y, static_cast<double>(-std::sin(gamma_out)), kDirection) << h;
    EXPECT_NEAR(ray.direction.z, static_cast<double>(std::cos(gamma_out)), kDirection) << h;
    const LD z_hit = 1e-4L * hl * hl * hl * hl;
    const LD y_plane = hl - (5 - z_hit) * std::tan(gamma);
    const LD y_image = y_plane - 5 * std::tan(gamma_out);
    EXPECT_NEAR(ray.point.y, static_cast<double>(y_image), kImage) << h;
    EXPECT_DOUBLE_EQ(ray.point.z, 10);
  }
}

TEST(Asphere, ParaboloidPlusA4EqualsTheConicToFourthOrder) {
  // The conic's sag is c ρ/2 + (1 + k) c³ ρ²/8 + (1 + k)² c⁵ ρ³/16 + (5/128)(1 + k)³ c⁷ ρ⁴ + …
  // (ρ = r²), so the paraboloid (k = −1) with A4 = (1 + k) c³/8 differs from it by the r⁶ term,
  // with a relative remainder below (5/8)(1 + k) c² ρ · 2 (the series' ratio, doubled for the
  // rest of its tail), plus the rounding of sags of ≤ 0.5 mm (~1e-16 mm; 1e-15 allowed).
  const double c = 1.0 / 40, k = 0.5;
  const SequentialSurface conic = surface(c, k, 0, 1.5);
  const SequentialSurface asphere = surface(c, -1, 0, 1.5, {(1 + k) * c * c * c / 8});
  for (double r = 0.5; r <= 5; r += 0.5) {
    const double rho = r * r;
    const double lead = (1 + k) * (1 + k) * std::pow(c, 5) * rho * rho * rho / 16;
    const double diff = snell::sag(conic, r) - snell::sag(asphere, r);
    EXPECT_NEAR(diff, lead, 2 * (5.0 / 8) * (1 + k) * c * c * rho * lead + 1e-15) << r;
  }
}

TEST(Asphere, SphereSeriesAsAnAsphereTracesLikeTheSphere) {
  // The paraboloid plus A4 … A16 of a sphere's series (sqrt_series) leaves the tail
  // Σ_{j≥9} C_j x^j / c ≤ C_9 x⁹ / (c (1 − x)), x = c² r². At r ≤ 10, c = 1/50: ≤ 1.5e-13 mm.
  // Real rays through both must then agree to that tail over |f'| ≥ 0.9, plus the rounding of
  // coordinates of ~10 mm (1e-14): 3e-13 mm. Newton, started on the paraboloid's root ~1e-2 mm
  // away, converges quadratically: ≤ 5 steps.
  const double c = 1.0 / 50;
  const auto C = sqrt_series(9);
  std::vector<double> A;
  for (int j = 2; j <= 8; ++j) A.push_back(static_cast<double>(C[j - 1] * std::pow(static_cast<LD>(c), 2 * j - 1)));
  const SequentialSurface sphere = surface(c, 0, 0, 1.5), asphere = surface(c, -1, 0, 1.5, A);
  for (double r = 1; r <= 10; r += 1) {
    const LD x = static_cast<LD>(c) * c * r * r;
    const double tail = static_cast<double>(C[8] * std::pow(x, 9) / (c * (1 - x)));
    EXPECT_NEAR(snell::sag(asphere, r), snell::sag(sphere, r), tail + 4e-16) << r;
  }
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> h(-7, 7), slope(-0.1, 0.1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d p{h(rng), h(rng), -2}, d{slope(rng), slope(rng), 1};
    const auto a = snell::intersect_surface(sphere, p, d), b = snell::intersect_surface(asphere, p, d);
    ASSERT_TRUE(a && b) << i;
    EXPECT_LE(b->iterations, 5) << *b;  // 2–3 measured
    EXPECT_NEAR(a->point.x, b->point.x, 3e-13);
    EXPECT_NEAR(a->point.y, b->point.y, 3e-13);
    EXPECT_NEAR(a->point.z, b->point.z, 3e-13);
  }
}

TEST(Asphere, NewtonConvergesInAFewStepsOnAStrongAsphere) {
  // A4, A6 move the sag by up to ~0.3 mm from the base conic at r = 12: Newton from the conic's
  // root converges quadratically, and its stopping point satisfies z = sag(r) within the rounding
  // bound (1e-13 mm: γ32 ≈ 3.6e-15 times terms of a few mm, with margin).
  const SequentialSurface s = surface(1.0 / 30, -1.2, 0, 1.6, {1e-5, -2e-8, 1e-11});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> h(-12, 12), slope(-0.15, 0.15);
  int worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3d p{h(rng), h(rng), -5}, d{slope(rng), slope(rng), 1};
    const auto hit = snell::intersect_surface(s, p, d);
    ASSERT_TRUE(hit) << i;
    worst = std::max(worst, hit->iterations);
    const double r = std::hypot(hit->point.x, hit->point.y);
    EXPECT_NEAR(hit->point.z, snell::sag(s, r), 1e-13) << *hit;
  }
  EXPECT_LE(worst, 6);  // 4 measured
  std::ostringstream os;
  os << *snell::intersect_surface(s, {1, 2, -5}, {0, 0, 1});
  EXPECT_NE(os.str().find("iterations="), std::string::npos);
}

TEST(Asphere, UndefinedSquareRootIsAMissedSurface) {
  // R = 10 mm: a ray parallel to the axis at height 11 misses the sphere, and Newton's start on
  // the vertex plane has (1 + k) c² ρ = 1.21 > 1, where the sag is undefined.
  SequentialLens lens;
  lens.surfaces = {surface(0.1, 0, 5, 1.5, {1e-6}), surface(0, 0, 5, 1)};
  EXPECT_FALSE(snell::intersect_surface(lens.surfaces[0], {0, 11, -1}, {0, 0, 1}));
  const snell::RealRay ray = snell::trace_real_ray(lens, kWavelength, {0, 11, -1}, {0, 0, 1}, 10);
  EXPECT_EQ(ray.fate, snell::RayFate::missed_surface);
  EXPECT_EQ(ray.surface, 1);
  EXPECT_TRUE(std::isnan(snell::sag(lens.surfaces[0], 11)));
  SequentialSurface too_many = surface(0, 0, 0, 1.5, std::vector<double>(8, 1e-9));
  EXPECT_THROW(snell::sag(too_many, 1), snell::InvalidInput);
}

// ---------------------------------------------------------------------------------------------
// Pupil sampling

TEST(PupilSampling, SquareGridCountsAgainstPiNSquaredOverFour) {
  // Small grids by hand: n = 1: the centre; 2: four cell centres at r² = 1/2; 3: all nine
  // (corners at r² = 8/9); 4: sixteen less the four corners (r² = 9/8).
  EXPECT_EQ(snell::square_grid(1).size(), 1u);
  EXPECT_EQ(snell::square_grid(2).size(), 4u);
  EXPECT_EQ(snell::square_grid(3).size(), 9u);
  EXPECT_EQ(snell::square_grid(4).size(), 12u);
  // In cell units the disc has radius R = n/2 and a cell reaches √2/2 from its centre: the cells
  // with centres inside lie in the disc of radius R + √2/2 and cover the one of radius R − √2/2,
  // so π (R − √2/2)² ≤ N ≤ π (R + √2/2)².
  for (int n = 1; n <= 300; ++n) {
    const auto grid = snell::square_grid(n);
    const double R = n / 2.0, half_diagonal = std::sqrt(0.5);
    const double lo = R > half_diagonal ? std::numbers::pi * (R - half_diagonal) * (R - half_diagonal) : 0;
    EXPECT_GE(static_cast<double>(grid.size()), lo) << n;
    EXPECT_LE(static_cast<double>(grid.size()), std::numbers::pi * (R + half_diagonal) * (R + half_diagonal)) << n;
    bool centre = false;
    for (const auto& p : grid) {
      EXPECT_LE(p.x * p.x + p.y * p.y, 1.0);
      EXPECT_EQ(p.weight, 1.0);
      centre = centre || (p.x == 0 && p.y == 0);
    }
    EXPECT_EQ(centre, n % 2 == 1) << n;
  }
  EXPECT_THROW(snell::square_grid(0), snell::InvalidInput);
}

// The mean of x^(2a) y^(2b) over the unit disc: Γ(a + ½) Γ(b + ½) / (π (a + b + 1) Γ(a + b + 1)).
LD disc_mean(int a, int b) {
  return std::tgamma(a + 0.5L) * std::tgamma(b + 0.5L) /
         (std::numbers::pi_v<LD> * (a + b + 1) * std::tgamma(static_cast<LD>(a + b + 1)));
}

TEST(PupilSampling, GaussianQuadratureIsExactToItsDegree) {
  // N rings are Gauss–Legendre in ρ = r²: exact for ρ^k = r^(2k), k ≤ 2N − 1; for k = 2N the error
  // is exactly (N!)⁴ / ((2N + 1) ((2N)!)²) (the Gauss–Legendre remainder of [0, 1] with the
  // constant (2N)-th derivative (2N)!). Tolerance 1e-14: sums of ≤ 60 terms ≤ 1, nodes and
  // weights to a few ulps; the k = 2N remainder to 1e-9 relative (it is ≥ 3e-10 for N ≤ 8, so
  // the 1e-14 absolute rounding matters there and is added).
  constexpr double kExact = 1e-14;
  for (int rings = 1; rings <= 8; ++rings) {
    const int arms = 7;
    const auto q = snell::gaussian_quadrature(rings, arms);
    ASSERT_EQ(q.size(), static_cast<std::size_t>(rings * arms));
    double total = 0;
    for (const auto& p : q) total += p.weight;
    EXPECT_NEAR(total, 1, kExact);
    auto mean_r2k = [&](int k) {
      double s = 0;
      for (const auto& p : q) s += p.weight * std::pow(p.x * p.x + p.y * p.y, k);
      return s;
    };
    for (int k = 0; k <= 2 * rings - 1; ++k) EXPECT_NEAR(mean_r2k(k), 1.0 / (k + 1), kExact) << rings << " " << k;
    const int k = 2 * rings;
    LD fact_n = 1, fact_2n = 1;
    for (int i = 1; i <= rings; ++i) fact_n *= i;
    for (int i = 1; i <= 2 * rings; ++i) fact_2n *= i;
    const double remainder = static_cast<double>(fact_n * fact_n * fact_n * fact_n / ((2 * rings + 1) * fact_2n * fact_2n));
    EXPECT_NEAR(1.0 / (k + 1) - mean_r2k(k), remainder, 1e-9 * remainder + kExact) << rings;
  }
  // Azimuth: `arms` equally spaced points are exact for cos(mθ), sin(mθ), 0 < |m| < arms, so the
  // monomials x^i y^j of degree i + j < arms (whose radial part the rings cover) come out exactly.
  const auto q = snell::gaussian_quadrature(4, 7);
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; i + j <= 6; ++j) {
      double s = 0;
      for (const auto& p : q) s += p.weight * std::pow(p.x, i) * std::pow(p.y, j);
      const double want = (i % 2 || j % 2) ? 0.0 : static_cast<double>(disc_mean(i / 2, j / 2));
      EXPECT_NEAR(s, want, kExact) << "x^" << i << " y^" << j;
    }
  EXPECT_THROW(snell::gaussian_quadrature(0, 6), snell::InvalidInput);
  EXPECT_THROW(snell::gaussian_quadrature(3, 0), snell::InvalidInput);
}

TEST(PupilSampling, WeightedSpotsUseTheWeights) {
  // A flat air–glass interface keeps a collimated beam collimated, so the spot on any plane is the
  // pupil disc of radius EPD/2 (translated off axis): its RMS radius about the centroid is
  // (EPD/2)·√(mean r²) = EPD/(2√2) exactly, which Gaussian quadrature integrates exactly (r², k = 1).
  // 1e-14 relative: the rays' ~1e-16 relative rounding, summed over 24 points, and the sqrt.
  SequentialLens lens;
  lens.surfaces = {surface(0, 0, 10, 1.5)};
  const double epd = 8;
  for (double field : {0.0, 3.0}) {
    const snell::SpotFigures s = snell::spot(lens, snell::Beam(lens, kWavelength, snell::Field::angle(field), epd), snell::gaussian_quadrature(3, 8), 10);
    EXPECT_EQ(s.rays, 24);
    EXPECT_NEAR(s.rms_centroid, epd / (2 * std::sqrt(2.0)), 1e-14 * epd) << field;
    EXPECT_FALSE(std::isnan(s.chief_y));  // no (0, 0) sample: the chief ray is traced on its own
    EXPECT_NEAR(s.centroid_y, s.chief_y, 1e-14 * epd) << field;
  }
}

// ---------------------------------------------------------------------------------------------
// Paraxial figures

// The textbook thick lens in air (index n, radii R1, R2, centre thickness t):
// φ1 = (n − 1)/R1, φ2 = (1 − n)/R2, φ = φ1 + φ2 − t φ1 φ2 / n, f = 1/φ, BFL = f (1 − t φ1/n),
// FFL = f (1 − t φ2/n), front principal plane t φ2 f / n from vertex 1, rear −t φ1 f / n from
// vertex 2. Tolerance 1e-13 relative: both sides round a dozen times at ~1e-16, and no
// cancellation is worse than 10 for these lenses.
constexpr double kParaxial = 1e-13;

struct ThickLens {
  double n, R1, R2, t;
};

TEST(Paraxial, ThickLensMatchesTheTextbookFormulas) {
  for (const ThickLens& L : {ThickLens{1.6, 50, -80, 8}, ThickLens{1.5168, 102.4, -102.4, 3.6},
                             ThickLens{1.7, 30, 60, 5}, ThickLens{1.5, -40, 40, 2},
                             ThickLens{1.8, 25, 20, 6}}) {
    SequentialLens lens;
    lens.surfaces = {surface(1 / L.R1, 0, L.t, L.n), surface(1 / L.R2, 0, 50, 1)};
    const snell::ParaxialFigures p = snell::paraxial(lens, kWavelength);
    const LD n = L.n, t = L.t, p1 = (n - 1) / L.R1, p2 = (1 - n) / L.R2;
    const LD phi = p1 + p2 - t * p1 * p2 / n, f = 1 / phi;
    auto near = [](double got, LD want, const char* what, double scale) {
      EXPECT_NEAR(got, static_cast<double>(want), kParaxial * scale) << what;
    };
    const double scale = std::fabs(static_cast<double>(f));
    near(p.efl, f, "efl", scale);
    near(p.bfl, f * (1 - t * p1 / n), "bfl", scale);
    near(p.z_image, t + f * (1 - t * p1 / n), "z_image", scale);
    near(p.ffl, f * (1 - t * p2 / n), "ffl", scale);
    near(p.z_front_focus, -f * (1 - t * p2 / n), "z_front_focus", scale);
    near(p.z_front_principal, t * p2 * f / n, "z_front_principal", scale);
    near(p.z_rear_principal, t - t * p1 * f / n, "z_rear_principal", scale);
    near(p.petzval_sum, (p1 + p2) / n, "petzval", std::fabs(static_cast<double>((p1 + p2) / n)) + 1e-300);
  }
}

TEST(Paraxial, ThinSingletPetzvalIsPowerOverIndex) {
  // t = 0: φ = φ1 + φ2 and the Petzval sum φ1/(1·n) + φ2/(n·1) = φ/n, to a few ulps.
  const double n = 1.5168, R1 = 60, R2 = -90;
  SequentialLens lens;
  lens.surfaces = {surface(1 / R1, 0, 0, n), surface(1 / R2, 0, 100, 1)};
  const snell::ParaxialFigures p = snell::paraxial(lens, kWavelength);
  const double phi = (n - 1) * (1 / R1 - 1 / R2);
  EXPECT_NEAR(p.efl, 1 / phi, 8 * std::numeric_limits<double>::epsilon() / phi);
  EXPECT_NEAR(p.petzval_sum, phi / n, 8 * std::numeric_limits<double>::epsilon() * phi / n);
  // Thin lens: both principal planes at the lens, focal points at ∓f.
  EXPECT_NEAR(p.z_front_principal, 0, 1e-13 / phi);
  EXPECT_NEAR(p.z_rear_principal, 0, 1e-13 / phi);
  EXPECT_NEAR(p.ffl, 1 / phi, 1e-13 / phi);
}

TEST(Paraxial, SingleRefractingSurface) {
  // One surface from n to n' (water into glass): φ = c (n' − n); rear focus n'/φ behind the vertex,
  // front focus n/φ before it, both principal planes at the vertex, Petzval φ/(n n').
  const double n = 1.333, n2 = 1.5, R = 30, phi = (n2 - n) / R;
  SequentialLens lens;
  lens.object_medium = Medium::constant(n);
  lens.surfaces = {surface(1 / R, 0, 100, n2)};
  const snell::ParaxialFigures p = snell::paraxial(lens, kWavelength);
  const double f = 1 / phi;
  EXPECT_NEAR(p.efl, f, kParaxial * f);
  EXPECT_NEAR(p.bfl, n2 * f, kParaxial * f);
  EXPECT_NEAR(p.z_image, n2 * f, kParaxial * f);
  EXPECT_NEAR(p.ffl, n * f, kParaxial * f);
  EXPECT_NEAR(p.z_front_principal, 0, kParaxial * f);
  EXPECT_NEAR(p.z_rear_principal, 0, kParaxial * f);
  EXPECT_NEAR(p.petzval_sum, phi / (n * n2), kParaxial * phi);
  std::ostringstream os;
  os << p;
  EXPECT_NE(os.str().find("petzval_sum="), std::string::npos);
}

TEST(Paraxial, PupilsOfAThickLensAreImagesOfTheStop) {
  // Stop at surface 2 (z = t, in glass): the entrance pupil is its image through surface 1 into
  // air, by the Gaussian formula n/t − 1/z_E = φ1, so z_E = t/(n − t φ1), with magnification
  // m = t/(n z_E) from pupil to stop; the exit pupil is the stop itself.
  // Stop at surface 1: the entrance pupil is surface 1; the exit pupil its image through surface 2
  // (object −t in glass): 1/s' + n/t = φ2, z_X = t + s', diameter EPD·|n s'/t|.
  const ThickLens L{1.6, 50, -80, 8};
  SequentialLens lens;
  lens.surfaces = {surface(1 / L.R1, 0, L.t, L.n), surface(1 / L.R2, 0, 50, 1)};
  const double epd = 10, n = L.n, t = L.t, p1 = (n - 1) / L.R1, p2 = (1 - n) / L.R2;
  {
    const snell::PupilFigures p = snell::paraxial_system(lens, kWavelength, 2, epd).pupils;
    const double zE = t / (n - t * p1), m = t / (n * zE);
    EXPECT_NEAR(p.z_entrance, zE, kParaxial * zE) << p;
    EXPECT_EQ(p.entrance_diameter, epd);
    EXPECT_NEAR(p.stop_semi_diameter, m * epd / 2, kParaxial * epd);
    EXPECT_NEAR(p.z_exit, t, kParaxial * t) << p;
    EXPECT_NEAR(p.exit_diameter, 2 * p.stop_semi_diameter, kParaxial * epd);
  }
  {
    const snell::PupilFigures p = snell::paraxial_system(lens, kWavelength, 1, epd).pupils;
    const double s = 1 / (p2 - n / t);
    EXPECT_EQ(p.z_entrance, 0) << p;
    EXPECT_NEAR(p.stop_semi_diameter, epd / 2, kParaxial * epd);
    EXPECT_NEAR(p.z_exit, t + s, kParaxial * std::fabs(t + s)) << p;
    EXPECT_NEAR(p.exit_diameter, epd * std::fabs(n * s / t), kParaxial * epd) << p;
  }
  const snell::ParaxialSystem sys = snell::paraxial_system(lens, kWavelength, 1, epd);
  EXPECT_EQ(sys.figures.efl, snell::paraxial(lens, kWavelength).efl);
  EXPECT_THROW(snell::paraxial_system(lens, kWavelength, 0, epd), snell::InvalidInput);
  EXPECT_THROW(snell::paraxial_system(lens, kWavelength, 3, epd), snell::InvalidInput);
  EXPECT_THROW(snell::paraxial_system(lens, kWavelength, 1, 0), snell::InvalidInput);
}

TEST(Paraxial, ABeamOnTheEntrancePupilPassesTheStopCentre) {
  // With the stop at surface 2, a beam launched on the paraxial entrance pupil (z_pupil) has its
  // central ray cross surface 2 near its vertex: at 0.01° the real chief ray's height there is
  // paraxial to O(angle³) — far below 1e-9 of the height a beam launched at z = 0 misses it by.
  const ThickLens L{1.6, 50, -80, 8};
  SequentialLens lens;
  lens.surfaces = {surface(1 / L.R1, 0, L.t, L.n), surface(1 / L.R2, 0, 50, 1)};
  const double zE = snell::paraxial_system(lens, kWavelength, 2, 10).pupils.z_entrance;
  const double a = 0.01 * std::numbers::pi / 180;
  SequentialLens to_stop = lens;
  to_stop.surfaces.pop_back();
  const auto at_stop = [&](double z0) {
    const Vec3d d{0, std::sin(a), std::cos(a)};
    return snell::trace_real_ray(to_stop, kWavelength, {0, 0, z0}, d, L.t).point.y;
  };
  const double miss_from_zero = std::fabs(at_stop(0)), miss_from_pupil = std::fabs(at_stop(zE));
  EXPECT_GT(miss_from_zero, 1e-4);  // ≈ t·a/n·(…) ≈ 9e-4 mm
  EXPECT_LT(miss_from_pupil, 20 * a * a * a);  // ≈ 6e-12 mm measured; a³ ≈ 5e-12
  EXPECT_GT(miss_from_zero, 1e6 * miss_from_pupil);
}

TEST(TraceRealRays, TheBatchGivesBitForBitWhatOneRayAtATimeGives) {
  // A three-element lens with an asphere, a semi-diameter that vignettes the outer rays and a
  // strongly curved last surface where the steepest rays are totally reflected: every fate
  // occurs, in blocks of mixed fates, and more rays than one block holds.
  snell::SequentialLens lens;
  const snell::Medium glass = snell::Medium::constant(1.62, "glass"), air;
  snell::SequentialSurface s1{1 / 25.0, 0, 4, glass, 12, {-2e-6, 1e-9}};
  lens.surfaces = {s1, {-1 / 60.0, 0, 3, air, 11, {}}, {-1 / 20.0, 0, 1.5, glass, 9, {}},
                   {1 / 9.0, -0.5, 2, air, 0, {}}, {1 / 30.0, 0, 40, glass, 0, {}},
                   {0, 0, 20, air, 0, {}}};
  std::vector<snell::Vec3d> origins, directions;
  for (int i = 0; i < 1500; ++i) {
    const double r = 13.0 * i / 1499, a = 2.399963 * i;  // a Vogel spiral over the aperture
    origins.push_back({r * std::cos(a), r * std::sin(a), -5});
    directions.push_back({0.01 * std::sin(i * 0.1), 0.15 * std::cos(i * 0.37), 1});
  }
  std::vector<snell::RealRay> batch;
  snell::trace_real_rays(lens, 0.55, origins, directions, 80, batch);
  ASSERT_EQ(batch.size(), origins.size());
  int fates[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < origins.size(); ++i) {
    const snell::RealRay one = snell::trace_real_ray(lens, 0.55, origins[i], directions[i], 80);
    ASSERT_EQ(batch[i].fate, one.fate) << i;
    EXPECT_EQ(batch[i].surface, one.surface) << i;
    if (one.fate == snell::RayFate::arrived) {
      EXPECT_EQ(std::memcmp(&batch[i].point, &one.point, sizeof one.point), 0) << i;
      EXPECT_EQ(std::memcmp(&batch[i].direction, &one.direction, sizeof one.direction), 0) << i;
      EXPECT_EQ(std::memcmp(&batch[i].optical_path, &one.optical_path, sizeof(double)), 0) << i;
      EXPECT_EQ(batch[i].last_surface_point, one.last_surface_point) << i;
    }
    ++fates[static_cast<int>(one.fate)];
  }
  EXPECT_GT(fates[static_cast<int>(snell::RayFate::arrived)], 300);
  EXPECT_GT(fates[static_cast<int>(snell::RayFate::vignetted)], 50);
  std::vector<snell::Vec3d> fewer(origins.begin(), origins.begin() + 3);
  EXPECT_THROW(snell::trace_real_rays(lens, 0.55, fewer, directions, 80, batch), snell::InvalidInput);
}

TEST(IntersectSurface, ARayFromBeyondTheCentreOfCurvatureMeetsTheVertexSide) {
  // A sphere R = 30 (centre at z = 30) and a ray that starts at z = 40, beyond the centre, going
  // back towards the vertex: the lens surface is the sheet near the vertex (z <= R), at the
  // point where the line meets the sphere with z < 30, not the far side.
  const snell::SequentialSurface s{1 / 30.0, 0, 5, snell::Medium(), 0, {}};
  const auto hit = snell::intersect_surface(s, {0, 3, 40}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  const double z = 30 - std::sqrt(900.0 - 9.0);
  EXPECT_NEAR(hit->point.z, z, 1e-12);
  EXPECT_NEAR(hit->t, z - 40, 1e-12);
}

}  // namespace
