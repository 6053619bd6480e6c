// Tests of snell/core/refraction.hpp: the certified kernel against the exact oracle, properties
// of the physics over many random rays, derivatives, and bad input.
#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>

#include "../support/refraction_oracle.hpp"
#include "textbook_refraction.hpp"

#include <gtest/gtest.h>
#include <ceres/jet.h>

#include <functional>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>

namespace {

using snell::Crossing;
using snell::Vec3d;

// The promise of refraction.hpp: T, cos θt and the reflected direction within 2^-53 of exact.
// The oracle holds the correctly rounded exact value, so a result within 2^-53 of the exact
// value is at most one ulp (2^-53 in [0.5, 1)) from the oracle: the comparison below is exact.
constexpr double kDirectionTolerance = 0x1p-53;
// Rs, Rp, R within 4 ulps of the correctly rounded value (refraction.hpp).
constexpr std::int64_t kFresnelUlps = 4;

std::int64_t ulp_distance(double a, double b) {
  // Map doubles to a monotone integer line; both are >= 0 here (reflectances).
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}
double max_component_error(const Vec3d& a, const Vec3d& b) {
  return std::max({std::fabs(a.x - b.x), std::fabs(a.y - b.y), std::fabs(a.z - b.z)});
}

const std::vector<snell::testing::OracleCase>& oracle() {
  static const auto cases = snell::testing::load_refraction_oracle();
  return cases;
}

TEST(RefractionOracle, EveryCaseWithinItsPromisedAccuracy) {
  ASSERT_EQ(oracle().size(), 10000u) << "needs ../shared/data/refraction/oracle.jsonl";
  struct Stats { int cases = 0, tir_wrong = 0, t_bad = 0, fresnel_bad = 0; double worst_t = 0; };
  std::map<std::string, Stats> by_kind;
  for (const auto& c : oracle()) {
    const auto r = snell::interact(c.d, c.n, c.n1, c.n2);
    Stats& s = by_kind[c.kind];
    ++s.cases;
    const bool tir = r.refraction.crossing == Crossing::total_internal_reflection;
    if (tir != c.tir) {
      ++s.tir_wrong;
      ADD_FAILURE() << "line " << c.line << " (" << c.kind << "): TIR " << tir << ", oracle " << c.tir;
      continue;
    }
    double err = max_component_error(r.reflected, c.reflect);
    if (!c.tir) {
      err = std::max({err, max_component_error(r.refraction.direction, c.t),
                      std::fabs(r.refraction.cos_t - c.cos_t)});
    }
    s.worst_t = std::max(s.worst_t, err);
    if (err > kDirectionTolerance) {
      ++s.t_bad;
      ADD_FAILURE() << "line " << c.line << " (" << c.kind << "): error " << err / 0x1p-53
                    << " x 2^-53 in T, cos_t or reflect: " << r.refraction;
    }
    const auto& f = r.fresnel;
    if (c.n1 == c.n2) {
      // Equal indices: rs = rp = (n1 c - n1 c)/(...) = 0 exactly, and snell returns exact zeros.
      // The oracle's values here are the residue of its 80-digit arithmetic (~1e-160, never above
      // 1e-100): a noise floor, not a reflectance, so exactness is asserted instead of 4 ulps.
      EXPECT_LT(c.R, 1e-100) << "line " << c.line;
      if (f.Rs != 0 || f.Rp != 0 || f.R != 0 || f.transmittance != 1) {
        ++s.fresnel_bad;
        ADD_FAILURE() << "line " << c.line << " (" << c.kind << "), n1 == n2: " << f;
      }
      continue;
    }
    if (ulp_distance(f.Rs, c.Rs) > kFresnelUlps || ulp_distance(f.Rp, c.Rp) > kFresnelUlps ||
        ulp_distance(f.R, c.R) > kFresnelUlps) {
      ++s.fresnel_bad;
      ADD_FAILURE() << "line " << c.line << " (" << c.kind << "): " << f << " oracle Rs=" << c.Rs
                    << " Rp=" << c.Rp << " R=" << c.R;
    }
  }
  for (const auto& [kind, s] : by_kind)
    std::printf("  %-15s %5d cases, worst direction error %.3f x 2^-53\n", kind.c_str(), s.cases,
                s.worst_t / 0x1p-53);
}

// The oracle has teeth: the textbook formula fails it, in the ways the issue describes.
TEST(RefractionOracle, TextbookFormulaFailsWhereSnellDoesNot) {
  int tir_wrong = 0, near_critical_bad = 0, random_bad = 0;
  for (const auto& c : oracle()) {
    const auto r = snell::testing::textbook_refract(c.d, c.n, c.n1, c.n2);
    if (r.tir != c.tir) { ++tir_wrong; continue; }
    if (c.tir) continue;
    const double err = max_component_error(r.t, c.t);
    if (err > kDirectionTolerance) (c.kind.rfind("critical", 0) == 0 ? near_critical_bad : random_bad)++;
  }
  EXPECT_GT(tir_wrong, 0);             // measured: 74 misclassifications
  EXPECT_GT(near_critical_bad, 1000);  // measured: 1953 of 1953 refracted near-critical cases
  EXPECT_GT(random_bad, 100);          // measured: 441 of 2540 random refracted cases
}

// The hard cases really do go through the exact fallback, and ordinary ones do not.
TEST(RefractionOracle, HardCasesUseTheExactFallbackOrdinaryOnesDoNot) {
  std::map<std::string, snell::ExactnessCounters> by_kind;
  for (const auto& c : oracle()) {
    const auto before = snell::exactness_counters();
    (void)snell::refract(c.d, c.n, c.n1, c.n2);
    const auto after = snell::exactness_counters();
    by_kind[c.kind].fast += after.fast - before.fast;
    by_kind[c.kind].exact += after.exact - before.exact;
  }
  // Exactly critical inputs (K == 0) can only be decided exactly; ordinary ones never need to be.
  EXPECT_GE(by_kind["boundary"].exact, 15u);  // the 15 exactly critical boundary cases
  EXPECT_EQ(by_kind["random"].exact, 0u);
  EXPECT_EQ(by_kind["normal"].exact, 0u);
  EXPECT_EQ(by_kind["same_index"].exact, 0u);
  for (const auto& [kind, n] : by_kind)
    std::printf("  %-15s fast %5llu  exact %5llu\n", kind.c_str(), (unsigned long long)n.fast,
                (unsigned long long)n.exact);
}

// ---- hard cases by name ------------------------------------------------------------------------

// Integer inputs exactly at the critical angle: sin θ = 3/5, n1 = 5, n2 = 3 (n1 sin θ = n2).
TEST(RefractionCritical, ExactlyCriticalIsTirAndOneUlpAboveRefracts) {
  const Vec3d d{3, 0, -4}, n{0, 0, 1};
  EXPECT_EQ(snell::refract(d, n, 5.0, 3.0).crossing, Crossing::total_internal_reflection);
  EXPECT_EQ(snell::fresnel(d, n, 5.0, 3.0).R, 1.0);
  const double n2_up = std::nextafter(3.0, 4.0), n2_down = std::nextafter(3.0, 2.0);
  EXPECT_EQ(snell::refract(d, n, 5.0, n2_down).crossing, Crossing::total_internal_reflection);
  const auto r = snell::interact(d, n, 5.0, n2_up);
  ASSERT_EQ(r.refraction.crossing, Crossing::refracted);
  // One ulp above critical, cos² θt = 1 - (25/n2²)(16/25)... = 2 · 2^-52 · (16/9) to first
  // order, so cos θt ≈ 2.5e-8: tiny, positive, and R just below 1.
  EXPECT_GT(r.refraction.cos_t, 1e-8);
  EXPECT_LT(r.refraction.cos_t, 1e-7);
  EXPECT_LT(r.fresnel.R, 1.0);
  EXPECT_GT(r.fresnel.transmittance, 0.0);
}

TEST(RefractionCritical, DecisionDoesNotDependOnNormalOrientationOrScale) {
  const Vec3d d{3, 0, -4};
  for (double s : {1.0, -1.0, 0x1p-500, -0x1p+500, 3.0, -7.0}) {
    EXPECT_EQ(snell::refract(d, Vec3d{0, 0, s}, 5.0, 3.0).crossing,
              Crossing::total_internal_reflection) << s;
    EXPECT_EQ(snell::refract(d, Vec3d{0, 0, s}, 5.0, std::nextafter(3.0, 4.0)).crossing,
              Crossing::refracted) << s;
  }
}

TEST(RefractionSpecial, EqualIndicesGiveTheNormalisedDirection) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 10000; ++i) {
    const Vec3d d{g(rng), g(rng), g(rng)}, n{g(rng), g(rng), g(rng)};
    const double idx = 1 + std::fabs(g(rng));
    const auto r = snell::interact(d, n, idx, idx);
    ASSERT_EQ(r.refraction.crossing, Crossing::refracted);
    // T = d/|d| exactly in real arithmetic. The reference d/|d| below is computed in long double
    // (error ~2^-62) and rounded (2^-54), so it is within 2^-53 of exact; snell's result is too:
    // they differ by at most 2 x 2^-53.
    const long double len = std::sqrt((long double)d.x * d.x + (long double)d.y * d.y + (long double)d.z * d.z);
    const Vec3d ref{double(d.x / len), double(d.y / len), double(d.z / len)};
    EXPECT_LE(max_component_error(r.refraction.direction, ref), 2 * kDirectionTolerance);
    EXPECT_EQ(r.fresnel.R, 0.0);
    EXPECT_EQ(r.fresnel.transmittance, 1.0);
  }
}

