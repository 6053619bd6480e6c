#pragma once
// snell/core/refraction.hpp — what happens to a ray at the interface between two media.
//
// Conventions, stated before any code:
//  - d is the incident direction (pointing along travel), n the surface normal. Neither needs to be
//    unit; n may point either way: the kernel orients it against d (n̂ with d̂·n̂ < 0).
//  - n1 is the index on the side the ray comes from, n2 the index on the other side; eta = n1 / n2.
//  - cos θi = -d̂·n̂ > 0; cos θt = sqrt(1 - eta² (1 - cos² θi)).
//
// One decision: the ray is refracted, totally internally reflected, or tangent to the surface.
// Total internal reflection (TIR) iff n1² |d×n|² >= n2² |d|² |n|², decided exactly for the inputs
// (equality, exactly critical, is TIR: nothing is transmitted, R = 1). A tangent ray (d·n == 0
// exactly) does not cross: nothing is transmitted, R = 1, the reflected direction is d̂.
// refract(), fresnel() and interact() all take that decision in the same function and share one
// cos θt, so they can never disagree.
//
// Accuracy for double (proved in docs/EXACTNESS.md, tested against ../shared/data/refraction):
//  - T, cos θt and the reflected direction: every component within 2^-53 of the exact value for
//    the given inputs, at any incidence including one ulp from the critical angle;
//  - Rs, Rp, R and the transmittance 1 - R: within 4 ulps.
// A fast path in pair arithmetic (about 100 bits) with a rigorous error bound handles all but the
// hardest inputs; exact arithmetic (GMP, MPFR) takes over when its bound cannot certify the
// result. Vector lengths from 1e-150 to 1e150 neither overflow nor underflow.
//
// For other scalars (ceres::Jet) the same cancellation-free algebra is evaluated in S, and the
// decision is taken on the values by the same exact predicate, so derivatives flow through T,
// cos θt and the Fresnel terms.
//
// Bad input — a zero, NaN or infinite d or n, an index that is not a positive finite number —
// throws snell::InvalidInput naming the function and the argument.
#include <snell/core/error.hpp>
#include <snell/core/scalar.hpp>
#include <snell/core/vec3.hpp>

#include <iosfwd>
#include <span>
#include <type_traits>

namespace snell {

enum class Crossing {
  refracted,                  ///< transmitted into the second medium
  total_internal_reflection,  ///< at or beyond the critical angle: everything is reflected
  tangent,                    ///< d·n == 0: the ray runs along the surface and does not cross
};
std::ostream& operator<<(std::ostream& os, Crossing c);

template <class S>
struct Refraction {
  Crossing crossing = Crossing::refracted;
  Vec3<S> direction{};  ///< unit refracted direction T; zero unless refracted
  S cos_t{};            ///< cos θt, >= 0; zero unless refracted
  S eta{};              ///< n1 / n2

