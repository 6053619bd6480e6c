// The certified refraction kernel for double: validation, the two tiers, the batch entry point.
//
// Tier 1 (refraction_kernel.hpp): the cancellation-free closed form in double-double arithmetic
// with a rigorous error bound; certifies all but the hardest inputs.
// Tier 2 (exact_refraction.cpp): GMP rationals and MPFR, for what tier 1 declines.
//
// Budgets: a direction or cosine component lies in [-1, 1], where rounding to nearest double
// costs at most 2^-54; a pre-rounding error of at most 2^-54 keeps the result within 2^-53 of the
// exact value. A Fresnel term with relative error at most 2^-52 before rounding is within 2 ulps,
// 2.5 after rounding, 3 from the correctly rounded reference: inside the promised 4.
#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>

#include "exact_refraction.hpp"
#include "refraction_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>

namespace snell {

ExactnessCounters& exactness_counters() {
  thread_local ExactnessCounters counters;
  return counters;
}

std::ostream& operator<<(std::ostream& os, Crossing c) {
  switch (c) {
    case Crossing::refracted: return os << "refracted";
    case Crossing::total_internal_reflection: return os << "total_internal_reflection";
    case Crossing::tangent: return os << "tangent";
  }
  return os << "Crossing(" << static_cast<int>(c) << ')';
}

namespace detail {
namespace {

const char* function_name(unsigned want) {
  switch (want) {
    case want_refraction: return "refract";
    case want_reflection: return "reflect";
    case want_fresnel: return "fresnel";
    default: return "interact";
  }
}

void validate_index(double value, const char* fn, const char* arg) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream msg;
    msg << fn << ": " << arg << " = " << value << " is not a positive finite refractive index";
    throw InvalidInput(msg.str());
  }
}

Interaction<double> to_interaction(const kernel::Result& r, double n1, double n2) {
  Interaction<double> out;
  out.refraction.crossing = r.tir ? Crossing::total_internal_reflection : Crossing::refracted;
  out.refraction.direction = {r.t[0], r.t[1], r.t[2]};
  out.refraction.cos_t = r.cos_t;
  out.refraction.eta = n1 / n2;
  out.reflected = {r.reflected[0], r.reflected[1], r.reflected[2]};
  out.fresnel = {r.Rs, r.Rp, r.R, r.transmittance};
  out.cos_i = r.cos_i;
  return out;
}

// Bitwise &, no branches: the batch staging loop tests every lane.
bool kernel_in_range(const Vec3d& d, const Vec3d& n, double n1, double n2) {
  return kernel::in_range(d.x, d.y, d.z) & kernel::in_range(n.x, n.y, n.z) &
         kernel::in_range(n1, n2, n2);
}

template <unsigned W>
kernel::Result run_kernel(const Vec3d& d, const Vec3d& n, double n1, double n2) {
  return kernel::kernel<W>(d.x, d.y, d.z, n.x, n.y, n.z, n1, n2);
}

// Tier 1 for one ray. Compiled for three x86-64 levels and chosen at load time; with
// -ffp-contract=off (core/CMakeLists.txt) all three give bit-identical results. Inputs outside
// the kernel's range are scaled by powers of two first: exact, and the answer is unchanged.
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
bool fast_path(Vec3d d, Vec3d n, double n1, double n2, unsigned want, kernel::Result& r) {
  if (!kernel_in_range(d, n, n1, n2)) {
    const double sd = kernel::unit_scale(d.x, d.y, d.z), sn = kernel::unit_scale(n.x, n.y, n.z);
    const double si = kernel::unit_scale(n1, n2, n2);
    if (sd == 0 || sn == 0 || si == 0) return false;
    d = d * sd, n = n * sn, n1 *= si, n2 *= si;
  }
  switch (want) {
    case 0: r = run_kernel<0>(d, n, n1, n2); break;
    case want_refraction: r = run_kernel<want_refraction>(d, n, n1, n2); break;
    case want_reflection: r = run_kernel<want_reflection>(d, n, n1, n2); break;
    case want_fresnel: r = run_kernel<want_fresnel>(d, n, n1, n2); break;
    default: r = run_kernel<want_all>(d, n, n1, n2); break;
  }
  return r.certified;
}

}  // namespace

inline bool finite_nonzero(const Vec3d& v) {
  return std::isfinite(v.x) & std::isfinite(v.y) & std::isfinite(v.z) &
         ((v.x != 0) | (v.y != 0) | (v.z != 0));
}

// Branch-free (bitwise &), so that the batch pre-pass over many queries vectorises.
inline bool valid_inputs(const Vec3d& d, const Vec3d& n, double n1, double n2) {
  return finite_nonzero(d) & finite_nonzero(n) & std::isfinite(n1) & (n1 > 0) & std::isfinite(n2) &
         (n2 > 0);
}