TEST(RefractionSpecial, GrazingWithEqualIndicesIsNeverTir) {
  // The textbook formula rounds 1 - c² to 1 and calls this TIR; the exact answer refracts.
  for (double eps : {1e-8, 1e-12, 1e-15, 1e-20, 1e-100, 1e-300}) {
    const Vec3d d{1, 0, -eps}, n{0, 0, 1};
    const auto r = snell::refract(d, n, 1.5, 1.5);
    EXPECT_EQ(r.crossing, Crossing::refracted) << eps;
    EXPECT_EQ(r.direction, (Vec3d{1, 0, -eps})) << eps;  // |d| rounds to 1 for eps < 1e-8
  }
}

TEST(RefractionSpecial, TangentRayDoesNotCross) {
  const auto r = snell::interact(Vec3d{2, 0, 0}, Vec3d{0, 0, 1}, 1.0, 1.5);
  EXPECT_EQ(r.refraction.crossing, Crossing::tangent);
  EXPECT_EQ(r.fresnel.R, 1.0);
  EXPECT_EQ(r.fresnel.transmittance, 0.0);
  EXPECT_EQ(r.reflected, (Vec3d{1, 0, 0}));
  EXPECT_EQ(r.refraction.direction, (Vec3d{0, 0, 0}));
}