  bool refracted() const { return crossing == Crossing::refracted; }
};

template <class S>
struct Fresnel {
  S Rs{};             ///< s-polarised reflectance
  S Rp{};             ///< p-polarised reflectance
  S R{};              ///< unpolarised reflectance (Rs + Rp) / 2
  S transmittance{};  ///< 1 - R, computed directly (no cancellation when R is near 1)
};

template <class S>
struct Interaction {
  Refraction<S> refraction;
  Vec3<S> reflected{};  ///< unit mirror direction d̂ + 2 cos θi n̂
  Fresnel<S> fresnel;
  S cos_i{};            ///< cos θi >= 0
};

template <class S> std::ostream& operator<<(std::ostream& os, const Refraction<S>& r) {
  return os << "Refraction{" << r.crossing << ", T=" << r.direction << ", cos_t=" << r.cos_t
            << ", eta=" << r.eta << '}';
}
template <class S> std::ostream& operator<<(std::ostream& os, const Fresnel<S>& f) {
  return os << "Fresnel{Rs=" << f.Rs << ", Rp=" << f.Rp << ", R=" << f.R
            << ", 1-R=" << f.transmittance << '}';
}

namespace detail {
// The certified double kernel (core/src/refraction.cpp). `want` says which parts the caller needs;
// the decision and cos θt are computed the same way whatever it asks for.
enum Want : unsigned { want_refraction = 1, want_reflection = 2, want_fresnel = 4, want_all = 7 };
Interaction<double> interact_certified(const Vec3d& d, const Vec3d& n, double n1, double n2,
                                       unsigned want);
// The exact decision on double values, shared by every scalar type. Validates its inputs.
Crossing classify_crossing(const Vec3d& d, const Vec3d& n, double n1, double n2, const char* fn);
void validate_direction(const Vec3d& v, const char* fn, const char* arg);

template <class S> Vec3d values_of(const Vec3<S>& v) {
  return {value_of(v.x), value_of(v.y), value_of(v.z)};
}

// The same algebra as the certified kernel, free of cancellation (see docs/EXACTNESS.md):
//   D² = |d|², N² = |n|², p = d·n, q = |p|, g = (n2 - n1)(n2 + n1), K = g D² N² + n1² p²,
//   S = n1 q + √K, T = (n1 / (n2 D)) d - s (g D / (n2 S)) n with s = sign making s·n face d,
//   rs = -g D² N² / S², rp = g M / Q², M = (n1² + n2²) p² - n1² D² N², Q = n2² q + n1 √K.
template <class S>
Interaction<S> interact_generic(const Vec3<S>& d, const Vec3<S>& n, const S& n1, const S& n2) {
  using std::sqrt;
  const Crossing crossing =
      classify_crossing(values_of(d), values_of(n), value_of(n1), value_of(n2), "interact");
  const S D2 = squared_norm(d), N2 = squared_norm(n), p = dot(d, n);
  const bool n_faces_d = value_of(p) < 0;  // then n̂ = n/|n|, else n̂ = -n/|n|
  const S q = n_faces_d ? S(-p) : p;
  const S D = sqrt(D2), N = sqrt(N2);

  Interaction<S> out;
  out.refraction.crossing = crossing;
  out.refraction.eta = n1 / n2;
  out.cos_i = q / (D * N);
  out.reflected = (d - (S(2) * p / N2) * n) * (S(1) / D);
  if (crossing != Crossing::refracted) {
    out.fresnel = {S(1), S(1), S(1), S(0)};  // a tangent ray has p == 0: reflected is d̂
    return out;
  }
  const S g = (n2 - n1) * (n2 + n1);
  const S DN2 = D2 * N2;
  const S K = g * DN2 + n1 * n1 * p * p;
  const S rootK = sqrt(K);
  const S Ssum = n1 * q + rootK;
  const S a = n1 / (n2 * D);
  const S b = (n_faces_d ? S(-1) : S(1)) * g * D / (n2 * Ssum);
  out.refraction.direction = a * d + b * n;
  out.refraction.cos_t = rootK / (n2 * D * N);

  const S rs = -g * DN2 / (Ssum * Ssum);
  const S Q = n2 * n2 * q + n1 * rootK;
  const S M = (n1 * n1 + n2 * n2) * p * p - n1 * n1 * DN2;
  const S rp = g * M / (Q * Q);
  const S Ts = S(4) * n1 * q * rootK / (Ssum * Ssum);
  const S Tp = S(4) * n1 * n2 * n2 * q * rootK / (Q * Q);
  out.fresnel = {rs * rs, rp * rp, (rs * rs + rp * rp) / S(2), (Ts + Tp) / S(2)};
  return out;
}
}  // namespace detail

/// Everything at once: the decision, refracted and reflected directions, Fresnel terms.
template <class S>
Interaction<S> interact(const Vec3<S>& d, const Vec3<S>& n, const S& n1, const S& n2) {
  if constexpr (std::is_same_v<S, double>) {
    return detail::interact_certified(d, n, n1, n2, detail::want_all);
  } else {
    return detail::interact_generic(d, n, n1, n2);
  }
}

/// Refraction of d at a surface with normal n, from index n1 into index n2.
template <class S>
Refraction<S> refract(const Vec3<S>& d, const Vec3<S>& n, const S& n1, const S& n2) {
  if constexpr (std::is_same_v<S, double>) {
    return detail::interact_certified(d, n, n1, n2, detail::want_refraction).refraction;
  } else {
    return detail::interact_generic(d, n, n1, n2).refraction;
  }
}

/// Fresnel reflectances for unpolarised light; R = 1 under TIR and for a tangent ray.
template <class S>
Fresnel<S> fresnel(const Vec3<S>& d, const Vec3<S>& n, const S& n1, const S& n2) {
  if constexpr (std::is_same_v<S, double>) {
    return detail::interact_certified(d, n, n1, n2, detail::want_fresnel).fresnel;
  } else {
    return detail::interact_generic(d, n, n1, n2).fresnel;
  }
}

/// Mirror direction of d at a surface with normal n (either orientation): unit, d̂ - 2 (d̂·n̂) n̂.
template <class S>
Vec3<S> reflect(const Vec3<S>& d, const Vec3<S>& n) {
  if constexpr (std::is_same_v<S, double>) {
    return detail::interact_certified(d, n, 1.0, 1.0, detail::want_reflection).reflected;
  } else {
    detail::validate_direction(detail::values_of(d), "reflect", "d");
    detail::validate_direction(detail::values_of(n), "reflect", "n");
    using std::sqrt;
    return (d - (S(2) * dot(d, n) / squared_norm(n)) * n) * (S(1) / sqrt(squared_norm(d)));
  }
}

/// One ray for the batch form of refract().
struct RefractionQuery {
  Vec3d d, n;
  double n1 = 1, n2 = 1;
};

/// Batch refraction: out[i] = refract(q.d, q.n, q.n1, q.n2) for each query, bit for bit, several
/// times faster per ray (the certified fast path vectorises across rays). out must have the size
/// of queries. A bad query throws snell::InvalidInput naming its index (the first bad one); out is
/// then partly written.
void refract(std::span<const RefractionQuery> queries, std::span<Refraction<double>> out);

}  // namespace snell
