#pragma once
// Private: the fast path of the certified refraction kernel, in double-double arithmetic.
//
// One inline function, kernel<Want>(), evaluates the cancellation-free closed form of
// refraction.hpp (docs/EXACTNESS.md) together with a rigorous bound on its error, and says
// whether the bound certifies the result. It is written without branches on the data (selects
// only), so that the batch entry point's loop vectorises; the scalar entry point calls the same
// function for one ray. Both are compiled for several x86-64 levels (target clones): the FMA that
// makes double-double products exact is then one instruction, or a call to glibc's exact fma on
// machines without it, with bit-identical results (fp-contract is off for this code).
//
// Notation: u = 2^-53 (unit roundoff of double), u2 = u². Every double-double (DD) value carries
// a relative (or, where marked, absolute) error bound in units of u2, derived next to it. The
// bounds are far below the budgets (2^-54 = 2^52 u2 absolute for directions, 2^-52 relative for
// Fresnel terms) except where the exact answer is ill-conditioned in the inputs: K near 0 (the
// critical angle), M near 0 (Brewster's angle, for Rp only), p near 0 (grazing). Those bounds are
// computed from the data; everything else is a constant. Bounds are evaluated in double from
// approximate values, so each check carries a factor 1.001 of slack.
#include <snell/core/refraction.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace snell::detail::kernel {

struct DD {
  double hi, lo;  ///< value hi + lo with |lo| <= u |hi|
};
inline DD two_prod(double a, double b) {  // exact
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}
inline DD two_sum(double a, double b) {  // exact
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
inline DD fast_two_sum(double a, double b) {  // exact when |a| >= |b| (or a == 0)
  const double s = a + b;
  return {s, b - (s - a)};
}
inline DD add(DD a, DD b) {  // absolute error <= 4 u2 (|a| + |b|)
  const DD s = two_sum(a.hi, b.hi);
  return fast_two_sum(s.hi, s.lo + a.lo + b.lo);
}
inline DD mul(DD a, DD b) {  // relative error <= 8 u2
  const DD p = two_prod(a.hi, b.hi);
  return fast_two_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi));
}
inline DD mul(DD a, double b) {  // relative error <= 4 u2
  const DD p = two_prod(a.hi, b);
  return fast_two_sum(p.hi, std::fma(a.lo, b, p.lo));
}
inline DD neg(DD a) { return {-a.hi, -a.lo}; }
inline DD times_sign(DD a, double s) { return {a.hi * s, a.lo * s}; }  // s = ±1: exact
// a0 b0 + a1 b1 + a2 b2 (Ogita–Rump–Oishi Dot2, kept as a pair): absolute error
// <= 11 u2 Σ|a_i b_i| (the products and the two sums are exact; four roundings accumulate the
// error terms, each at most u of a value at most 2u Σ|a_i b_i|; and when the sum cancels below
// its error terms, the final fast_two_sum may round once more, by u of at most 3u Σ|a_i b_i|).
inline DD dot3(double a0, double a1, double a2, double b0, double b1, double b2) {
  const DD t0 = two_prod(a0, b0), t1 = two_prod(a1, b1), t2 = two_prod(a2, b2);
  const DD s1 = two_sum(t0.hi, t1.hi);
  const DD s2 = two_sum(s1.hi, t2.hi);
  return fast_two_sum(s2.hi, t0.lo + t1.lo + t2.lo + s1.lo + s2.lo);
}
// √x from s = sqrt(x.hi) (correctly rounded) and r ≈ 1/s with relative error <= 12u, by one
// Newton step: relative error <= 24 u2 (the step's own error u2 s / 8 · 9, the rounding of the
// residual 1.5 u2, and r's error 12u times the correction's size 1.5u).
inline DD sqrt_from(DD x, double s, double r) {
  const double residual = std::fma(-s, s, x.hi) + x.lo;
  return fast_two_sum(s, residual * 0.5 * r);
}
// 1/x from y ≈ 1/x.hi with relative error e <= 12u, by one Newton step: relative error
// <= e² + 4 u2 <= 148 u2.
inline DD reciprocal_from(DD x, double y) {
  const double e = std::fma(-x.hi, y, 1.0) - x.lo * y;
  return fast_two_sum(y, y * e);
}
// a d + b n for one component, rounded once to nearest double: the pair's error is at most
// |a d| (rel_a + 6 u2) + |b n| (rel_b + 6 u2).
inline double combine(DD a, double d, DD b, double n) {
  const DD x = two_prod(a.hi, d), y = two_prod(b.hi, n);
  const DD s = two_sum(x.hi, y.hi);
  return s.hi + (s.lo + x.lo + y.lo + a.lo * d + b.lo * n);
}
inline double round_dd(DD x) { return x.hi + x.lo; }

