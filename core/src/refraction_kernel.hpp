#pragma once
// Private: the fast path of the certified refraction kernel, in extended (pair) arithmetic.
//
// One inline function, kernel<Want>(), evaluates the cancellation-free closed form of
// refraction.hpp (docs/EXACTNESS.md) together with a rigorous bound on its error, and says
// whether the bound certifies the result. It is written without branches on the data (selects
// only), so that the batch entry point's loop vectorises; the scalar entry point calls the same
// function for one ray. Both are compiled for several x86-64 levels (target clones): the FMA that
// makes the pair products exact is then one instruction, or a call to glibc's exact fma on
// machines without it, with bit-identical results (fp-contract is off for this code).
//
// Notation: u = 2^-53 (unit roundoff of double), u2 = u². Values are pairs hi + lo kept
// *unnormalised*: |lo| <= σ |hi| with a small spread σ = αu stated next to each pair, rather than
// renormalised to |lo| <= u |hi| after every operation. Products and sums keep every first-order
// error term (FMA) and drop only second-order ones; each result carries a relative (or, where
// marked, absolute) error bound in units of u2, derived next to it from the lemmas below. The
// results need about 60 correct bits (the budgets: 2^-54 = 2^52 u2 absolute for directions,
// 2^-52 relative for Fresnel terms), the pairs give about 100, so the constant parts of the
// bounds (a few thousand u2 at most) are far below the budgets; only where the exact answer is
// ill-conditioned in the inputs — K near 0 (the critical angle), M near 0 (Brewster's angle, for
// Rp only), p near 0 (grazing) — do the bounds depend on the data and get checked. Bounds are
// evaluated in double from approximate values, so each check carries a factor 1.001 of slack;
// lemma constants are rounded up, and the (1 + O(u)) factors of products of bounds are absorbed
// in that rounding (every spread here is below 60u, so they are below 1 + 2^-40).
#include <snell/core/refraction.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace snell::detail::kernel {

// Every function here is always_inline: each is compiled into its caller's target clone (the
// x86-64 level with FMA). Left to the inliner, the scalar path kept mul, dot3 and combine out of
// line, compiled for the baseline, where every std::fma is a call into glibc.