TEST(RefractionSpecial, NormalIncidenceReflectance) {
  for (double n2 : {1.0001, 1.333, 1.5168, 2.417, 4.0}) {
    const auto f = snell::fresnel(Vec3d{0, 0, -1}, Vec3d{0, 0, 1}, 1.0, n2);
    const long double r = (1.0L - n2) / (1.0L + n2);
    const double expected = double(r * r);  // within 2^-60 relative, then rounded
    EXPECT_LE(std::fabs(f.R - expected), 4 * std::numeric_limits<double>::epsilon() * expected) << n2;
    EXPECT_EQ(f.Rs, f.Rp);
    const auto t = snell::refract(Vec3d{0, 0, -1}, Vec3d{0, 0, 1}, 1.0, n2);
    EXPECT_EQ(t.direction, (Vec3d{0, 0, -1}));
    EXPECT_EQ(t.cos_t, 1.0);
  }
}

TEST(RefractionSpecial, LengthsFrom1e150To1e_150NeitherOverflowNorUnderflow) {
  const Vec3d d0{0.3, -0.2, -0.9}, n0{0.1, 0.05, 1.0};
  const auto ref = snell::interact(d0, n0, 1.0, 1.5);
  for (double sd : {1e-150, 1e-100, 1.0, 1e100, 1e150})
    for (double sn : {1e-150, 1e-50, 1.0, 1e50, 1e150}) {
      const auto r = snell::interact(d0 * sd, n0 * sn, 1.0, 1.5);
      ASSERT_EQ(r.refraction.crossing, Crossing::refracted);
      // Scaling by non-powers of two rounds d and n, which moves the exact answer by ~2^-53:
      // both results are within 2^-53 of their own exact values, so within 4 x 2^-53 here.
      EXPECT_LE(max_component_error(r.refraction.direction, ref.refraction.direction),
                4 * kDirectionTolerance) << sd << " " << sn;
      EXPECT_TRUE(std::isfinite(r.fresnel.R));
    }
  // Powers of two scale exactly, so the answer must be bit-identical.
  for (int e = -490; e <= 490; e += 70) {
    const auto r = snell::interact(d0 * std::ldexp(1.0, e), n0 * std::ldexp(1.0, -e / 2), 1.0, 1.5);
    EXPECT_EQ(r.refraction.direction, ref.refraction.direction) << e;
    EXPECT_EQ(r.fresnel.R, ref.fresnel.R) << e;
  }
}

