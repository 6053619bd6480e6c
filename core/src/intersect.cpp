// Certified ray–triangle intersection (intersect.hpp; the proofs are in docs/EXACTNESS.md).
//
// Three predicates, each a filter with a static error bound and a GMP fallback:
//   edge     P(a, b) = det[a - o, b - o, d]            7 roundings per product term: |error| <= 8u Σ|terms|
//   orient   num     = det[a - o, b - a, c - a]        the same structure:            8u Σ|terms|
//   denom    den     = d · ((b - a) × (c - a))         6 roundings:                   8u Σ|terms|
// (u = 2^-53; the bound is rounded up from Shewchuk's (7 + 56u)u so that evaluating it in double
// is covered too, and an absolute 2^-1000 covers products that underflowed.) The crossing is at
// t = num / den; den = P(a,b) + P(b,c) + P(c,a) exactly, so its sign is the edges' common sign.
#include <snell/core/exactness.hpp>
#include <snell/core/intersect.hpp>

#include "expansion.hpp"
#include "intersect_impl.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace snell {

std::ostream& operator<<(std::ostream& os, const Ray& r) {
  return os << "Ray{o=" << r.origin << ", d=" << r.direction << ", t in (" << r.t_min << ", "
            << r.t_max << "]}";
}
std::ostream& operator<<(std::ostream& os, const Hit& h) {
  return os << "Hit{face=" << h.face << ", t=" << h.t << " ± " << h.t_error << ", p=" << h.point
            << " ± " << h.point_error << " (plane " << h.plane_error << ')' << (h.entering ? ", entering}" : ", leaving}");
}