// The kernel works on inputs whose non-zero components and indices lie in [2^-60, 2^60]: then
// every product it forms (up to degree 15 in the inputs, in the reciprocal below) stays inside
// double's range, and every rounding that could underflow is covered by kTiny. Inputs outside are
// first scaled by powers of two (exactly, so the answer does not change): see unit_scale().
constexpr double kRangeMin = 0x1p-60, kRangeMax = 0x1p+60;
inline bool in_range(double x) {
  const double a = std::fabs(x);
  return (x == 0) | ((a >= kRangeMin) & (a <= kRangeMax));  // bitwise: keeps loops vectorisable
}
inline bool in_range(double a, double b, double c) { return in_range(a) & in_range(b) & in_range(c); }

// The power of two 2^-e that brings max|x_i| into [1, 2), or 0 when that cannot bring every
// non-zero component into range (they span more than 2^60 between them). Scalar only.
inline double unit_scale(double a, double b, double c) {
  const double m = std::max(std::fabs(a), std::max(std::fabs(b), std::fabs(c)));
  if (!(m >= 0x1p-1022 && m <= 0x1p+1020)) return 0.0;
  const double s = std::ldexp(1.0, -std::ilogb(m));
  return in_range(a * s, b * s, c * s) ? s : 0.0;
}

constexpr double u2 = 0x1p-106;
// Absolute slack for roundings that may have underflowed: every input is 0 or at least 2^-60, so
// the terms of every sum are 0 or above 2^-900 and any rounding below 2^-1000 is covered by it.
constexpr double kTiny = 0x1p-1000;
constexpr double kDirectionBudget = 0x1p-54;  // absolute, before rounding to double
constexpr double kFresnelBudget = 0x1p-52;    // relative, before rounding to double
constexpr double kSlack = 1.001;              // for bounds evaluated from approximate values

enum Want : unsigned { refraction = 1, reflection = 2, fresnel = 4 };

