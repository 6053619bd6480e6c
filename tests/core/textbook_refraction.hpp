#pragma once
// The textbook double-precision refraction formula (as in most renderers), kept as the baseline
// that the tests show failing and the benchmarks measure against:
//   d̂ = d/|d|, n̂ = ±n/|n| with d̂·n̂ < 0, c = -d̂·n̂, k = 1 - η²(1 - c²), TIR iff k <= 0 (the
//   same convention as snell: exactly critical is TIR), T = η d̂ + (η c - √k) n̂.
#include <snell/core/vec3.hpp>

#include <cmath>

namespace snell::testing {

struct TextbookRefraction {
  bool tir = false;
  Vec3d t{};
  double cos_t = 0;
};

// Written with selects, not branches (the same operations as the usual `if (c < 0) flip n` and
// `if (k <= 0) return TIR`, so the same answers, bit for bit): a branch on n's side or on TIR is
// data-dependent, and on random rays it mispredicts unless the processor has learnt the inputs.
// The benchmarks cycle 4,096 cases, which it did learn: the branching form ran at 10 ns/ray there
// and 18.7 ns/ray on 8,192 cases (in cache both times, Ice Lake Xeon), while this form runs at
// 9.3–9.6 ns/ray on either. So the baseline no longer depends on what the predictor remembers.
template <class Real>
inline TextbookRefraction textbook_refract(const Vec3<Real>& d_in, const Vec3<Real>& n_in,
                                           Real n1, Real n2) {
  const Vec3<Real> d = normalized(d_in), n0 = normalized(n_in);
  const Real c0 = -dot(d, n0);
  const Real side = c0 < 0 ? Real(-1) : Real(1);  // flips n (exactly) to face against d
  const Vec3<Real> n = n0 * side;
  const Real c = c0 * side;
  const Real eta = n1 / n2;
  const Real k = Real(1) - eta * eta * (Real(1) - c * c);
  const bool tir = k <= 0;
  const Real ct = std::sqrt(tir ? Real(0) : k);
  const Vec3<Real> t = eta * d + (eta * c - ct) * n;
  const Vec3d t_out{double(t.x), double(t.y), double(t.z)};
  return {tir, tir ? Vec3d{} : t_out, tir ? 0.0 : double(ct)};
}

}  // namespace snell::testing