namespace {

constexpr double u = 0x1p-53;
constexpr double kTiny = 0x1p-1000;  // covers roundings that underflowed

struct QVec {
  mpq_class x, y, z;
};
QVec exact(const Vec3d& v) { return {mpq_class(v.x), mpq_class(v.y), mpq_class(v.z)}; }
QVec sub(const QVec& a, const QVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
QVec cross(const QVec& a, const QVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
mpq_class dot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
int sign_of(double x) { return (x > 0) - (x < 0); }

ExactnessCounters& counters() { return exactness_counters(); }

// det[A, B, D] and Σ|terms| for A, B, D in double.
struct Estimate {
  double value, bound;
};
[[gnu::always_inline]] inline Estimate det3(const Vec3d& A, const Vec3d& B, const Vec3d& D) {
  const double value = D.x * (A.y * B.z - A.z * B.y) + D.y * (A.z * B.x - A.x * B.z) +
                       D.z * (A.x * B.y - A.y * B.x);
  const double perm = std::fabs(D.x) * (std::fabs(A.y * B.z) + std::fabs(A.z * B.y)) +
                      std::fabs(D.y) * (std::fabs(A.z * B.x) + std::fabs(A.x * B.z)) +
                      std::fabs(D.z) * (std::fabs(A.x * B.y) + std::fabs(A.y * B.x));
  return {value, 8 * u * perm + kTiny};
}

// det3(a - o, b - o, d), det3(b - o, c - o, d) and det3(c - o, a - o, d) (the edge functions
// P(a, b), P(b, c), P(c, a) and their bounds) in lanes 0, 1, 2 of one vector of four doubles
// (lane 3 repeats lane 0): each lane does det3's operations in its order, so the same bits, in a
// third of the instructions (an AVX2 vector in complete_point's x86-64-v3 clone, two SSE2 halves
// in the default one).
using Double4 = double __attribute__((vector_size(32)));
struct EdgeEstimates {
  Double4 value, bound;
};
[[gnu::always_inline]] inline EdgeEstimates edge_estimates(const Vec3d& a, const Vec3d& b, const Vec3d& c,
                                                           const Vec3d& o, const Vec3d& d) {
  Double4 X[3], Y[3];  // [axis]: the edges' first and second corners − o, an edge per lane
  for (std::size_t k = 0; k < 3; ++k) {
    X[k] = Double4{a[k], b[k], c[k], a[k]} - o[k];
    Y[k] = __builtin_shufflevector(X[k], X[k], 1, 2, 0, 1);
  }
  const Double4 value = d.x * (X[1] * Y[2] - X[2] * Y[1]) + d.y * (X[2] * Y[0] - X[0] * Y[2]) +
                        d.z * (X[0] * Y[1] - X[1] * Y[0]);
  // The products' magnitudes (the sign bit cleared, as std::fabs does).
  using Bits4 = std::int64_t __attribute__((vector_size(32)));
  Double4 m[6] = {X[1] * Y[2], X[2] * Y[1], X[2] * Y[0], X[0] * Y[2], X[0] * Y[1], X[1] * Y[0]};
  for (Double4& v : m) v = (Double4)((Bits4)v & std::numeric_limits<std::int64_t>::max());
  const Double4 perm = std::fabs(d.x) * (m[0] + m[1]) + std::fabs(d.y) * (m[2] + m[3]) + std::fabs(d.z) * (m[4] + m[5]);
  return {value, 8 * u * perm + kTiny};
}

// The exact sign of P(a, b) and, when it is 0, of the coefficients Simulation of Simplicity
// needs, by floating-point expansions: exact as long as no product underflows or overflows, which
// holds when every non-zero coordinate difference lies in [2^-300, 2^300]; otherwise GMP.
using detail::Expansion;
using E2 = Expansion<2>;
using E8 = Expansion<8>;
using E16 = Expansion<16>;

[[gnu::always_inline]] inline bool expansion_safe(const E2 (&v)[3]) {
  for (const E2& e : v)
    for (std::size_t i = 0; i < e.size(); ++i) {
      const double m = std::fabs(e[i]);
      if (m < 0x1p-300 || m > 0x1p+300) return false;
    }
  return true;
}
// x_i y_j - x_j y_i, exactly.
[[gnu::always_inline]] inline E16 cross_component(const E2& xi, const E2& yj, const E2& xj, const E2& yi) {
  E16 out;
  out.add(xi.times<2, 8>(yj));
  out.add(xj.times<2, 8>(yi).negated());
  return out;
}
// x_i d_j - x_j d_i for a vector of differences x and the direction d (degree 2).
[[gnu::always_inline]] inline E8 cross_with_direction(const E2& xi, double dj, const E2& xj, double di) {
  E8 out;
  out.add(xi.times<4>(dj));
  out.add(xj.times<4>(di).negated());
  return out;
}
// The exact sign of det[X, Y, Z] = Z · (X × Y) for vectors of (at most two-term) expansions.
[[gnu::always_inline]] inline int det3_sign(const E2 (&X)[3], const E2 (&Y)[3], const E2 (&Z)[3]) {
  const E16 C[3] = {cross_component(X[1], Y[2], X[2], Y[1]), cross_component(X[2], Y[0], X[0], Y[2]),
                    cross_component(X[0], Y[1], X[1], Y[0])};
  Expansion<192> sum;
  for (std::size_t k = 0; k < 3; ++k) sum.add(C[k].times<2, 64>(Z[k]));
  return sum.sign();
}
void differences(const Vec3d& a, const Vec3d& b, E2 (&out)[3]) {
  for (std::size_t i = 0; i < 3; ++i) out[i] = E2::difference(a[i], b[i]);
}
// sign of det[a - o, b - o, c - o] exactly, by expansions when safe, else GMP.
int orientation_sign(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& o) {
  E2 A[3], B[3], C[3];
  differences(a, o, A), differences(b, o, B), differences(c, o, C);
  if (expansion_safe(A) && expansion_safe(B) && expansion_safe(C)) return det3_sign(A, B, C);
  const QVec qo = exact(o);
  return sgn(dot(sub(exact(a), qo), cross(sub(exact(b), qo), sub(exact(c), qo))));
}

// Simulation of Simplicity for an edge whose P(a, b) is exactly 0. Vertex i is displaced by
// ε (ξ_{3i}, ξ_{3i+1}, ξ_{3i+2}) with 1 ≫ ξ_0 ≫ ξ_1 ≫ … ≫ ε > 0 (ξ_j = ξ^(B^j) for a large B), so
// the displaced P is P + Σ_k ε ξ_{3ia+k} (B × d)_k + Σ_k ε ξ_{3ib+k} (d × A)_k + ε² (…): its sign
// is that of the first non-zero linear coefficient in the order of the ξ index, or, when a and b
// both lie on the ray's line, of the first non-zero quadratic one, ordered by (max, min) of the
// two ξ indices. The displacement depends on the vertex index only, so P(b, a) gets exactly the
// opposite sign: that is what makes neighbouring faces agree. coefficient(0, k) is the sign of
// (B × d)_k (a's), coefficient(1, k) that of (d × A)_k (b's), asked for in the order above and
// only until one is non-zero (usually the first: the other five exact products are not made).
template <class Coefficient>
int sos_edge_sign(Coefficient&& coefficient, const Vec3d& d, std::uint32_t ia, std::uint32_t ib) {
  ++counters().symbolic_ties;
  const int first = ia < ib ? 0 : 1;
  for (const int vertex : {first, 1 - first})
    for (int k = 0; k < 3; ++k)
      if (const int c = coefficient(vertex, k); c != 0) return c;
  // Both a and b on the ray's line: the coefficients of ε² ξ_j ξ_m are ±d components.
  if (ia < ib) {
    if (d.z != 0) return -sign_of(d.z);
    if (d.y != 0) return sign_of(d.y);
    return -sign_of(d.x);
  }
  if (d.z != 0) return sign_of(d.z);
  if (d.y != 0) return -sign_of(d.y);
  return sign_of(d.x);
}

struct Edge {
  int sign;           // of the displaced P: never 0
  bool exact_zero;    // the undisplaced P is exactly 0
  double value;       // P, rounded (0 when exactly 0)
  double bound;       // |value - P| <= bound
};

// The sign of P(a, b): the filter of intersect_impl.hpp (edge_value, edge_bound: its bound is
// looser than 8u Σ|terms| by at most a factor 2·3, which only makes the exact path run a little
// more often), then what the filter could not decide (rare: out of line, so that the filter
// inlines; a function with target clones is never inlined, and Clang refuses noinline on one).
// Compiled also for x86-64-v3, with the expansion helpers inlined, so that their two-products
// are fused multiply-adds rather than calls into libm's fma (exact either way).
[[gnu::target_clones("arch=x86-64-v3", "default")]]
Edge edge_exact(const Vec3d& o, const Vec3d& d, const Estimate& P, const Vec3d& a, std::uint32_t ia,
                const Vec3d& b, std::uint32_t ib) {
  ++counters().predicate_exact;
  const E2 XA[3] = {E2::difference(a.x, o.x), E2::difference(a.y, o.y), E2::difference(a.z, o.z)};
  const E2 XB[3] = {E2::difference(b.x, o.x), E2::difference(b.y, o.y), E2::difference(b.z, o.z)};
  if (expansion_safe(XA) && expansion_safe(XB)) {
    const E2 D[3] = {E2(d.x), E2(d.y), E2(d.z)};
    // A non-zero P the filter could not certify: its rounded value is within the filter's bound.
    if (const int p_sign = det3_sign(XA, XB, D); p_sign != 0) return {p_sign, false, P.value, P.bound};
    // (X × d)_k = X_i d_j - X_j d_i, (i, j) = (k + 1, k + 2) mod 3; d × A = -(A × d).
    const auto coefficient = [&](int vertex, int k) {
      const E2(&X)[3] = vertex == 0 ? XB : XA;
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const int c = cross_with_direction(X[i], d[j], X[j], d[i]).sign();
      return vertex == 0 ? c : -c;
    };
    return {sos_edge_sign(coefficient, d, ia, ib), true, 0.0, 0.0};
  }
  const QVec qo = exact(o), QA = sub(exact(a), qo), QB = sub(exact(b), qo), D = exact(d);
  if (const int p_sign = sgn(dot(cross(QA, QB), D)); p_sign != 0) return {p_sign, false, P.value, P.bound};
  const QVec qca = cross(QB, D), qcb = cross(D, QA);
  const auto coefficient = [&](int vertex, int k) {
    const QVec& q = vertex == 0 ? qca : qcb;
    return sgn(k == 0 ? q.x : (k == 1 ? q.y : q.z));
  };
  return {sos_edge_sign(coefficient, d, ia, ib), true, 0.0, 0.0};
}
[[gnu::always_inline]] inline Edge edge(const Vec3d& o, const Vec3d& d, double d1, const Vec3d& A,
                                        double A_max, const Vec3d& a, std::uint32_t ia, const Vec3d& B,
                                        double B_max, const Vec3d& b, std::uint32_t ib) {
  const Estimate P{detail::edge_value(d, A, B), detail::edge_bound(A_max, B_max, d1)};
  if (P.value > P.bound) [[likely]] return {1, false, P.value, P.bound};
  if (P.value < -P.bound) [[likely]] return {-1, false, P.value, P.bound};
  return edge_exact(o, d, P, a, ia, b, ib);
}

// num = det[a - o, b - o, c - o] and den = d · ((b - a) × (c - a)), exactly.
struct ExactDistance {
  mpq_class num, den;
};
ExactDistance exact_distance(const Ray& ray, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const QVec qo = exact(ray.origin), qa = exact(a), qb = exact(b), qc = exact(c);
  const QVec A = sub(qa, qo), B = sub(qb, qo), C = sub(qc, qo);
  ExactDistance e;
  e.num = dot(A, cross(B, C));
  e.den = dot(exact(ray.direction), cross(sub(qb, qa), sub(qc, qa)));
  return e;
}

struct Face {
  const Vec3d &a, &b, &c;
};
Face face_of(const TriangleMesh& mesh, std::uint32_t f) {
  const auto& F = mesh.faces[f];
  return {mesh.vertices[F[0]], mesh.vertices[F[1]], mesh.vertices[F[2]]};
}

}  // namespace

namespace detail {

std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face) {
  return intersect_without_point(ray, mesh, face, mesh.faces[face]);
}

// The filtered paths of a hit, compiled also for x86-64-v3 and chosen at load time (the BVH's
// queries call these once a ray or more), with det3 inlined into each: 3,004 -> 2,829
// instructions a ray in first_hits (cachegrind, icosphere 5; 2,965 with det3 inlined but no
// clones). With -ffp-contract=off (core/CMakeLists.txt) both give bit-identical results.
[[gnu::target_clones("arch=x86-64-v3", "default")]]
std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face, const TriangleMesh::Face& F,
                                           const ScreenedEdges* screened, std::uint32_t lane) {
  const Vec3d &a = mesh.vertices[F[0]], &b = mesh.vertices[F[1]], &c = mesh.vertices[F[2]];
  const Vec3d &o = ray.origin, &d = ray.direction;

  const Vec3d A = a - o;
  int s = 0;  // the edges' common sign, which is den's
  if (screened) {
    // The screening's values of these same edge functions, each within screened->bound of the
    // exact value: three beyond it with one sign are three certified signs (nearly every face a
    // screening keeps), the other cases go through the edges' own filters below.
    const double p_ab = screened->ab[lane], p_bc = screened->bc[lane], p_ca = screened->ca[lane];
    const double e = screened->bound;
    s = (p_ab > e && p_bc > e && p_ca > e) ? 1 : ((p_ab < -e && p_bc < -e && p_ca < -e) ? -1 : 0);
  }
  if (s == 0) {
    const Vec3d B = b - o, C = c - o;
    const double A_max = max_norm(A), B_max = max_norm(B), C_max = max_norm(C);
    const double d1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
    const Edge e_ab = edge(o, d, d1, A, A_max, a, F[0], B, B_max, b, F[1]);
    const Edge e_bc = edge(o, d, d1, B, B_max, b, F[1], C, C_max, c, F[2]);
    if (e_bc.sign != e_ab.sign) return std::nullopt;
    const Edge e_ca = edge(o, d, d1, C, C_max, c, F[2], A, A_max, a, F[0]);
    if (e_ca.sign != e_ab.sign) return std::nullopt;
    // All three exactly zero: the ray lies in the face's plane (den = ΣP = 0). No crossing.
    if (e_ab.exact_zero && e_bc.exact_zero && e_ca.exact_zero) return std::nullopt;
    s = e_ab.sign;
  }

  // t = num / den, filtered; where the filter cannot place t against t_min or t_max, exactly.
  // num = det[a - o, b - o, c - o] is evaluated as det[a - o, b - a, c - a] (equal exactly, by
  // linearity): its terms scale with the face's size, not with its distance from o, so a small
  // face seen from afar loses no digits to cancellation (|A||B||C| would be ~10^5 times the
  // value for a 1/100 face at distance 3). Each entry is still one rounded difference, so the
  // same 8u Σ|terms| bound holds.
  const Vec3d ab = b - a, ac = c - a;
  const Estimate num = det3(A, ab, ac);
  const Estimate den = det3(ab, ac, d);
  Hit hit;
  hit.face = face;
  hit.entering = s < 0;
  bool decided = std::fabs(den.value) > den.bound;
  double t = 0, t_error = 0;
  if (decided) {
    t = num.value / den.value;
    t_error = (num.bound + std::fabs(t) * den.bound) / (std::fabs(den.value) - den.bound) +
              2 * u * std::fabs(t) + kTiny;
    const bool above_min = t - t_error > ray.t_min, below_max = t + t_error <= ray.t_max;
    if (t + t_error <= ray.t_min || t - t_error > ray.t_max) return std::nullopt;
    decided = above_min && below_max;
  }
  if (!decided) {
    ++counters().predicate_exact;
    const ExactDistance e = exact_distance(ray, a, b, c);
    // sign(den) == s here (den != 0: not all edges were exactly zero).
    if (sgn(e.num - mpq_class(ray.t_min) * e.den) * s <= 0) return std::nullopt;
    if (std::isfinite(ray.t_max) && sgn(mpq_class(ray.t_max) * e.den - e.num) * s < 0)
      return std::nullopt;
    const mpq_class tq = e.num / e.den;
    t = tq.get_d();  // GMP truncates toward zero: within one ulp, i.e. 2u |t|
    t_error = 2 * u * std::fabs(t) + kTiny;
  }
  hit.t = t;
  hit.t_error = t_error;

  return hit;
}

void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit) {
  complete_point(ray, mesh, hit, mesh.faces[hit.face]);
}