namespace {
// Whether every query is valid (valid_inputs for each), on the bits of its eight doubles: an
// exponent of all ones is an infinity or a NaN, a vector whose magnitude bits are all zero is
// ±0, an index with the sign bit set or all magnitude bits zero is not positive. Integer
// operations on the words as they lie in memory (GCC's may_alias), so that the loop vectorises.
using Word = std::uint64_t __attribute__((may_alias));
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
bool all_valid(const RefractionQuery* queries, std::size_t count) {
  static_assert(sizeof(RefractionQuery) == 8 * sizeof(double) &&
                std::is_standard_layout_v<RefractionQuery>);
  constexpr std::uint64_t kExp = 0x7ff0000000000000, kAbs = 0x7fffffffffffffff;
  const Word* w = reinterpret_cast<const Word*>(queries);
  std::uint64_t bad = 0;
  for (std::size_t i = 0; i < count; ++i, w += 8) {
    std::uint64_t b = 0;
    for (int k = 0; k < 8; ++k) b |= ((w[k] & kExp) == kExp) ? 1 : 0;
    b |= (((w[0] | w[1] | w[2]) & kAbs) == 0) ? 1 : 0;  // d = 0
    b |= (((w[3] | w[4] | w[5]) & kAbs) == 0) ? 1 : 0;  // n = 0
    b |= (w[6] | w[7]) >> 63;                             // a negative index
    b |= (((w[6] & kAbs) == 0) | ((w[7] & kAbs) == 0)) ? 1 : 0;  // a zero index
    bad |= b;
  }
  return bad == 0;
}

// The common case is one cheap test; the messages are built only when it fails.
void validate(const Vec3d& d, const Vec3d& n, double n1, double n2, const char* fn) {
  if (valid_inputs(d, n, n1, n2)) [[likely]] return;
  validate_direction(d, fn, "d");
  validate_direction(n, fn, "n");
  validate_index(n1, fn, "n1");
  validate_index(n2, fn, "n2");
}

// Runs the tiers in order and counts which one certified the result.
Interaction<double> certified(const Vec3d& d, const Vec3d& n, double n1, double n2, unsigned want) {
  ExactnessCounters& counters = exactness_counters();
  kernel::Result r;
  if (fast_path(d, n, n1, n2, want, r)) {
    ++counters.fast;
    return to_interaction(r, n1, n2);
  }
  ++counters.exact;
  return interact_exact(d, n, n1, n2);
}

// Tier 1 for a block of rays: the queries are staged as structure-of-arrays so that the kernel
// loop vectorises (each lane is the scalar kernel, bit for bit). Lanes a plain-double filter
// finds certainly TIR are finished without it. Lanes the kernel declines for range (a vector
// outside [2^-60, 2^60]) are rescaled by powers of two as fast_path() does (exact: T and cos θt
// do not change) and run again, together, through the same loop. Lanes still declined are
// marked in `certified` for the caller to finish exactly.
constexpr std::size_t kBlock = 64;

struct Lanes {
  double dx[kBlock], dy[kBlock], dz[kBlock], nx[kBlock], ny[kBlock], nz[kBlock], n1[kBlock],
      n2[kBlock];
  double tx[kBlock], ty[kBlock], tz[kBlock], ct[kBlock], tir[kBlock], ok[kBlock];
};

// The vector loop, inlined into each clone of refract_block.
[[gnu::always_inline]] inline void kernel_lanes(Lanes& l, std::size_t count) {
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    const kernel::Result r = kernel::kernel<want_refraction>(l.dx[i], l.dy[i], l.dz[i], l.nx[i],
                                                             l.ny[i], l.nz[i], l.n1[i], l.n2[i]);
    l.tx[i] = r.t[0], l.ty[i] = r.t[1], l.tz[i] = r.t[2], l.ct[i] = r.cos_t;
    l.tir[i] = r.tir ? 1.0 : 0.0, l.ok[i] = r.certified ? 1.0 : 0.0;  // doubles: one vector width
  }
}

// The kernel's lanes 0 … m − 1 back into the rays they came from (lane[k] is lane k's ray).
[[gnu::always_inline]] inline void store_lanes(const Lanes& l, const std::size_t* lane, std::size_t m,
                                              Refraction<double>* out, bool* certified) {
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = lane[k];
    out[i].crossing = l.tir[k] != 0 ? Crossing::total_internal_reflection : Crossing::refracted;
    out[i].direction = {l.tx[k], l.ty[k], l.tz[k]};
    out[i].cos_t = l.ct[k];
    certified[i] = l.ok[k] != 0;
  }
}