TEST(RefractionSpecial, SmallComponentsBesideLargeOnesTakeTheFastPathUnlessScalingWouldRoundThem) {
  // The fast path's range is per vector (|x| + |y| + |z| in [2^-59, 2^60]): a component far
  // smaller than the others, even subnormal, stays on it. Scaling a vector into that range must be
  // exact, so when scaling down would round a subnormal component the exact path answers instead.
  // Either way the answer is within 2^-53 of the exact one, and the exact one is within 2^-600 of
  // the same ray without the small component, whose answer is itself within 2^-53: hence 2 x 2^-53.
  const Vec3d n{0.1, 0.05, 1.0};
  const Vec3d d_plain{0.3, 0.0, -0.9};
  const auto plain = snell::refract(d_plain, n, 1.0, 1.5);
  struct Case {
    Vec3d d;
    bool fast;
  };
  const Case cases[] = {
      {{0.3, 1e-300, -0.9}, true},
      {{0.3, 4.9e-324, -0.9}, true},                               // subnormal
      {{0.3 * 0x1p100, 4.9e-324, -0.9 * 0x1p100}, false},          // scaling down rounds it
      {{0.3 * 0x1p-100, 0x1p-1000, -0.9 * 0x1p-100}, true},        // scaling up is exact
  };
  for (const Case& c : cases) {
    const auto before = snell::exactness_counters();
    const auto r = snell::refract(c.d, n, 1.0, 1.5);
    const auto after = snell::exactness_counters();
    EXPECT_EQ(after.exact - before.exact, c.fast ? 0u : 1u) << c.d;
    ASSERT_TRUE(r.refracted()) << c.d;
    EXPECT_LE(std::fabs(r.direction.x - plain.direction.x), 2 * kDirectionTolerance) << c.d;
    EXPECT_LE(std::fabs(r.direction.z - plain.direction.z), 2 * kDirectionTolerance) << c.d;
    EXPECT_LE(std::fabs(r.direction.y - plain.direction.y), 2 * kDirectionTolerance) << c.d;
    // The batch form takes the same path and returns the same bits.
    const std::vector<snell::RefractionQuery> queries(3, {c.d, n, 1.0, 1.5});
    std::vector<snell::Refraction<double>> out(queries.size());
    snell::refract(queries, out);
    for (const auto& o : out) {
      EXPECT_EQ(o.direction, r.direction) << c.d;
      EXPECT_EQ(o.cos_t, r.cos_t) << c.d;
    }
  }
}

// ---- properties over many random rays ----------------------------------------------------------

struct RandomCase {
  Vec3d d, n;
  double n1, n2;
};
std::vector<RandomCase> random_cases(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> idx(1.0, 2.5);
  std::vector<RandomCase> out;
  while ((int)out.size() < count) {
    RandomCase c{{g(rng), g(rng), g(rng)}, {g(rng), g(rng), g(rng)}, idx(rng), idx(rng)};
    if (dot(c.d, c.n) != 0) out.push_back(c);
  }
  return out;
}

long double ldot(const Vec3d& a, const Vec3d& b) {
  return (long double)a.x * b.x + (long double)a.y * b.y + (long double)a.z * b.z;
}