[[gnu::target_clones("arch=x86-64-v3", "default")]]
void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit, const TriangleMesh::Face& F) {
  const Vec3d &a = mesh.vertices[F[0]], &b = mesh.vertices[F[1]], &c = mesh.vertices[F[2]];
  const Vec3d &o = ray.origin, &d = ray.direction;
  // Barycentric coordinates λ_b = P(c, a)/den, λ_c = P(a, b)/den, den = ΣP, and
  // p = a + λ_b (b - a) + λ_c (c - a). Whatever the errors of λ, the exact value of this
  // expression (with the rounded λ) is on the face's plane, so p is off the plane only by the
  // rounding of the expression itself: what spawn() needs. The λ errors move p within the
  // plane; point_error bounds that too.
  const EdgeEstimates P = edge_estimates(a, b, c, o, d);
  const Estimate P_ab{P.value[0], P.bound[0]}, P_bc{P.value[1], P.bound[1]}, P_ca{P.value[2], P.bound[2]};
  const double D = P_ab.value + P_bc.value + P_ca.value;
  const double e_D = P_ab.bound + P_bc.bound + P_ca.bound + 3 * u * std::fabs(D);
  const double lb = P_ca.value / D, lc = P_ab.value / D;
  const Vec3d ab = b - a, ac = c - a;
  hit.point = a + lb * ab + lc * ac;
  // Off the plane: each coordinate carries at most 4u of its terms (the two edge vectors' own
  // rounding, two products, two sums), so the distance is at most √3 times the largest.
  double rounding = 0;
  for (std::size_t i = 0; i < 3; ++i)
    rounding = std::max(rounding, 4 * u * (std::fabs(a[i]) + std::fabs(lb * ab[i]) + std::fabs(lc * ac[i])));
  hit.plane_error = 1.7321 * rounding + kTiny;
  // Within the plane: λ's errors carried by the edge vectors.
  const double denom = std::fabs(D) - e_D;
  if (denom > 0) {
    const double e_lb = (P_ca.bound + std::fabs(lb) * e_D) / denom + u * std::fabs(lb);
    const double e_lc = (P_ab.bound + std::fabs(lc) * e_D) / denom + u * std::fabs(lc);
    double err = 0;
    for (std::size_t i = 0; i < 3; ++i)
      err = std::max(err, e_lb * std::fabs(ab[i]) + e_lc * std::fabs(ac[i]));
    hit.point_error = err + rounding + kTiny;
  } else {
    hit.point_error = std::numeric_limits<double>::infinity();  // grazing beyond what double resolves
  }
}

}  // namespace detail