[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
void refract_block(const RefractionQuery* queries, std::size_t count, Refraction<double>* out,
                   bool* certified) {
  Lanes l;
  for (std::size_t i = 0; i < count; ++i) {
    const RefractionQuery& q = queries[i];
    l.dx[i] = q.d.x, l.dy[i] = q.d.y, l.dz[i] = q.d.z, l.nx[i] = q.n.x, l.ny[i] = q.n.y,
    l.nz[i] = q.n.z, l.n1[i] = q.n1, l.n2[i] = q.n2;
  }
  // Lanes that are certainly TIR (the plain-double filter) are finished here: the kernel would
  // return the same (TIR, zero direction and cos θt), and so would the exact fallback. The rest
  // move to the front, in order, for the kernel loop.
  double sure_tir[kBlock];
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i)
    sure_tir[i] = kernel::certainly_tir(l.dx[i], l.dy[i], l.dz[i], l.nx[i], l.ny[i], l.nz[i],
                                        l.n1[i], l.n2[i]) ? 1.0 : 0.0;
  std::size_t lane[kBlock], m = 0;
  for (std::size_t i = 0; i < count; ++i) {
    out[i].eta = queries[i].n1 / queries[i].n2;
    if (sure_tir[i] != 0) {
      out[i].crossing = Crossing::total_internal_reflection;
      out[i].direction = {0.0, 0.0, 0.0};
      out[i].cos_t = 0.0;
      certified[i] = true;
      continue;
    }
    l.dx[m] = l.dx[i], l.dy[m] = l.dy[i], l.dz[m] = l.dz[i], l.nx[m] = l.nx[i];
    l.ny[m] = l.ny[i], l.nz[m] = l.nz[i], l.n1[m] = l.n1[i], l.n2[m] = l.n2[i];
    lane[m++] = i;
  }
  kernel_lanes(l, m);
  store_lanes(l, lane, m, out, certified);
  // The second pass, for declined lanes out of range (none, in the common case).
  m = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (certified[i]) continue;
    const RefractionQuery& q = queries[i];
    if (kernel_in_range(q.d, q.n, q.n1, q.n2)) continue;
    const double sd = kernel::unit_scale(q.d.x, q.d.y, q.d.z);
    const double sn = kernel::unit_scale(q.n.x, q.n.y, q.n.z);
    const double si = kernel::unit_scale(q.n1, q.n2, q.n2);
    if (sd == 0 || sn == 0 || si == 0) continue;  // cannot be brought into range
    l.dx[m] = q.d.x * sd, l.dy[m] = q.d.y * sd, l.dz[m] = q.d.z * sd;
    l.nx[m] = q.n.x * sn, l.ny[m] = q.n.y * sn, l.nz[m] = q.n.z * sn;
    l.n1[m] = q.n1 * si, l.n2[m] = q.n2 * si;
    lane[m++] = i;
  }
  if (m == 0) return;
  kernel_lanes(l, m);
  store_lanes(l, lane, m, out, certified);
}

}  // namespace

void validate_direction(const Vec3d& v3, const char* fn, const char* arg) {
  const bool finite = std::isfinite(v3.x) && std::isfinite(v3.y) && std::isfinite(v3.z);
  if (finite && !(v3.x == 0 && v3.y == 0 && v3.z == 0)) return;
  std::ostringstream msg;
  msg << fn << ": " << arg << " = " << v3 << (finite ? " is the zero vector" : " is not finite");
  throw InvalidInput(msg.str());
}

Crossing classify_crossing(const Vec3d& d, const Vec3d& n, double n1, double n2, const char* fn) {
  validate(d, n, n1, n2, fn);
  kernel::Result r;
  ExactnessCounters& counters = exactness_counters();
  if (fast_path(d, n, n1, n2, 0, r)) {
    ++counters.fast;
    return r.tir ? Crossing::total_internal_reflection : Crossing::refracted;
  }
  ++counters.exact;
  return classify_exact(d, n, n1, n2);
}

Interaction<double> interact_certified(const Vec3d& d, const Vec3d& n, double n1, double n2,
                                       unsigned want) {
  validate(d, n, n1, n2, function_name(want));
  return certified(d, n, n1, n2, want);
}

}  // namespace detail

void refract(std::span<const RefractionQuery> queries, std::span<Refraction<double>> out) {
  if (out.size() != queries.size()) {
    throw InvalidInput("refract: " + std::to_string(queries.size()) + " queries but room for " +
                       std::to_string(out.size()) + " results");
  }
  // One vectorised pass says whether every query is valid; only if one is not are the queries
  // checked one by one, to name the first bad one.
  const bool all_valid = detail::all_valid(queries.data(), queries.size());
  for (std::size_t i = 0; !all_valid && i < queries.size(); ++i) {
    const RefractionQuery& q = queries[i];
    try {
      detail::validate(q.d, q.n, q.n1, q.n2, "refract");
    } catch (const InvalidInput& e) {
      throw InvalidInput("query " + std::to_string(i) + ": " + e.what());
    }
  }
  ExactnessCounters& counters = exactness_counters();
  bool certified[detail::kBlock];
  for (std::size_t start = 0; start < queries.size(); start += detail::kBlock) {
    const std::size_t count = std::min(detail::kBlock, queries.size() - start);
    detail::refract_block(queries.data() + start, count, out.data() + start, certified);
    for (std::size_t i = 0; i < count; ++i) {
      if (certified[i]) {
        ++counters.fast;
        continue;
      }
      // A declined lane: refract_block ran it exactly as the scalar fast path would (rescaled
      // when out of range), so the exact fallback follows directly, as in the scalar form.
      const RefractionQuery& q = queries[start + i];
      ++counters.exact;
      out[start + i] = detail::interact_exact(q.d, q.n, q.n1, q.n2).refraction;
    }
  }
}

}  // namespace snell
