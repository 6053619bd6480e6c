// The certified refraction kernel for double: validation, the two tiers, the batch entry point.
//
// Tier 1 (refraction_kernel.hpp): the cancellation-free closed form in pair (double + correction)
// arithmetic with a rigorous error bound; certifies all but the hardest inputs.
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
#include <new>
#include <ostream>
#include <sstream>
#include <string>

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

// Bitwise &, no branches.
bool kernel_in_range(const Vec3d& d, const Vec3d& n, double n1, double n2) {
  return kernel::in_range(d.x, d.y, d.z, n.x, n.y, n.z, n1, n2);
}

// Inlined into each target clone of fast_path below, so that it is compiled for that clone's
// x86-64 level: as a function of its own it was compiled once, for the baseline, and every pair
// product called glibc's fma through the PLT (perf: a fifth of the scalar path's time in
// __fma_fma3, the rest in a kernel that could not be scheduled around the calls).
template <unsigned W>
[[gnu::always_inline]] inline kernel::Result run_kernel(const Vec3d& d, const Vec3d& n, double n1, double n2) {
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

// Tier 1 for a block of rays: the kernel loop vectorises over the rays (each lane is the scalar
// kernel, bit for bit), reading them in place. Lanes a plain-double filter finds certainly TIR
// are finished without it. Lanes the kernel declines for range (see
// kernel::in_range) are rescaled by powers of two as fast_path() does (exact: T and cos θt
// do not change) and run again, together, through the same loop. Lanes still declined — among
// them every invalid query: the filter and the kernel certify none — are marked in `certified`
// for the caller to validate and finish exactly.
constexpr std::size_t kBlock = 256;

struct Lanes {  // the kernel's answers, lane by lane
  double tx[kBlock], ty[kBlock], tz[kBlock], ct[kBlock], tir[kBlock], ok[kBlock];
};

// The vector loop, inlined into each clone of refract_block: lane k is the query q[index[k]],
// read in place (gathered): staging the inputs as structure-of-arrays first cost more than the
// gathers do (perf: a fifth of the batch in the staging loop).
[[gnu::always_inline]] inline void kernel_lanes(const RefractionQuery* q, const std::size_t* index,
                                               std::size_t m, Lanes& l) {
#pragma omp simd
  for (std::size_t k = 0; k < m; ++k) {
    const RefractionQuery& x = q[index[k]];
    const kernel::Result r =
        kernel::kernel<want_refraction>(x.d.x, x.d.y, x.d.z, x.n.x, x.n.y, x.n.z, x.n1, x.n2);
    l.tx[k] = r.t[0], l.ty[k] = r.t[1], l.tz[k] = r.t[2], l.ct[k] = r.cos_t;
    l.tir[k] = r.tir ? 1.0 : 0.0, l.ok[k] = r.certified ? 1.0 : 0.0;  // doubles: one vector width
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
  // The filter, and η, vectorised straight from the queries. A ray certainly TIR gets the TIR
  // answer (TIR, zero direction and cos θt: what the kernel and the exact fallback would return
  // for it); the others, listed in order without a branch, go through the kernel loop.
  double sure_tir[kBlock], eta[kBlock];
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    const RefractionQuery& q = queries[i];
    sure_tir[i] = kernel::certainly_tir(q.d.x, q.d.y, q.d.z, q.n.x, q.n.y, q.n.z, q.n1, q.n2)
                      ? 1.0 : 0.0;
    eta[i] = q.n1 / q.n2;
  }
  Lanes l;
  std::size_t lane[kBlock], m = 0;  // lane k is ray lane[k]: the rays not certainly TIR, in order
  for (std::size_t i = 0; i < count; ++i) {
    lane[m] = i;
    m += sure_tir[i] == 0 ? 1 : 0;
  }
  kernel_lanes(queries, lane, m, l);
  // Every ray's answer, written once, in order: the next kernel lane's, or for a certainly-TIR
  // ray the TIR answer (written as selects, as a third of random rays are TIR; GCC 12 still
  // branches on `sure` in the AVX-512 clone, but writing every TIR answer first and the kernel
  // lanes over them measured slower). j stays a lane the kernel wrote, so that nothing
  // uninitialised is read even where it is not used.
  if (m == 0) {
    for (std::size_t i = 0; i < count; ++i) {
      out[i] = {Crossing::total_internal_reflection, {0.0, 0.0, 0.0}, 0.0, eta[i]};
      certified[i] = true;
    }
    return;  // every ray certainly TIR: nothing declined
  }
  std::size_t next_lane = 0;
  bool all_certified = true;
  for (std::size_t i = 0; i < count; ++i) {
    const bool sure = sure_tir[i] != 0;
    const std::size_t j = std::min(next_lane, m - 1);
    out[i].crossing = sure || l.tir[j] != 0 ? Crossing::total_internal_reflection : Crossing::refracted;
    out[i].direction = {sure ? 0.0 : l.tx[j], sure ? 0.0 : l.ty[j], sure ? 0.0 : l.tz[j]};
    out[i].cos_t = sure ? 0.0 : l.ct[j];
    out[i].eta = eta[i];
    certified[i] = sure || l.ok[j] != 0;
    all_certified &= certified[i];
    next_lane += sure ? 0 : 1;
  }
  if (all_certified) return;  // the common case: no second pass to look for
  // The second pass, for declined lanes out of range (none, in the common case): lane k is a
  // rescaled copy of ray lane[k].
  m = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const RefractionQuery& q = queries[i];
    lane[m] = i;
    m += !certified[i] && !kernel_in_range(q.d, q.n, q.n1, q.n2) ? 1 : 0;
  }
  if (m == 0) return;
  union Copies {  // not initialised: only the copies made below are read
    RefractionQuery q[kBlock];
    Copies() {}
  } scaled;
  std::size_t same[kBlock];
  std::size_t kept = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const RefractionQuery& q = queries[lane[k]];
    const double sd = kernel::unit_scale(q.d.x, q.d.y, q.d.z);
    const double sn = kernel::unit_scale(q.n.x, q.n.y, q.n.z);
    const double si = kernel::unit_scale(q.n1, q.n2, q.n2);
    if (sd == 0 || sn == 0 || si == 0) continue;  // cannot be brought into range
    new (&scaled.q[kept]) RefractionQuery{q.d * sd, q.n * sn, q.n1 * si, q.n2 * si};
    same[kept] = kept;
    lane[kept++] = lane[k];
  }
  if (kept == 0) return;
  kernel_lanes(scaled.q, same, kept, l);
  store_lanes(l, lane, kept, out, certified);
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
  // No validation pass: the fast path certifies no invalid query (NaN, infinities, zero vectors
  // and non-positive indices are all outside its range), so only declined queries are validated,
  // in order, before they go to the exact fallback.
  ExactnessCounters& counters = exactness_counters();
  bool certified[detail::kBlock];
  for (std::size_t start = 0; start < queries.size(); start += detail::kBlock) {
    const std::size_t count = std::min(detail::kBlock, queries.size() - start);
    detail::refract_block(queries.data() + start, count, out.data() + start, certified);
    std::size_t declined = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (certified[i]) continue;
      // A declined lane: refract_block ran it exactly as the scalar fast path would (rescaled
      // when out of range), so the exact fallback follows directly, as in the scalar form.
      const RefractionQuery& q = queries[start + i];
      try {
        detail::validate(q.d, q.n, q.n1, q.n2, "refract");
      } catch (const InvalidInput& e) {
        throw InvalidInput("query " + std::to_string(start + i) + ": " + e.what());
      }
      ++declined;
      out[start + i] = detail::interact_exact(q.d, q.n, q.n1, q.n2).refraction;
    }
    counters.fast += count - declined;
    counters.exact += declined;
  }
}

}  // namespace snell