TEST(RefractionProperties, SnellsLawUnitLengthCoplanarityOver100kRays) {
  int refracted = 0, tir = 0;
  for (const auto& c : random_cases(100000, 11)) {
    const auto r = snell::interact(c.d, c.n, c.n1, c.n2);
    if (r.refraction.crossing == Crossing::total_internal_reflection) {
      ++tir;
      EXPECT_EQ(r.fresnel.R, 1.0);
      EXPECT_EQ(r.fresnel.transmittance, 0.0);
      continue;
    }
    ++refracted;
    const Vec3d& t = r.refraction.direction;
    const long double D = std::sqrt(ldot(c.d, c.d)), N = std::sqrt(ldot(c.n, c.n));
    // |T| = 1: each component within 2^-53 of a unit vector's, so |T|² within 6 x 2^-53 of 1.
    EXPECT_NEAR((double)ldot(t, t), 1.0, 6 * kDirectionTolerance);
    // n1 sin θ1 = n2 sin θ2 via |d̂ × n̂| and |T × n̂|. T's error (2^-53 per component) moves
    // sin θ2 by at most √3 x 2^-53; d and n are exact. So the two sides agree to 2 n2 x 2^-53
    // plus the long double evaluation (2^-60): 4 n2 x 2^-53 bounds it.
    const Vec3d cd = snell::cross(c.d, c.n), ct = snell::cross(t, c.n);
    const long double s1 = std::sqrt(ldot(cd, cd)) / (D * N), s2 = std::sqrt(ldot(ct, ct)) / N;
    EXPECT_NEAR((double)(c.n1 * s1), (double)(c.n2 * s2), 4 * c.n2 * kDirectionTolerance);
    // Coplanarity: T · (d × n)/(|d||n|) = 0 up to T's error: |d × n|/(|d||n|) <= 1, so √3 x 2^-53.
    EXPECT_NEAR((double)(ldot(t, cd) / (D * N)), 0.0, 2 * kDirectionTolerance);
    // Transmitted into the other side: T·n has the sign of d·n.
    EXPECT_EQ(ldot(t, c.n) < 0, ldot(c.d, c.n) < 0);
    // R + (1 - R) = 1 with both computed independently, each within 4 ulps (of values <= 1).
    EXPECT_NEAR(r.fresnel.R + r.fresnel.transmittance, 1.0, 8 * std::numeric_limits<double>::epsilon());
  }
  EXPECT_GT(refracted, 50000);
  EXPECT_GT(tir, 5000);
}

TEST(RefractionProperties, ReversibilityAndStokesRelationsOver100kRays) {
  int checked = 0;
  for (const auto& c : random_cases(100000, 12)) {
    const auto fwd = snell::interact(c.d, c.n, c.n1, c.n2);
    if (fwd.refraction.crossing != Crossing::refracted) continue;
    // Away from grazing on either side (conditioning of the reverse trip is ~1/cos), T's 2^-53
    // error comes back amplified by at most ~1e3: 2^-40 (~1e-12) is a safe bound.
    if (fwd.cos_i < 1e-3 || fwd.refraction.cos_t < 1e-3) continue;
    const auto back = snell::interact(fwd.refraction.direction, c.n, c.n2, c.n1);
    ASSERT_EQ(back.refraction.crossing, Crossing::refracted);
    const long double D = std::sqrt(ldot(c.d, c.d));
    const Vec3d d_hat{double(c.d.x / D), double(c.d.y / D), double(c.d.z / D)};
    EXPECT_LE(max_component_error(back.refraction.direction, d_hat), 0x1p-40);
    // Stokes: r' = -r, so the reflectances agree from either side at the conjugate angles,
    // and t t' = 1 - r² makes the transmittances agree too.
    EXPECT_NEAR(back.fresnel.Rs, fwd.fresnel.Rs, 0x1p-40);
    EXPECT_NEAR(back.fresnel.Rp, fwd.fresnel.Rp, 0x1p-40);
    EXPECT_NEAR(back.fresnel.transmittance, fwd.fresnel.transmittance, 0x1p-40);
    ++checked;
  }
  EXPECT_GT(checked, 40000);
}