// A cheaper filter in plain double for the batch form: true only when the input is certainly
// totally internally reflected (K < 0, and d·n != 0 so that it is not tangent), for inputs in
// range. Such a lane needs no direction; everything else goes to kernel<>(), which decides
// again (and may decide TIR too). The bound, with u = 2^-53 and γk = k u / (1 - k u):
//  - D², N² (sums of squares) and g = (n2 - n1)(n2 + n1) have relative error <= γ3 each, so
//    A = (g D²) N² has relative error <= γ11;
//  - p = d·n has absolute error e <= γ3 P, P = Σ|d_i n_i| (the computed P is within γ3 too);
//    p² then (2 γ3 + γ3² + u (1 + γ3)²) P² <= 7.01 u P², and B = n1² p² at most 9.1 u n1² P²;
//  - the sum K = A + B rounds once more, by u (|A| + |B|);
// so |K - K̂| <= 14 u |Â| + 11 u (1 + 8u) n1² P̂²: below the 32 u (|Â| + n1² P̂²) tested
// (which also covers the roundings of the test itself). p != 0 is certain when
// |p̂| > 8 u P̂ >= γ3 P. In range (see in_range) nothing overflows or underflows: every product
// is a normal double or an exact 0.
inline bool certainly_tir(double dx, double dy, double dz, double nx, double ny, double nz,
                          double n1, double n2) {
  const bool in = in_range(dx, dy, dz) & in_range(nx, ny, nz) & in_range(n1, n2, n2);
  const double D2 = dx * dx + dy * dy + dz * dz, N2 = nx * nx + ny * ny + nz * nz;
  const double p = dx * nx + dy * ny + dz * nz;
  const double P = std::fabs(dx * nx) + std::fabs(dy * ny) + std::fabs(dz * nz);
  const double g = (n2 - n1) * (n2 + n1);
  const double A = g * D2 * N2, n1sq = n1 * n1;
  const double K = A + n1sq * (p * p);
  const double e_K = 0x1p-48 * (std::fabs(A) + n1sq * (P * P));  // 32 u (|A| + n1² P²)
  return in & (std::fabs(p) > 0x1p-50 * P) & (K < -e_K);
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
// positive, and all eight inputs finite and in range (see in_range; the callers validate, and
// scale when needed). No branch depends on the data, so a loop over rays vectorises.
template <unsigned W>
[[gnu::always_inline]] inline Result kernel(double dx, double dy, double dz, double nx, double ny,
                                            double nz, double n1, double n2) {
  Result r;
  bool ok = in_range(dx, dy, dz) & in_range(nx, ny, nz) & in_range(n1, n2, n2);

  // The polynomials. D2, N2: relative 8 u2. p: absolute e_p.
  const DD D2 = dot3(dx, dy, dz, dx, dy, dz), N2 = dot3(nx, ny, nz, nx, ny, nz);
  const DD p = dot3(dx, dy, dz, nx, ny, nz);
  const double P_abs = std::fabs(dx * nx) + std::fabs(dy * ny) + std::fabs(dz * nz);
  const double e_p = 12 * u2 * P_abs + kTiny;  // P_abs itself is within 3u
  const double sgn = std::copysign(1.0, p.hi);  // -1 when n faces d (p < 0)
  const DD q = times_sign(p, sgn);            // |p|
  ok &= q.hi > 2 * e_p;                       // else the side (or p == 0) is uncertain

  // K = g D² N² + n1² p², g = (n2 - n1)(n2 + n1): TIR iff K <= 0. The two sums are exact pairs,
  // so g has relative error 8 u2 and is exactly 0 when n1 == n2; A = g D² N² relative 42 u2;
  // B = n1² p² absolute n1² e_p (2q + e_p) + 17 u2 B; their sum 4 u2 (|A| + B) more.
  const DD g = mul(two_sum(n2, -n1), two_sum(n2, n1));
  const DD DN2 = mul(D2, N2);
  const DD A = mul(g, DN2);
  const DD n1sq = two_prod(n1, n1);
  const DD p2 = mul(q, q);
  const DD B = mul(p2, n1sq);
  const DD K = add(A, B);
  const double e_K = kSlack * (u2 * (48 * std::fabs(A.hi) + 24 * B.hi) +
                               3.5 * n1sq.hi * e_p * q.hi) + kTiny;
  ok &= std::fabs(K.hi) * (1 - 0x1p-50) > e_K;  // |K.lo| <= u |K.hi|
  const bool tir = K.hi < 0;
  r.tir = tir;

  // One division gives every reciprocal the Newton steps below start from: C = n2 D N S,
  // and (for Fresnel) Q and q, all in double, each with relative error <= 12u.
  const double D_hi = std::sqrt(D2.hi), N_hi = std::sqrt(N2.hi);
  const double sK_any = std::sqrt(std::max(K.hi, 0.0));
  const double sK = tir ? 0.0 : sK_any;
  const double sK1 = tir ? 1.0 : sK;
  const double S0 = n1 * q.hi + sK;
  const DD n2sq = two_prod(n2, n2);
  const double Q0 = (W & fresnel) ? n2sq.hi * q.hi + n1 * sK : 1.0;
  const double q0 = (W & fresnel) ? q.hi : 1.0;
  const double C = n2 * D_hi * N_hi * S0;
  const double c_inv = 1.0 / (C * sK1 * Q0 * q0);
  const double inv_C = c_inv * sK1 * Q0 * q0;
  const double r_D = inv_C * n2 * N_hi * S0, r_N = inv_C * n2 * D_hi * S0;

  const DD D = sqrt_from(D2, D_hi, r_D), N = sqrt_from(N2, N_hi, r_N);  // relative 28 u2
  const DD rootK_any = sqrt_from(K, sK, c_inv * C * Q0 * q0);  // + e_K/K relative
  const DD rootK{tir ? 0.0 : rootK_any.hi, tir ? 0.0 : rootK_any.lo};
  const DD S = add(mul(q, n1), rootK);  // n1 |p| + √K: both >= 0, no cancellation
  const DD inv = reciprocal_from(mul(mul(mul(D, N), S), n2), inv_C);  // 1/(n2 D N S): 148 u2
  const DD inv_DN = mul(mul(S, inv), n2);  // 1/(D N): S cancels, relative 170 u2

  r.cos_i = std::min(round_dd(mul(q, inv_DN)), 1.0);  // absolute e_p/(D N) + 180 u2
  if constexpr ((W & reflection) != 0) {
    // r = (d - w n) / D with w = 2p / N²: static bound, |d_i/D| <= 1, |w n_i/D| <= 2, each with
    // relative error < 400 u2, plus p's share 2 e_p |n_i| / (N² D) <= 18 u2 + tiny: far inside
    // the 2^-54 budget for every input, so no runtime check.
    const DD inv_D = mul(inv_DN, N), inv_N = mul(inv_DN, D);
    const DD w = mul(mul(times_sign(q, 2 * sgn), inv_N), inv_N);  // 2p / N², as p = sgn q
    const DD w_D = mul(w, inv_D);
    for (int i = 0; i < 3; ++i) {
      const double di = i == 0 ? dx : (i == 1 ? dy : dz), ni = i == 0 ? nx : (i == 1 ? ny : nz);
      r.reflected[i] = std::clamp(combine(inv_D, di, neg(w_D), ni), -1.0, 1.0);
    }
  }
  // S's absolute error, split as e_S0 + e_K/√K (the second part divided out only in products).
  const double e_S0 = n1 * e_p + 40 * u2 * S.hi;
  const double inv_S_hi = inv.hi * n2 * D.hi * N.hi;  // ≈ 1/S
  const double inv_sK = c_inv * C * Q0 * q0;           // ≈ 1/√K

  if constexpr ((W & refraction) != 0) {
    // a = n1/(n2 D) = n1 S N inv: relative 200 u2 (S and N cancel). b = s g D/(n2 S) with
    // s = sgn: relative 250 u2 + rel_S, rel_S = (e_S0 + e_K/√K)/S.
    const DD a = mul(mul(mul(S, N), inv), n1);
    const DD b = times_sign(mul(mul(g, D2), mul(N, inv)), sgn);
    const double eta_hat = a.hi * D.hi, beta = std::fabs(b.hi) * N.hi;  // η and |β| = |ηc - cos θt|
    // e_T = (η + |β|) 300 u2 + |β| (e_S0 + e_K/√K)/S <= budget, tested without dividing by √K.
    const double e_T0 = kSlack * ((eta_hat + beta) * 300 * u2 + beta * e_S0 * inv_S_hi);
    const bool t_ok = (e_T0 < kDirectionBudget) &
                      (kSlack * beta * e_K * inv_S_hi <= (kDirectionBudget - e_T0) * sK);
    // cos θt = √K S inv: relative e_K/K + 250 u2, absolute error <= budget tested as
    // e_K <= (budget - 250 u2) n2 D N √K.
    const bool c_ok = kSlack * e_K <= (kDirectionBudget - 300 * u2) * n2 * D.hi * N.hi * sK;
    ok &= tir | (t_ok & c_ok);
    const double tx = combine(a, dx, b, nx), ty = combine(a, dy, b, ny), tz = combine(a, dz, b, nz);
    r.t[0] = tir ? 0.0 : std::min(std::max(tx, -1.0), 1.0);
    r.t[1] = tir ? 0.0 : std::min(std::max(ty, -1.0), 1.0);
    r.t[2] = tir ? 0.0 : std::min(std::max(tz, -1.0), 1.0);
    r.cos_t = tir ? 0.0 : std::min(std::max(round_dd(mul(mul(rootK, S), inv)), 0.0), 1.0);
  }

  if constexpr ((W & fresnel) != 0) {
    // rs = -g D²N²/S², rp = g M/Q², Ts = 4 n1 q √K/S², Tp = 4 n1 n2² q √K/Q², with
    // M = (n1² + n2²) p² - n1² D² N² (cancels near Brewster's angle: absolute error e_M).
    const DD inv_S = mul(mul(mul(D, N), inv), n2);  // 1/S: relative 200 u2 + rel_S
    const DD Q = add(mul(n2sq, q), mul(rootK, n1));
    const DD inv_Q = reciprocal_from(Q, c_inv * C * sK1 * q0);  // relative 160 u2 + rel_Q
    const DD M1 = mul(add(n1sq, n2sq), p2), M2 = mul(n1sq, DN2);
    const DD M = add(M1, neg(M2));
    const double e_M = kSlack * ((n1sq.hi + n2sq.hi) * e_p * 3.5 * q.hi +
                                 u2 * 40 * (M1.hi + M2.hi)) + kTiny;
    const DD inv_S2 = mul(inv_S, inv_S), inv_Q2 = mul(inv_Q, inv_Q);
    const DD rs = mul(mul(g, DN2), inv_S2), rp = mul(mul(g, M), inv_Q2);
    const DD Rs = mul(rs, rs), Rp = mul(rp, rp);
    const DD qK4 = mul(mul(q, rootK), 4 * n1);
    const DD Ts = mul(qK4, inv_S2), Tp = mul(mul(qK4, n2sq), inv_Q2);
    // Relative bounds (a u2 constant each, plus the data-dependent terms):
    const double rel_S = (e_S0 + e_K * inv_sK) * inv_S_hi;
    const double rel_Q = (n2sq.hi * e_p + n1 * e_K * inv_sK) * inv_Q.hi;
    const double rel_q = e_p * c_inv * C * sK1 * Q0;  // e_p / q
    const double rel_K = e_K * inv_sK * inv_sK;       // e_K / K
    const bool rs_ok = kSlack * (4 * rel_S + 1000 * u2) <= kFresnelBudget;
    // Rp: 2 e_M/|M| + 4 rel_Q + 1000 u2, tested multiplied by |M|; exactly 0 when g == 0.
    const bool rp_ok = (g.hi == 0) | (kSlack * (2 * e_M + (4 * rel_Q + 1000 * u2) * std::fabs(M.hi)) <=
                                      kFresnelBudget * std::fabs(M.hi));
    const bool ts_ok = kSlack * (rel_q + rel_K + 2 * std::max(rel_S, rel_Q) + 600 * u2) <= kFresnelBudget;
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