std::optional<Hit> intersect(const Ray& ray, const TriangleMesh& mesh, std::uint32_t face) {
  std::optional<Hit> hit = detail::intersect_without_point(ray, mesh, face);
  if (hit) detail::complete_point(ray, mesh, *hit);
  return hit;
}

bool nearer(const Ray& ray, const TriangleMesh& mesh, const Hit& h1, const Hit& h2) {
  if (h1.face == h2.face) return false;
  if (h1.t + h1.t_error < h2.t - h2.t_error) return true;
  if (h2.t + h2.t_error < h1.t - h1.t_error) return false;
  const Face f1 = face_of(mesh, h1.face), f2 = face_of(mesh, h2.face);
  // Two faces with the same three corners (a shared face of two solids, triangulated alike) meet
  // the ray at the very same t: a tie, known without arithmetic.
  const auto same_corners = [](const Face& p, const Face& q) {
    const auto has = [&](const Vec3d& v) { return v == q.a || v == q.b || v == q.c; };
    return has(p.a) && has(p.b) && has(p.c);
  };
  if (same_corners(f1, f2)) return h1.face < h2.face;
  ++counters().predicate_exact;
  // Coplanar faces (two solids sharing a face, triangulated differently: water against the
  // wall of its glass) also meet the ray at one t. Three exact orientation tests (expansion
  // arithmetic, rarely GMP) say so far more cheaply than the rational t's below.
  if (orientation_sign(f1.a, f1.b, f1.c, f2.a) == 0 && orientation_sign(f1.a, f1.b, f1.c, f2.b) == 0 &&
      orientation_sign(f1.a, f1.b, f1.c, f2.c) == 0)
    return h1.face < h2.face;
  const ExactDistance e1 = exact_distance(ray, f1.a, f1.b, f1.c);
  const ExactDistance e2 = exact_distance(ray, f2.a, f2.b, f2.c);
  const int c = cmp(mpq_class(e1.num / e1.den), mpq_class(e2.num / e2.den));
  if (c != 0) return c < 0;
  return h1.face < h2.face;
}