TEST(RefractionProperties, BrewsterAngleHasNoPReflection) {
  for (double n2 : {1.333, 1.5168, 2.417}) {
    for (double n1 : {1.0, 1.2}) {
      const double theta_b = std::atan2(n2, n1);  // tan θB = n2 / n1
      const auto f = snell::fresnel(Vec3d{std::sin(theta_b), 0, -std::cos(theta_b)},
                                    Vec3d{0, 0, 1}, n1, n2);
      // The direction is rounded (δθ ~ 1e-16 rad) and Rp grows like δθ²: Rp ~ 1e-32.
      EXPECT_LT(f.Rp, 1e-28) << n1 << " -> " << n2;
      EXPECT_GT(f.Rs, 0.01);
    }
  }
}

// ---- derivatives -------------------------------------------------------------------------------

using Jet = ceres::Jet<double, 4>;  // d/dθ, d/dn2, d/dn1, spare

TEST(RefractionJet, DerivativesMatchFiniteDifferencesAwayFromCritical) {
  // Central differences with h = 1e-6: truncation ~h² x (third derivative) ~ 1e-12, rounding
  // ~2^-53/h ~ 1e-10, both well inside the 1e-7 relative tolerance.
  for (double theta : {0.1, 0.5, 1.0, 1.3}) {
    for (double n2 : {1.2, 1.5, 2.0}) {
      const Jet th(theta, 0), m2(n2, 1), m1(1.0, 2);
      const snell::Vec3<Jet> d{sin(th), Jet(0.0), -cos(th)}, n{Jet(0.0), Jet(0.0), Jet(1.0)};
      const auto r = snell::interact(d, n, m1, m2);
      ASSERT_EQ(r.refraction.crossing, Crossing::refracted);
      auto value = [&](double t, double i1, double i2) {
        return snell::interact(Vec3d{std::sin(t), 0, -std::cos(t)}, Vec3d{0, 0, 1}, i1, i2);
      };
      const double h = 1e-6;
      for (int k = 0; k < 3; ++k) {
        const double dt = (k == 0) * h, d2 = (k == 1) * h, d1 = (k == 2) * h;
        const auto p = value(theta + dt, 1.0 + d1, n2 + d2), m = value(theta - dt, 1.0 - d1, n2 - d2);
        const double fd_x = (p.refraction.direction.x - m.refraction.direction.x) / (2 * h);
        const double fd_R = (p.fresnel.R - m.fresnel.R) / (2 * h);
        const double fd_ct = (p.refraction.cos_t - m.refraction.cos_t) / (2 * h);
        EXPECT_NEAR(r.refraction.direction.x.v[k], fd_x, 1e-7 * (1 + std::fabs(fd_x)));
        EXPECT_NEAR(r.fresnel.R.v[k], fd_R, 1e-7 * (1 + std::fabs(fd_R)));
        EXPECT_NEAR(r.refraction.cos_t.v[k], fd_ct, 1e-7 * (1 + std::fabs(fd_ct)));
      }
      // The Jet's value part agrees with the certified double kernel: the generic algebra in
      // double rounds a few times (~8 x 2^-53 here), the certified result is within 2^-53.
      const auto v = value(theta, 1.0, n2);
      EXPECT_NEAR(r.refraction.direction.x.a, v.refraction.direction.x, 16 * kDirectionTolerance);
    }
  }
}

TEST(RefractionJet, FiniteWithinOneUlpOfTheCriticalAngle) {
  // d = (3, 0, -4), n1 = 5: exactly critical at n2 = 3. One ulp above, the derivative of cos θt
  // is huge (a square-root singularity) but finite; at exactly 3 the ray is TIR.
  const Vec3d d{3, 0, -4};
  const snell::Vec3<Jet> dj{Jet(3.0, 0), Jet(0.0), Jet(-4.0)}, nj{Jet(0.0), Jet(0.0), Jet(1.0)};
  const auto above = snell::interact(dj, nj, Jet(5.0), Jet(std::nextafter(3.0, 4.0), 1));
  ASSERT_EQ(above.refraction.crossing, Crossing::refracted);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(std::isfinite(above.refraction.cos_t.v[k]));
    EXPECT_TRUE(std::isfinite(above.refraction.direction.z.v[k]));
    EXPECT_TRUE(std::isfinite(above.fresnel.R.v[k]));
  }
  EXPECT_GT(above.refraction.cos_t.v[1], 1e6);  // d cos θt / d n2 = n2 / (n2² cos θt) ~ 1e7
  const auto at = snell::interact(dj, nj, Jet(5.0), Jet(3.0, 1));
  EXPECT_EQ(at.refraction.crossing, Crossing::total_internal_reflection);
  EXPECT_TRUE(std::isfinite(at.fresnel.R.v[1]));
  EXPECT_EQ(snell::refract(d, Vec3d{0, 0, 1}, 5.0, 3.0).crossing, at.refraction.crossing);
}