struct DD {
  double hi, lo;  ///< the value hi + lo; |lo| <= σ |hi| with the spread σ stated at each use
};
[[gnu::always_inline]] inline DD two_prod(double a, double b) {  // exact; spread u
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}
[[gnu::always_inline]] inline DD two_sum(double a, double b) {  // exact; spread u
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
[[gnu::always_inline]] inline DD fast_two_sum(double a, double b) {  // exact when |a| >= |b| (or a == 0); spread u
  const double s = a + b;
  return {s, b - (s - a)};
}
// The same value with spread u: exact for every pair here (their spreads are far below 1).
[[gnu::always_inline]] inline DD normalized(DD a) { return fast_two_sum(a.hi, a.lo); }
// x y, x and y of spreads αu and βu: the exact e = x.hi y.hi - hi (FMA) and the cross terms
// x.hi y.lo, x.lo y.hi are added with two roundings, each at most u of a value at most
// (1 + α + β) u |x.hi y.hi|; x.lo y.lo (at most αβ u2 |x.hi y.hi|) is dropped. Error
// <= (2 + α + 2β + αβ) u2 |x.hi y.hi|, spread (1 + α + β) u. (Pass the larger spread as x.)
[[gnu::always_inline]] inline DD mul(DD x, DD y) {
  const double h = x.hi * y.hi;
  return {h, std::fma(x.lo, y.hi, std::fma(x.hi, y.lo, std::fma(x.hi, y.hi, -h)))};
}
// x b, x of spread αu: one rounding of x.lo b + e. Error <= (1 + α) u2 |x.hi b|, spread (1 + α) u.
[[gnu::always_inline]] inline DD mul(DD x, double b) {
  const double h = x.hi * b;
  return {h, std::fma(x.lo, b, std::fma(x.hi, b, -h))};
}
// x + y (spreads αu, βu): the two his summed exactly, their error and the los added with two
// roundings. Error <= ((2α + 1) |x.hi| + (2β + 1) |y.hi|) u2; when x and y have one sign (no
// cancellation), spread (1 + max(α, β)) u.
[[gnu::always_inline]] inline DD add(DD x, DD y) {
  const DD s = two_sum(x.hi, y.hi);
  return {s.hi, s.lo + (x.lo + y.lo)};
}
[[gnu::always_inline]] inline DD neg(DD a) { return {-a.hi, -a.lo}; }
[[gnu::always_inline]] inline DD times_sign(DD a, double s) { return {a.hi * s, a.lo * s}; }  // s = ±1 (or 2s): exact
// a0 b0 + a1 b1 + a2 b2 (Ogita–Rump–Oishi Dot2, kept as a pair), normalised (spread u): absolute
// error <= 11 u2 Σ|a_i b_i| (the products and the two sums are exact; four roundings accumulate
// the error terms, each at most u of a value at most 2u Σ|a_i b_i|; and when the sum cancels
// below its error terms, the final fast_two_sum may round once more, by u of at most
// 3u Σ|a_i b_i|). For a sum of squares that is a relative 11 u2.
[[gnu::always_inline]] inline DD dot3(double a0, double a1, double a2, double b0, double b1, double b2) {
  const DD t0 = two_prod(a0, b0), t1 = two_prod(a1, b1), t2 = two_prod(a2, b2);
  const DD s1 = two_sum(t0.hi, t1.hi);
  const DD s2 = two_sum(s1.hi, t2.hi);
  return fast_two_sum(s2.hi, t0.lo + t1.lo + t2.lo + s1.lo + s2.lo);
}
// √x for x of spread u, from s = sqrt(x.hi) (correctly rounded) and r ≈ 1/s with relative error
// <= 16u, by one Newton step: relative error <= 28 u2 (the step's own error u2 s / 8 · 9, the
// rounding of the residual 1.5 u2, and r's error 16u times the correction's size 1.5u); spread
// 1.1 u (the residual x.hi - s² + x.lo is at most 2.01 u x.hi).
[[gnu::always_inline]] inline DD sqrt_from(DD x, double s, double r) {
  return {s, (std::fma(-s, s, x.hi) + x.lo) * (0.5 * r)};
}
// 1/x for x of spread αu, from y ≈ 1/x.hi with relative error <= 16u, by one Newton step: with
// E = 1 - x y (|E| <= (16 + α) u), the computed e is within (32 + 2α) u2 of E (three roundings),
// and y (1 + e) is 1/x (1 - E² + ...) plus the rounding of y e. Relative error
// <= ((16 + α)² + 3α + 48) u2, spread (16 + α) u.
[[gnu::always_inline]] inline DD reciprocal_from(DD x, double y) {
  const double e = std::fma(-x.hi, y, 1.0) - x.lo * y;
  return {y, y * e};
}
// a d + b n for one component, rounded once to nearest double, for a and b of spreads at most
// αu: the products' his are summed exactly and everything else (their error terms, a.lo d and
// b.lo n) is added with four roundings, each at most u of a value at most (3 + α) u M, with
// M = |a.hi d| + |b.hi n|. The pair's error is at most |a d| rel_a + |b n| rel_b + 4 (3 + α) u2 M.
[[gnu::always_inline]] inline double combine(DD a, double d, DD b, double n) {
  const DD x = two_prod(a.hi, d), y = two_prod(b.hi, n);
  const DD s = two_sum(x.hi, y.hi);
  return s.hi + std::fma(a.lo, d, std::fma(b.lo, n, (s.lo + x.lo) + y.lo));
}
[[gnu::always_inline]] inline double round_dd(DD x) { return x.hi + x.lo; }

// The kernel works on vectors d and n whose |x| + |y| + |z| lies in [2^-59, 2^60] and on
// indices in [2^-60, 2^60]. Then each vector's largest component lies in [2^-61, 2^60], D2 and N2
// in [2^-122, 2^122], and every product the kernel forms (up to degree 15 in the inputs, in the
// reciprocal below) stays inside double's range; a small component may be anything (0, or even
// subnormal): the only roundings that can then underflow are those in the dot products, each at
// most 2^-1075 absolute, which kTiny covers in p's bound and which are relatively below 2^-940
// in D2 and N2 (inside the rounding-up of their 11 u2). Inputs outside are first scaled by powers
// of two (exactly, so the answer does not change): see unit_scale(). The tests are cheap (a sum
// per vector, no test per component) and false for NaN, infinities, the zero vector and
// non-positive indices, so an invalid input is never certified.
constexpr double kRangeMin = 0x1p-60, kRangeMax = 0x1p+60, kVectorMin = 0x1p-59;
[[gnu::always_inline]] inline bool vector_in_range(double a, double b, double c) {
  // fl(|a| + |b| + |c|) is at least the largest |component| (rounding is monotone): <= 2^60
  // bounds them all, and >= 2^-59 makes the largest at least 2^-59 (1 - 2u) / 3 > 2^-61.
  const double s = std::fabs(a) + std::fabs(b) + std::fabs(c);
  return (s >= kVectorMin) & (s <= kRangeMax);  // bitwise: keeps loops vectorisable
}
[[gnu::always_inline]] inline bool indices_in_range(double n1, double n2) {
  return (n1 >= kRangeMin) & (n1 <= kRangeMax) & (n2 >= kRangeMin) & (n2 <= kRangeMax);
}
[[gnu::always_inline]] inline bool in_range(double dx, double dy, double dz, double nx, double ny, double nz, double n1,
                     double n2) {
  return vector_in_range(dx, dy, dz) & vector_in_range(nx, ny, nz) & indices_in_range(n1, n2);
}

// The power of two s = 2^-e that brings max|x_i| into [1, 2), so that |x| + |y| + |z| lies in
// [1, 6): in range. 0 when no such scaling is exact: a non-finite or zero (or wholly subnormal)
// input, or a small component that scaling down would round into the subnormals. Scalar only.
[[gnu::always_inline]] inline double unit_scale(double a, double b, double c) {
  const double m = std::max(std::fabs(a), std::max(std::fabs(b), std::fabs(c)));
  if (!(m >= 0x1p-1022 && m <= 0x1p+1020)) return 0.0;
  const double s = std::ldexp(1.0, -std::ilogb(m)), back = 1.0 / s;  // powers of two: exact
  return ((a * s) * back == a && (b * s) * back == b && (c * s) * back == c) ? s : 0.0;
}

constexpr double u2 = 0x1p-106;
// Absolute slack for roundings that may have underflowed (see vector_in_range): in the dot
// products, and in products of p once p is below its own error bound (then uncertified anyway).
constexpr double kTiny = 0x1p-1000;
constexpr double kDirectionBudget = 0x1p-54;  // absolute, before rounding to double
constexpr double kFresnelBudget = 0x1p-52;    // relative, before rounding to double
constexpr double kSlack = 1.001;              // for bounds evaluated from approximate values

enum Want : unsigned { refraction = 1, reflection = 2, fresnel = 4 };

// A cheaper filter in plain double for the batch form: true only when the input is certainly
// totally internally reflected (K < 0, and d·n != 0 so that it is not tangent), for inputs in
// range (so false for every invalid input). Such a lane needs no direction; everything else goes
// to kernel<>(), which decides again (and may decide TIR too). The bound, with u = 2^-53 and
// γk = k u / (1 - k u):
//  - D², N² (sums of squares) and g = (n2 - n1)(n2 + n1) have relative error <= γ3 each, so
//    A = (g D²) N² has relative error <= γ11;
//  - p = d·n has absolute error e <= γ3 P, P = Σ|d_i n_i| (the computed P is within γ3 too);
//    p² then (2 γ3 + γ3² + u (1 + γ3)²) P² <= 7.01 u P², and B = n1² p² at most 9.1 u n1² P²;
//  - the sum K = A + B rounds once more, by u (|A| + |B|);
// so |K - K̂| <= 14 u |Â| + 11 u (1 + 8u) n1² P̂²: below the 32 u (|Â| + n1² P̂²) tested
// (which also covers the roundings of the test itself). p != 0 is certain when
// |p̂| > 8 u P̂ >= γ3 P. In range (see in_range) nothing overflows; products of small
// components may underflow, adding at most 5 · 2^-1075 to p's error (hence the 2^-1000 in the
// test of p) and, through n1² p² with n1² <= 2^120 and |p| <= 2^122, below 2^-828 to K's (hence
// the 2^-800), and relatively below 2^-940 to D² and N² (inside the slack of 32 u over 14 u).
[[gnu::always_inline]] inline bool certainly_tir(double dx, double dy, double dz, double nx, double ny, double nz,
                          double n1, double n2) {
  const bool in = in_range(dx, dy, dz, nx, ny, nz, n1, n2);
  const double D2 = dx * dx + dy * dy + dz * dz, N2 = nx * nx + ny * ny + nz * nz;
  const double p = dx * nx + dy * ny + dz * nz;
  const double P = std::fabs(dx * nx) + std::fabs(dy * ny) + std::fabs(dz * nz);
  const double g = (n2 - n1) * (n2 + n1);
  const double A = g * D2 * N2, n1sq = n1 * n1;
  const double K = A + n1sq * (p * p);
  const double e_K = 0x1p-48 * (std::fabs(A) + n1sq * (P * P)) + 0x1p-800;  // 32 u (|A| + n1² P²)
  return in & (std::fabs(p) > 0x1p-50 * P + 0x1p-1000) & (K < -e_K);
}

struct Result {
  bool certified = false;
  bool tir = false;
  double t[3] = {0, 0, 0};
  double cos_t = 0;
  double cos_i = 0;
  double reflected[3] = {0, 0, 0};
  double Rs = 1, Rp = 1, R = 1, transmittance = 0;
};

// The fast path for one ray; see the header comment. d and n need not be unit; n1 and n2 must be
// positive, and all eight inputs finite and in range (see in_range; the callers scale when
// needed), else the result is not certified. No branch depends on the data, so a loop over rays
// vectorises.
template <unsigned W>
[[gnu::always_inline]] inline Result kernel(double dx, double dy, double dz, double nx, double ny,
                                            double nz, double n1, double n2) {
  Result r;
  // Invalid inputs are never certified (the batch form relies on it instead of validating
  // first): NaN, infinities, zero vectors and non-positive indices are all out of range.
  bool ok = in_range(dx, dy, dz, nx, ny, nz, n1, n2);

  // The polynomials, normalised (spread u). D2, N2: relative 11 u2. p: absolute e_p.
  const DD D2 = dot3(dx, dy, dz, dx, dy, dz), N2 = dot3(nx, ny, nz, nx, ny, nz);
  const DD p = dot3(dx, dy, dz, nx, ny, nz);
  const double P_abs = std::fabs(dx * nx) + std::fabs(dy * ny) + std::fabs(dz * nz);
  const double e_p = 12 * u2 * P_abs + kTiny;  // P_abs itself is within 3u
  const double sgn = std::copysign(1.0, p.hi);  // -1 when n faces d (p < 0)
  const DD q = times_sign(p, sgn);            // |p|
  ok &= q.hi > 2 * e_p;                       // else the side (or p == 0) is uncertain

  // K = g D² N² + n1² p², g = (n2 - n1)(n2 + n1): TIR iff K <= 0. g (from two exact sums,
  // spreads u): relative 6 u2, spread 3u, exactly 0 when n1 == n2. DN2 = D2 N2: 11 + 11 + 6 =
  // 28 u2, spread 3u. A = g DN2: 6 + 28 + 20.1 (mul, α = β = 3.01) = 55 u2, spread 7.1u.
  // B = n1² q² (q² spread 3u, then times the exact n1²: 6 + 10.1 u2, spread 5.1u), plus p's
  // share n1² e_p (2q + e_p) <= 2.5 n1² e_p q (as q > 2 e_p). The sum K, then normalised (exact):
  // (15.1 |A| + 11.2 B) u2 more. So |K - K̂| <= 71 u2 |A| + 28 u2 B + 2.5 n1² e_p q, below e_K.
  const DD g = mul(two_sum(n2, -n1), two_sum(n2, n1));
  const DD DN2 = mul(D2, N2);
  const DD A = mul(g, DN2);
  const DD n1sq = two_prod(n1, n1);
  const DD p2 = mul(q, q);
  const DD B = mul(p2, n1sq);
  const DD Ksum = add(A, B);
  const DD K = two_sum(Ksum.hi, Ksum.lo);
  const double e_K = kSlack * (u2 * (80 * std::fabs(A.hi) + 32 * B.hi) +
                               3.5 * n1sq.hi * e_p * q.hi) + kTiny;
  ok &= std::fabs(K.hi) * (1 - 0x1p-50) > e_K;  // |K.lo| <= u |K.hi|
  const bool tir = K.hi < 0;
  r.tir = tir;

  // One division gives every reciprocal the Newton steps below start from: c_inv ≈
  // 1/(n2 D N S √K Q q) (√K, Q and q set to 1 where not needed) in double. Each seed below is
  // within thirteen roundings of the reciprocal of the double it seeds (nine without Fresnel's
  // factors; the same doubles cancel exactly in the products, and X.hi is itself one rounding
  // from its factors): within 13.1u, inside the 16u the lemmas assume.
  const double D_hi = std::sqrt(D2.hi), N_hi = std::sqrt(N2.hi);
  const double sK_any = std::sqrt(std::max(K.hi, 0.0));
  const double sK = tir ? 0.0 : sK_any;
  const double sK1 = tir ? 1.0 : sK;
  const double S0 = n1 * q.hi + sK;  // = S.hi below, exactly
  const DD n2sq = two_prod(n2, n2);
  const double Q0 = (W & fresnel) ? n2sq.hi * q.hi + n1 * sK : 1.0;
  const double q0 = (W & fresnel) ? q.hi : 1.0;
  const double C = n2 * D_hi * N_hi * S0;
  const double c_inv = 1.0 / (C * sK1 * Q0 * q0);
  const double c1 = c_inv * sK1 * Q0 * q0;  // ≈ 1/(n2 D N S)
  const double y_c = c1 * S0;               // ≈ 1/(n2 D N)
  const double y_a = y_c * N_hi;            // ≈ 1/(n2 D)
  const double y_b = c1 * D_hi * N_hi;      // ≈ 1/(n2 S)
  const double r_D = y_a * n2, r_N = y_c * n2 * D_hi;
  const double inv_sK = c_inv * C * Q0 * q0;  // ≈ 1/√K

  // D, N: relative 28 + 5.5 = 34 u2, spread 1.1u. √K: 28 u2 + the share of e_K (below).
  const DD D = sqrt_from(D2, D_hi, r_D), N = sqrt_from(N2, N_hi, r_N);
  const DD rootK_any = sqrt_from(K, sK, inv_sK);
  const DD rootK{tir ? 0.0 : rootK_any.hi, tir ? 0.0 : rootK_any.lo};
  // S = n1 |p| + √K: both >= 0, no cancellation. n1 q: 2 u2, spread 2u; the sum 5.1 u2 more:
  // relative 35.1 u2 (below the 40 in e_S0) plus n1 e_p + e_K/√K absolute; spread 3.02u.
  const DD S = add(mul(q, n1), rootK);
  // 1/(n2 D): n2 D (36.1 u2, spread 2.11u) inverted: 36.1 + 382.3 = 419 u2, spread 18.2u.
  const DD X_a = mul(D, n2);
  const DD r_a = reciprocal_from(X_a, y_a);
  // 1/(n2 S): n2 S (39.2 u2, spread 4.03u) inverted: 39.2 + 461.3 = 501 u2 + rel_S, spread 20.1u.
  const DD r_b = reciprocal_from(mul(S, n2), y_b);
  // 1/(n2 D N): n2 D · N (36.1 + 34 + 8.7 = 78.8 u2, spread 4.22u) inverted: 78.8 + 469.5 =
  // 549 u2, spread 20.3u.
  const DD r_c = reciprocal_from(mul(X_a, N), y_c);

  r.cos_i = std::min(round_dd(mul(mul(r_c, n2), q)), 1.0);  // absolute e_p/(D N) + 600 u2
  if constexpr ((W & reflection) != 0) {
    // r = (d - w n) / D with w = 2p / N²: static bound. 1/D = n2 · 1/(n2 D): 438 u2, spread
    // 19.3u; 1/N: 34 + 343.7 = 378 u2, spread 17.1u; w: 378 + 38.2 (times 2q), then times 1/N
    // again: + 378 + 381.9 = 1176 u2, spread 37.2u; w/D: 1176 + 438 + 795.8 = 2410 u2, spread
    // 57.5u; combine 4 (3 + 57.5) = 242 u2. With |d_i/D| <= 1 and |w n_i/D| <= 2, and p's share
    // 2 e_p |n_i| / (N² D) <= 24 u2 + tiny: below 6000 u2, far inside the 2^-54 = 2^52 u2 budget
    // for every input, so no runtime check.
    const DD inv_D = mul(r_a, n2), inv_N = reciprocal_from(N, r_N);
    const DD w = mul(mul(inv_N, times_sign(q, 2 * sgn)), inv_N);  // 2p / N², as p = sgn q
    const DD w_D = mul(w, inv_D);
    for (int i = 0; i < 3; ++i) {
      const double di = i == 0 ? dx : (i == 1 ? dy : dz), ni = i == 0 ? nx : (i == 1 ? ny : nz);
      r.reflected[i] = std::clamp(combine(inv_D, di, neg(w_D), ni), -1.0, 1.0);
    }
  }
  // S's absolute error, split as e_S0 + e_K/√K (the second part divided out only in products).
  const double e_S0 = n1 * e_p + 40 * u2 * S.hi;
  const double inv_S_hi = y_b * n2;  // ≈ 1/S

  if constexpr ((W & refraction) != 0) {
    // a = n1/(n2 D): 419 + 19.2 = 439 u2, spread 19.3u. b = s g D/(n2 S) with s = sgn:
    // g D (6 + 34 + 10.6 = 50.6 u2, spread 5.12u) times 1/(n2 S): 50.6 + 501 + 135.3 = 687 u2
    // + rel_S, rel_S = (e_S0 + e_K/√K)/S; spread 26.3u. combine: 4 (3 + 26.3) = 118 u2 of
    // |a d_i| + |b n_i|, and |a d_i| <= η, |b n_i| <= |β|, β = ηc - cos θt. So
    // e_T <= (η + |β|) 805 u2 + |β| rel_S: tested as (η + |β|) 1024 u2 + |β| (e_S0 + e_K/√K)/S
    // <= budget, without dividing by √K.
    const DD a = mul(r_a, n1);
    const DD b = times_sign(mul(r_b, mul(g, D)), sgn);
    const double eta_hat = a.hi * D_hi, beta = std::fabs(b.hi) * N_hi;  // η and |β|
    const double e_T0 = kSlack * ((eta_hat + beta) * 1024 * u2 + beta * e_S0 * inv_S_hi);
    const bool t_ok = (e_T0 < kDirectionBudget) &
                      (kSlack * beta * e_K * inv_S_hi <= (kDirectionBudget - e_T0) * sK);
    // cos θt = √K / (n2 D N) = √K · 1/(n2 D N): 549 + 28 + 46.8 = 624 u2 relative (so absolute,
    // as cos θt <= 1), plus √K's share: |√K̂ - √K| <= e_K/√K̂, divided by n2 D N. Tested as
    // e_K <= (budget - 1024 u2) n2 D N √K.
    const bool c_ok = kSlack * e_K <= (kDirectionBudget - 1024 * u2) * n2 * D_hi * N_hi * sK;
    ok &= tir | (t_ok & c_ok);
    const double tx = combine(a, dx, b, nx), ty = combine(a, dy, b, ny), tz = combine(a, dz, b, nz);
    r.t[0] = tir ? 0.0 : std::min(std::max(tx, -1.0), 1.0);
    r.t[1] = tir ? 0.0 : std::min(std::max(ty, -1.0), 1.0);
    r.t[2] = tir ? 0.0 : std::min(std::max(tz, -1.0), 1.0);
    r.cos_t = tir ? 0.0 : std::min(std::max(round_dd(mul(r_c, rootK)), 0.0), 1.0);
  }

  if constexpr ((W & fresnel) != 0) {
    // rs = -g D²N²/S², rp = g M/Q², Ts = 4 n1 q √K/S², Tp = 4 n1 n2² q √K/Q², with
    // M = (n1² + n2²) p² - n1² D² N² (cancels near Brewster's angle: absolute error e_M). Here
    // (off the batch path) the intermediates are normalised, so each product of two adds at most
    // 6 u2: 1/S = n2 · 1/(n2 S): 522 u2 + rel_S; Q (28 + 6 + 2.1 + 7 = 43.1 u2 + rel_Q) inverted
    // from the seed: 43.1 + 340 = 384 u2 + rel_Q; rs (g DN2 55 u2, times 1/S² 1050 u2) <= 1111
    // u2 + 2 rel_S and Rs = rs² <= 2228 u2 + 4 rel_S; rp <= 6 + 10 + 774 + 6 = 796 u2 + 2 rel_Q +
    // e_M/|M| and Rp <= 1598 u2 + 4 rel_Q + 2 e_M/|M|; M1 <= 24 u2, M2 <= 41 u2 of their sizes
    // (plus p's share), within e_M; q √K 4 n1 <= 36 u2 + rel_q + rel_K/2, Ts <= 1092 u2 +
    // 2 rel_S + ..., Tp <= 822 u2 + 2 rel_Q + ...; the means (R, 1 - R) add 3 u2. Tested with
    // 4096 u2 (Rs, Rp, R) and 2048 u2 (Ts, Tp).
    const DD inv_S = normalized(mul(r_b, n2));
    const DD Q = normalized(add(mul(n2sq, q), mul(rootK, n1)));
    const DD inv_Q = normalized(reciprocal_from(Q, c_inv * C * sK1 * q0));
    const DD M1 = normalized(mul(normalized(add(n1sq, n2sq)), p2)), M2 = normalized(mul(DN2, n1sq));
    const DD M = normalized(add(M1, neg(M2)));
    const double e_M = kSlack * ((n1sq.hi + n2sq.hi) * e_p * 3.5 * q.hi +
                                 u2 * 48 * (M1.hi + M2.hi)) + kTiny;
    const DD inv_S2 = normalized(mul(inv_S, inv_S)), inv_Q2 = normalized(mul(inv_Q, inv_Q));
    const DD rs = normalized(mul(normalized(mul(g, DN2)), inv_S2));
    const DD rp = normalized(mul(normalized(mul(g, M)), inv_Q2));
    const DD Rs = normalized(mul(rs, rs)), Rp = normalized(mul(rp, rp));
    const DD qK4 = normalized(mul(normalized(mul(q, normalized(rootK))), 4 * n1));
    const DD Ts = normalized(mul(qK4, inv_S2)), Tp = normalized(mul(normalized(mul(qK4, n2sq)), inv_Q2));
    // Relative bounds (a u2 constant each, plus the data-dependent terms):
    const double rel_S = (e_S0 + e_K * inv_sK) * inv_S_hi;
    const double rel_Q = (n2sq.hi * e_p + n1 * e_K * inv_sK) * inv_Q.hi;
    const double rel_q = e_p * c_inv * C * sK1 * Q0;  // e_p / q
    const double rel_K = e_K * inv_sK * inv_sK;       // e_K / K
    const bool rs_ok = kSlack * (4 * rel_S + 4096 * u2) <= kFresnelBudget;
    // Rp: 2 e_M/|M| + 4 rel_Q + 4096 u2, tested multiplied by |M|; exactly 0 when g == 0.
    const bool rp_ok = (g.hi == 0) | (kSlack * (2 * e_M + (4 * rel_Q + 4096 * u2) * std::fabs(M.hi)) <=
                                      kFresnelBudget * std::fabs(M.hi));
    const bool ts_ok = kSlack * (rel_q + rel_K + 2 * std::max(rel_S, rel_Q) + 2048 * u2) <= kFresnelBudget;
    ok &= tir | (rs_ok & rp_ok & ts_ok);
    r.Rs = tir ? 1.0 : std::min(round_dd(Rs), 1.0);
    r.Rp = tir ? 1.0 : std::min(round_dd(Rp), 1.0);
    r.R = tir ? 1.0 : std::min(round_dd(mul(add(Rs, Rp), 0.5)), 1.0);
    r.transmittance = tir ? 0.0 : std::min(round_dd(mul(add(Ts, Tp), 0.5)), 1.0);
  }
  r.certified = ok;
  return r;
}

}  // namespace snell::detail::kernel
