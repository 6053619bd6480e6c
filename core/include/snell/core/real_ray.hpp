#pragma once
// snell/core/real_ray.hpp — a real ray through a sequence of conic and even-aspheric surfaces,
// templated on the scalar so that ceres::Jet flows through it (lens design differentiates the
// image-plane point with respect to curvatures, conic constants, aspheric coefficients and
// thicknesses).
//
// It is trace_real_ray (sequential.hpp) written once for any scalar S: conics by the closed-form
// intersection intersect_conic below, which intersect_surface calls too (one formula for both
// tracers); even aspheres by intersect_aspheric below (intersect_surface's certified Newton in
// double, then one Newton step in S from that root, i.e. implicit differentiation); the same
// refraction kernel (snell::refract<S>: certified for double, the same cancellation-free algebra
// for Jets; snell::reflect<S> at a mirror), and the same conventions (light along +z, surface 1's
// vertex at z = 0, c > 0 with the centre of curvature at larger z, thickness to the next vertex;
// after a mirror light travels towards −z and the thicknesses are negative, sequential.hpp). For S = double it
// reproduces trace_real_ray's image point to the last bits (tests/design/lens_design_test.cpp
// checks 1e-15), aspheres included (for double intersect_aspheric is intersect_surface).
//
// Discrete decisions (hit or miss, which root, vignetted, refracted or TIR) are taken on the
// values, never on the derivative parts, so a Jet trace branches exactly as the double trace.
// One case differs on purpose: a ray exactly tangent to the conic (discriminant exactly 0) is
// a hit for double, as in intersect_surface, but a miss for other scalars, because the
// derivative of √disc is infinite there (a Jet would carry an infinity, then a NaN).
//
//   std::vector<snell::ConicSurface<double>> s = snell::conic_surfaces(lens, 0.5875618);
//   const auto ray = snell::trace_conic_ray<double>(s, n_object, origin, direction, z_image);
//   if (ray.fate == snell::RayFate::arrived) use(ray.point);
#include <snell/core/refraction.hpp>
#include <snell/core/scalar.hpp>
#include <snell/core/sequential.hpp>
#include <snell/core/vec3.hpp>

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace snell {

/// One surface of a sequential lens (a conic, plus even-asphere terms when `aspheric` is not
/// empty), with its variable shape and thickness in S.
template <class S>
struct ConicSurface {
  S curvature{};              ///< 1/R in 1/mm
  S conic{};                  ///< k
  S thickness{};              ///< mm to the next vertex (or to the nominal image plane)
  double index_after = 1;     ///< refractive index of the gap after the surface
  double semi_diameter = 0;   ///< mm; 0 = unlimited
  /// A4, A6, …, A16 of r⁴ … r¹⁶ (at most 7), as SequentialSurface::aspheric. Not empty: the
  /// surface is intersected by intersect_aspheric (below), even when every value is 0 (a Jet
  /// coefficient at 0 still has a derivative).
  std::vector<S> aspheric;
  /// A reflecting surface (SequentialSurface::mirror): snell::reflect<S> instead of refract;
  /// index_after is then the index of the medium before it (the light returns into it).
  bool mirror = false;
};

/// +1 when light leaves the last surface along +z, −1 after an odd number of mirrors.
template <class S>
int final_direction_sign(std::span<const ConicSurface<S>> surfaces) {
  int sign = 1;
  for (const ConicSurface<S>& s : surfaces)
    if (s.mirror) sign = -sign;
  return sign;
}
template <class S>
int final_direction_sign(const std::vector<ConicSurface<S>>& surfaces) {
  return final_direction_sign(std::span<const ConicSurface<S>>(surfaces));
}

/// The index after a surface, signed as sequential.cpp's paraxial trace signs it: −n at a mirror
/// (n the signed index before it), else index_after with the sign of n (negative while the light
/// travels towards −z). For the paraxial operands (design/paraxial_residual.hpp) and the exit pupil
/// of the wavefront operand.
template <class S>
double signed_index_after(const ConicSurface<S>& s, double n) {
  return s.mirror ? -n : std::copysign(s.index_after, n);
}

/// The end of a ray: on the plane z = z_plane when it arrived, else where it stopped.
template <class S>
struct ConicRay {
  RayFate fate = RayFate::arrived;
  int surface = 0;     ///< 1-based surface where it stopped (fate != arrived)
  Vec3<S> point{};     ///< on the plane z = z_plane when arrived
  Vec3<S> direction{}; ///< unit, after the last surface
  /// Σ n·t from the origin to the last surface (t signed), as RealRay::optical_path, when arrived
  S optical_path{};
  Vec3<S> last_surface_point{};  ///< on the last surface (absolute z), when arrived
};

/// Where a line meets a conic through the origin (its vertex), F(p) = c (x² + y² + (1 + k) z²)
/// − 2z = 0, and the gradient there (∇F / 2: it points to −z at the vertex; not normalised).
template <class S>
struct ConicHit {
  S t{};          ///< p + t·d is the point (t may be negative: lines, not rays)
  Vec3<S> point{};
  Vec3<S> normal{};
};

/// The one closed-form conic intersection of snell's sequential tracers (intersect_surface, and
/// trace_conic_ray below): along p + t d, A t² + 2B t + C = 0, the root continuous with the
/// vertex plane's (c → 0), t = C / (−B + sign(−B) √(B² − AC)), free of cancellation; unless it
/// lies off the sheet through the vertex ((1 + k) c z > 1, a ray starting beyond the centre of
/// curvature), when the other root denom / A is taken. nullopt when the line misses. Decisions are
/// taken on values; a tangent line (discriminant exactly 0) is a hit for double but a miss for
/// other scalars, whose derivative of √disc would be infinite.
template <class S>
std::optional<ConicHit<S>> intersect_conic(const S& c, const S& conic, const Vec3<S>& p,
                                           const Vec3<S>& d) {
  using std::sqrt;
  const S kk = S(1) + conic;
  const S A = c * (d.x * d.x + d.y * d.y + kk * d.z * d.z);
  const S B = c * (p.x * d.x + p.y * d.y + kk * p.z * d.z) - d.z;
  const S C = c * (p.x * p.x + p.y * p.y + kk * p.z * p.z) - S(2) * p.z;
  const S disc = B * B - A * C;
  const double disc_value = value_of(disc);
  if (disc_value < 0 || (!std::is_same_v<S, double> && disc_value == 0)) return std::nullopt;
  const S root = disc_value > 0 ? S(sqrt(disc)) : S(0);
  // copysign(root, −B), decided on the value (signbit keeps ±0 as copysign does).
  const S denom = std::signbit(value_of(B)) ? S(-B + root) : S(-B - root);
  if (value_of(denom) == 0) return std::nullopt;
  ConicHit<S> h;
  h.t = C / denom;
  if (value_of(A) != 0 && value_of(c * kk * (p.z + h.t * d.z)) > 1) {
    const S other = denom / A;
    if (value_of(c * kk * (p.z + other * d.z)) <= 1) h.t = other;
  }
  h.point = p + h.t * d;
  h.normal = Vec3<S>(c * h.point.x, c * h.point.y, c * kk * h.point.z - S(1));
  return h;
}

/// The pieces of an even asphere's sag at ρ = r², in S, by the operations of sequential.cpp's
/// double sag_terms in the same order: the conic part c ρ / (1 + √D), D = 1 − (1 + k) c² ρ, its
/// ρ-derivative c / (2 √D), the aspheric part ρ² Σ A_{2j+4} ρ^j and its ρ-derivative (Horner).
template <class S>
struct AsphericSag {
  S conic{}, d_conic{}, aspheric{}, d_aspheric{}, root{};
};
/// nullopt where D ≤ 0 (the conic's square root undefined, or its slope infinite).
template <class S>
std::optional<AsphericSag<S>> aspheric_sag(const S& c, const S& k, std::span<const S> a,
                                           const S& rho) {
  using std::sqrt;
  const S kk = S(1) + k;
  const S D = S(1) - kk * c * c * rho;
  if (!(value_of(D) > 0)) return std::nullopt;
  AsphericSag<S> t;
  t.root = sqrt(D);
  t.conic = c * rho / (S(1) + t.root);
  t.d_conic = c / (S(2) * t.root);
  S q(0), dq(0);
  for (std::size_t i = a.size(); i-- > 0;) {
    q = q * rho + a[i];
    dq = dq * rho + S(static_cast<double>(i + 2)) * a[i];
  }
  t.aspheric = rho * rho * q;
  t.d_aspheric = rho * dq;
  return t;
}

/// Where a line meets an even asphere, by implicit differentiation: the root is converged in
/// double by intersect_surface (certified Newton, sequential.hpp) on the values, then, for a
/// scalar other than double, ONE Newton step t ← t₀ − f(t₀)/f′(t₀) is taken in S from that root,
/// f(t) = p_z + t d_z − sag(ρ(t)). At t₀ f ≈ 0 in value, so the value moves by at most the
/// certified bound (~e_f/|f′|), and the step's derivative part is −∂f/∂θ / ∂f/∂t, the implicit
/// function theorem's dt/dθ, exact (to the rounding of f(t₀), a few u, times f's second
/// derivatives). For double it is intersect_surface's answer as it is, so trace_conic_ray<double>
/// stays bit-identical to trace_real_ray. The normal is intersect_surface's:
/// (x g, y g, −√D), g = c + 2 √D a′(ρ). nullopt when intersect_surface misses or the step fails.
template <class S>
std::optional<ConicHit<S>> intersect_aspheric(const S& c, const S& k, std::span<const S> a,
                                              const Vec3<S>& p, const Vec3<S>& d) {
  const Vec3d pv(value_of(p.x), value_of(p.y), value_of(p.z));
  const Vec3d dv(value_of(d.x), value_of(d.y), value_of(d.z));
  std::optional<SurfaceIntersection> root;
  if constexpr (std::is_same_v<S, double>) {
    root = intersect_surface(c, k, a, pv, dv);
  } else {
    // The coefficients' values on the stack (intersect_surface throws for more than 7, as it
    // would have for the surface).
    constexpr std::size_t kTermsMax = 7;
    double values[kTermsMax];
    const std::size_t n = a.size() < kTermsMax ? a.size() : kTermsMax;
    for (std::size_t i = 0; i < n; ++i) values[i] = value_of(a[i]);
    if (a.size() > kTermsMax) {
      std::vector<double> all;
      for (const S& ai : a) all.push_back(value_of(ai));
      root = intersect_surface(value_of(c), value_of(k), all, pv, dv);  // throws
    } else {
      root = intersect_surface(value_of(c), value_of(k), std::span<const double>(values, n), pv, dv);
    }
  }
  if (!root) return std::nullopt;
  ConicHit<S> h;
  if constexpr (std::is_same_v<S, double>) {
    h.t = root->t, h.point = root->point, h.normal = root->normal;
    return h;
  } else {
    S t(root->t);
    {
      const S x = p.x + t * d.x, y = p.y + t * d.y, rho = x * x + y * y;
      const std::optional<AsphericSag<S>> st = aspheric_sag<S>(c, k, a, rho);
      if (!st) return std::nullopt;
      const S f = p.z + t * d.z - st->conic - st->aspheric;
      const S fp = d.z - (st->d_conic + st->d_aspheric) * S(2) * (x * d.x + y * d.y);
      if (value_of(fp) == 0) return std::nullopt;
      t = t - f / fp;
    }
    h.t = t;
    h.point = p + t * d;
    const std::optional<AsphericSag<S>> at =
        aspheric_sag<S>(c, k, a, h.point.x * h.point.x + h.point.y * h.point.y);
    if (!at) return std::nullopt;
    const S g = c + S(2) * at->root * at->d_aspheric;
    h.normal = Vec3<S>(h.point.x * g, h.point.y * g, -at->root);
    return h;
  }
}

/// The lens's surfaces at one wavelength in double, aspheric terms included (a surface whose
/// `aspheric` is empty is a plain conic), mirrors marked. Throws snell::InvalidInput for a mirror
/// whose medium_after differs in index from the medium before it.
inline std::vector<ConicSurface<double>> conic_surfaces(const SequentialLens& lens,
                                                        double wavelength_um) {
  std::vector<ConicSurface<double>> out;
  out.reserve(lens.surfaces.size());
  double n = lens.object_medium.index(wavelength_um);
  for (const SequentialSurface& s : lens.surfaces) {
    const double n_after = s.medium_after.index(wavelength_um);
    if (s.mirror) detail::check_mirror_medium(static_cast<int>(out.size()) + 1, n, n_after);
    out.push_back({s.curvature, s.conic, s.thickness, n_after, s.semi_diameter, s.aspheric,
                   s.mirror});
    n = n_after;
  }
  return out;
}

/// Traces origin + t·direction through the surfaces (index_before before surface 1), then to the
/// plane z = z_plane. Segments are lines (a surface may be met at t < 0), as in trace_real_ray;
/// a mirror reflects by snell::reflect<S> (the certified kernel for double, as trace_real_ray).
template <class S>
ConicRay<S> trace_conic_ray(std::span<const ConicSurface<S>> surfaces, double index_before,
                            const Vec3<S>& origin, const Vec3<S>& direction, double z_plane) {
  using std::sqrt;
  ConicRay<S> r;
  Vec3<S> o = origin, d = normalized(direction);
  double n = index_before;
  S z_vertex(0);
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ConicSurface<S>& s = surfaces[i];
    const int number = static_cast<int>(i) + 1;
    const Vec3<S> p(o.x, o.y, o.z - z_vertex);
    const std::optional<ConicHit<S>> hit =
        s.aspheric.empty()
            ? intersect_conic(s.curvature, s.conic, p, d)
            : intersect_aspheric<S>(s.curvature, s.conic, std::span<const S>(s.aspheric), p, d);
    if (!hit) {
      r.fate = RayFate::missed_surface, r.surface = number;
      return r;
    }
    const Vec3<S>& q = hit->point;
    if (s.semi_diameter > 0 &&
        value_of(q.x * q.x + q.y * q.y) > s.semi_diameter * s.semi_diameter) {
      r.fate = RayFate::vignetted, r.surface = number;
      return r;
    }
    if (s.mirror) {
      d = reflect(d, hit->normal);
    } else {
      const Refraction<S> out = refract(d, hit->normal, S(n), S(s.index_after));
      if (!out.refracted()) {
        r.fate = RayFate::total_internal_reflection, r.surface = number;
        return r;
      }
      d = out.direction;
    }
    r.optical_path += S(n) * hit->t;  // |d| = 1, so t is the signed length
    o = Vec3<S>(q.x, q.y, q.z + z_vertex);
    n = s.index_after;
    z_vertex += s.thickness;
  }
  const S t = (S(z_plane) - o.z) / d.z;
  r.point = o + t * d;
  r.direction = d;
  r.last_surface_point = o;
  return r;
}

template <class S>
ConicRay<S> trace_conic_ray(const std::vector<ConicSurface<S>>& surfaces, double index_before,
                            const Vec3<S>& origin, const Vec3<S>& direction, double z_plane) {
  return trace_conic_ray(std::span<const ConicSurface<S>>(surfaces), index_before, origin,
                         direction, z_plane);
}

}  // namespace snell