// ---- bad input ---------------------------------------------------------------------------------

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  return "no exception";
}

TEST(RefractionBadInput, ZeroNanInfiniteVectorsAndBadIndicesThrowNamingTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Vec3d ok{0, 0, -1}, nz{0, 0, 1};
  auto has = [](const std::string& msg, const char* what) { return msg.find(what) != std::string::npos; };
  EXPECT_TRUE(has(message_of([&] { snell::refract(Vec3d{0, 0, 0}, nz, 1.0, 1.5); }), "refract: d = (0, 0, 0) is the zero vector"));
  EXPECT_TRUE(has(message_of([&] { snell::refract(ok, Vec3d{0, 0, 0}, 1.0, 1.5); }), "refract: n = (0, 0, 0) is the zero vector"));
  EXPECT_TRUE(has(message_of([&] { snell::refract(Vec3d{nan, 0, 1}, nz, 1.0, 1.5); }), "refract: d = (nan, 0, 1) is not finite"));
  EXPECT_TRUE(has(message_of([&] { snell::fresnel(ok, Vec3d{0, inf, 1}, 1.0, 1.5); }), "fresnel: n = (0, inf, 1) is not finite"));
  EXPECT_TRUE(has(message_of([&] { snell::refract(ok, nz, 0.0, 1.5); }), "refract: n1 = 0 is not a positive finite refractive index"));
  EXPECT_TRUE(has(message_of([&] { snell::refract(ok, nz, 1.0, -1.5); }), "n2 = -1.5"));
  EXPECT_TRUE(has(message_of([&] { snell::interact(ok, nz, nan, 1.5); }), "interact: n1 = nan"));
  EXPECT_TRUE(has(message_of([&] { snell::interact(ok, nz, 1.0, inf); }), "interact: n2 = inf"));
  EXPECT_TRUE(has(message_of([&] { snell::reflect(Vec3d{0, 0, 0}, nz); }), "reflect: d"));
  // Jets are validated on their values by the same code.
  EXPECT_THROW(snell::refract(snell::Vec3<Jet>{Jet(0.0), Jet(0.0), Jet(0.0)},
                              snell::Vec3<Jet>{Jet(0.0), Jet(0.0), Jet(1.0)}, Jet(1.0), Jet(1.5)),
               snell::InvalidInput);
  EXPECT_THROW(snell::refract(snell::Vec3<Jet>{Jet(0.0), Jet(0.0), Jet(-1.0)},
                              snell::Vec3<Jet>{Jet(0.0), Jet(0.0), Jet(1.0)}, Jet(-1.0), Jet(1.5)),
               snell::InvalidInput);
}

// ---- the batch form ----------------------------------------------------------------------------