Ray spawn(const Hit& hit, const TriangleMesh& mesh, const Vec3d& direction) {
  const Face f = face_of(mesh, hit.face);
  const Vec3d N = cross(f.b - f.a, f.c - f.a);
  // The side to leave to: where direction points (a tangent direction leaves to the side the
  // ray came from, which for a hit is the side against which it was entering: -N if entering).
  const double dn = dot(direction, N);
  const double side = dn > 0 ? 1.0 : (dn < 0 ? -1.0 : (hit.entering ? -1.0 : 1.0));
  const Vec3d n_hat = N * (side / norm(N));
  // The point is within plane_error of the face's plane; moving it by offset along n̂ rounds each
  // coordinate once more (u |p| each, √3 u |p| in all). offset = plane_error + 2√3 u |p| is
  // therefore enough, and the exact test below confirms it (doubling it in the rare case where
  // it is not). plane_error <= 4√3 u |p|, so the offset is at most about 10.4u |p| + tiny:
  // 5 to 11 ulps of the largest coordinate.
  const double p_max = std::max({std::fabs(hit.point.x), std::fabs(hit.point.y),
                                 std::fabs(hit.point.z)});
  double offset = 1.01 * (hit.plane_error + 3.4642 * u * p_max) + kTiny;
  for (int attempt = 0;; ++attempt) {
    const Vec3d origin = hit.point + offset * n_hat;
    // Certainly on the wanted side of the face's plane? det[b - a, c - a, origin - a], which is
    // (origin - a)·N, must have the sign of side: filtered, then exactly.
    const Estimate s = det3(f.b - f.a, f.c - f.a, origin - f.a);
    int sign = s.value > s.bound ? 1 : (s.value < -s.bound ? -1 : 0);
    if (sign == 0) {
      ++counters().predicate_exact;
      // det[b - a, c - a, x - a] = det[a - x, b - x, c - x]: the orientation of x against the face.
      sign = orientation_sign(f.a, f.b, f.c, origin);
    }
    if (sign == static_cast<int>(side) || attempt == 60) {
      return Ray{origin, direction, 0.0, std::numeric_limits<double>::infinity()};
    }
    offset *= 2;
  }
}

}  // namespace snell