TEST(RefractionBatch, BitIdenticalToTheScalarFormOnTheOracleAndRandomRays) {
  // The oracle's cases include lanes the vector kernel must hand back: vectors of length 1e±150
  // (rescaled), exactly critical inputs (exact fallback). Then 600 rays the filter finds certainly
  // TIR (whole blocks of 256 with no kernel lane) and 7 refracted ones (one group of the 4 lanes
  // the kernel's inputs are staged by, and a tail of 3). Odd total size: a partial last block,
  // which the filter's staging also ends with a tail.
  std::vector<snell::RefractionQuery> queries;
  for (const auto& c : oracle()) queries.push_back({c.d, c.n, c.n1, c.n2});
  for (const auto& c : random_cases(20001, 99)) queries.push_back({c.d, c.n, c.n1, c.n2});
  while (queries.size() % 256 != 0) queries.push_back({{0.9, 0, -0.1}, {0, 0, 1}, 1.5, 1.0});
  for (int i = 0; i < 600; ++i) queries.push_back({{0.9, 0.01 * i, -0.1}, {0, 0, 1}, 1.5, 1.0});
  for (int i = 0; i < 7; ++i) queries.push_back({{0.1, 0.01 * i, -0.9}, {0, 0, 1}, 1.5, 1.0});
  std::vector<snell::Refraction<double>> out(queries.size());
  const auto before = snell::exactness_counters();
  snell::refract(queries, out);
  const auto after = snell::exactness_counters();
  EXPECT_EQ(after.fast + after.exact - before.fast - before.exact, queries.size());
  EXPECT_GE(after.exact - before.exact, 15u);  // the exactly critical oracle cases
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    const auto one = snell::refract(q.d, q.n, q.n1, q.n2);
    ASSERT_EQ(out[i].crossing, one.crossing) << i;
    ASSERT_EQ(out[i].direction, one.direction) << i;
    ASSERT_EQ(out[i].cos_t, one.cos_t) << i;
    ASSERT_EQ(out[i].eta, one.eta) << i;
  }
}

TEST(RefractionBatch, BadQueryThrowsNamingTheFirstBadIndex) {
  std::vector<snell::RefractionQuery> queries(200, {{0, 0, -1}, {0, 0, 1}, 1.0, 1.5});
  queries[137].n1 = std::numeric_limits<double>::quiet_NaN();
  queries[37].n2 = -2;  // the first bad one, though a later one is bad too
  std::vector<snell::Refraction<double>> out(queries.size());
  EXPECT_TRUE(message_of([&] { snell::refract(queries, out); }).find("query 37: refract: n2 = -2") !=
              std::string::npos);
  std::vector<snell::Refraction<double>> small(3);
  EXPECT_THROW(snell::refract(queries, small), snell::InvalidInput);
}

TEST(RefractionBatch, EveryKindOfBadQueryIsFoundWhereverItIs) {
  // The batch form validates only what its fast path declines; the fast path must decline every
  // kind of bad value in every field, and the message must be the scalar validation's.
  auto has = [](const std::string& msg, const char* what) { return msg.find(what) != std::string::npos; };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const snell::RefractionQuery good{{0.6, 0, -0.8}, {0, 0, 1}, 1.0, 1.5};
  for (std::size_t field = 0; field < 8; ++field)
    for (double bad : {nan, -nan, inf, -inf}) {
      std::vector<snell::RefractionQuery> queries(300, good);  // the batch works in blocks of 256
      snell::RefractionQuery& q = queries[265];
      double* const fields[8] = {&q.d.x, &q.d.y, &q.d.z, &q.n.x, &q.n.y, &q.n.z, &q.n1, &q.n2};
      *fields[field] = bad;
      std::vector<snell::Refraction<double>> out(queries.size());
      EXPECT_TRUE(has(message_of([&] { snell::refract(queries, out); }), "query 265: refract:"))
          << field << ' ' << bad;
    }
  for (int which = 0; which < 6; ++which) {
    std::vector<snell::RefractionQuery> queries(70, good);
    snell::RefractionQuery& q = queries[3];
    if (which == 0) q.d = {0, -0.0, 0};
    if (which == 1) q.n = {-0.0, 0, 0};
    if (which == 2) q.n1 = 0;
    if (which == 3) q.n2 = -0.0;
    if (which == 4) q.n1 = -1e-300;
    if (which == 5) q.n2 = -2;
    std::vector<snell::Refraction<double>> out(queries.size());
    EXPECT_TRUE(has(message_of([&] { snell::refract(queries, out); }), "query 3: refract:")) << which;
  }
  // Subnormal components and a subnormal index are valid.
  std::vector<snell::RefractionQuery> queries(5, good);
  queries[1].d = {4.9e-324, 0, -1}, queries[2].n1 = 4.9e-324;
  std::vector<snell::Refraction<double>> out(queries.size());
  EXPECT_NO_THROW(snell::refract(queries, out));
}

}  // namespace
