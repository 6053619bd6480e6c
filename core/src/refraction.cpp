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
// The bitwise & and | on bools here and in refraction_kernel.hpp are deliberate (no branches, so
// that the batch loops vectorise): Clang's warning that they might have meant && and || is off.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wbitwise-instead-of-logical"
#endif

#include <snell/core/exactness.hpp>
#include <snell/core/refraction.hpp>

#include "exact_refraction.hpp"
#include "refraction_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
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
// kernel, bit for bit), on inputs staged as structure-of-arrays. Lanes a plain-double filter
// finds certainly TIR are finished without it. Lanes the kernel declines for range (see
// kernel::in_range) are rescaled by powers of two as fast_path() does (exact: T and cos θt
// do not change) and run again, together, through the same loop. Lanes still declined — among
// them every invalid query: the filter and the kernel certify none — are marked in `certified`
// for the caller to validate and finish exactly; refract_block returns true when there are none.
constexpr std::size_t kBlock = 256;
static_assert(kBlock % 8 == 0, "the kernel loop pads its lanes to whole vectors of 8");

// The kernel's answers, lane by lane, and one more lane for the output loop. The flags are 64-bit
// integers: one vector width with the doubles, and read back without a floating-point compare.
struct Lanes {
  double tx[kBlock + 1], ty[kBlock + 1], tz[kBlock + 1], ct[kBlock + 1];
  std::int64_t crossing[kBlock + 1];  ///< a Crossing: refracted or total_internal_reflection
  std::int64_t ok[kBlock + 1];        ///< 1 when certified
};
constexpr std::int64_t kRefracted = static_cast<std::int64_t>(Crossing::refracted);
constexpr std::int64_t kTir = static_cast<std::int64_t>(Crossing::total_internal_reflection);

// The kernel's inputs, lane by lane, as structure-of-arrays: column[f][k] is field f (d.x, d.y,
// d.z, n.x, n.y, n.z, n1, n2, in RefractionQuery's order) of lane k.
struct QueryLanes {
  double column[8][kBlock];
};
static_assert(sizeof(RefractionQuery) == 8 * sizeof(double) && offsetof(RefractionQuery, n2) == 7 * sizeof(double),
              "stage_lanes reads a query as eight consecutive doubles");

// Two and four doubles in one vector (GCC/Clang vector extensions: each target clone lowers the
// shuffles below for its own instruction set).
using V2 = double __attribute__((vector_size(16)));
using V4 = double __attribute__((vector_size(32)));

// Lane k gets query q[index[k]]. Four lanes at a time: for each pair of fields, the four
// queries' 16-byte halves that hold them are loaded two to a vector (rays 0 and 2, rays 1 and 3;
// the upper half straight from memory, one vinsertf128), and two unpack shuffles make the two
// columns: per four lanes, 16 half-vector loads, 8 shuffles and 8 stores. The kernel loop
// reading its inputs from the queries in place took 64 loads and 56 shuffles per eight lanes on
// AVX-512 (GCC emits no gathers there), on the port its arithmetic needs too. A first form,
// whole 64-byte queries transposed 8 × 8 by 24 shuffles, suited AVX-512 but GCC lowered it for
// AVX2 into scalar moves through the stack (a third of the batch's time on a Zen 3 EPYC).
[[gnu::always_inline]] inline void stage_lanes(const RefractionQuery* q, const std::size_t* index, std::size_t m,
                                              QueryLanes& s) {
  std::size_t k = 0;
  for (; k + 4 <= m; k += 4) {
    const auto* r0 = reinterpret_cast<const char*>(&q[index[k]]);
    const auto* r1 = reinterpret_cast<const char*>(&q[index[k + 1]]);
    const auto* r2 = reinterpret_cast<const char*>(&q[index[k + 2]]);
    const auto* r3 = reinterpret_cast<const char*>(&q[index[k + 3]]);
    for (int f = 0; f < 8; f += 2) {  // fields f and f + 1
      V2 h0, h1, h2, h3;
      std::memcpy(&h0, r0 + f * sizeof(double), sizeof(V2));
      std::memcpy(&h1, r1 + f * sizeof(double), sizeof(V2));
      std::memcpy(&h2, r2 + f * sizeof(double), sizeof(V2));
      std::memcpy(&h3, r3 + f * sizeof(double), sizeof(V2));
      const V4 a02 = __builtin_shufflevector(h0, h2, 0, 1, 2, 3);  // rays 0 and 2
      const V4 a13 = __builtin_shufflevector(h1, h3, 0, 1, 2, 3);  // rays 1 and 3
      const V4 first = __builtin_shufflevector(a02, a13, 0, 4, 2, 6);   // field f of rays 0-3
      const V4 second = __builtin_shufflevector(a02, a13, 1, 5, 3, 7);  // field f + 1
      std::memcpy(&s.column[f][k], &first, sizeof(V4));
      std::memcpy(&s.column[f + 1][k], &second, sizeof(V4));
    }
  }
  for (; k < m; ++k) {
    const RefractionQuery& x = q[index[k]];
    const double fields[8] = {x.d.x, x.d.y, x.d.z, x.n.x, x.n.y, x.n.z, x.n1, x.n2};
    for (int f = 0; f < 8; ++f) s.column[f][k] = fields[f];
  }
}

// The vector loop, inlined into each clone of refract_block: lane k is the query q[index[k]],
// staged first (stage_lanes, into s).
[[gnu::always_inline]] inline void kernel_lanes(const RefractionQuery* q, const std::size_t* index,
                                               std::size_t m, QueryLanes& s, Lanes& l) {
  stage_lanes(q, index, m, s);
  // Padded to a multiple of 8 lanes with copies of the last lane (their answers are not read),
  // so that each half below is whole 4-lane vectors: the vector loop then has no remainder,
  // which GCC runs as scalar code. (With AVX-512 a half may end 4 lanes short of a whole
  // 8-lane vector: GCC runs those as one 4-lane vector.)
  const std::size_t whole = (m + 7) / 8 * 8;
  for (std::size_t k = m; k < whole; ++k)
    for (int f = 0; f < 8; ++f) s.column[f][k] = s.column[f][m - 1];
  const auto& c = s.column;
  const std::size_t half = whole / 2;
  // Two vectors of lanes per iteration, one from each half: an iteration's dependency chain
  // (dot products, K, √K, the division, the Newton steps; ~200 cycles by llvm-mca) is longer
  // than the reorder window lets consecutive iterations overlap, so a second, independent chain
  // in the same iteration fills the pipes. Zen 3 (AVX2): 76.6 -> 72.9 us per 4,096 random rays;
  // four chains were slower (84.6 us: spills), and so was a lambda for the lane (GCC then did
  // not vectorise). On AVX-512 two chains measured 70.5 against 69.6 (Ice Lake, an earlier
  // form of the loop).
#pragma omp simd
  for (std::size_t k = 0; k < half; ++k) {
    const kernel::Result r = kernel::kernel<want_refraction>(c[0][k], c[1][k], c[2][k], c[3][k], c[4][k],
                                                             c[5][k], c[6][k], c[7][k]);
    const std::size_t h = k + half;
    const kernel::Result r2 = kernel::kernel<want_refraction>(c[0][h], c[1][h], c[2][h], c[3][h], c[4][h],
                                                              c[5][h], c[6][h], c[7][h]);
    l.tx[k] = r.t[0], l.ty[k] = r.t[1], l.tz[k] = r.t[2], l.ct[k] = r.cos_t;
    l.crossing[k] = r.tir ? kTir : kRefracted, l.ok[k] = r.certified ? 1 : 0;
    l.tx[h] = r2.t[0], l.ty[h] = r2.t[1], l.tz[h] = r2.t[2], l.ct[h] = r2.cos_t;
    l.crossing[h] = r2.tir ? kTir : kRefracted, l.ok[h] = r2.certified ? 1 : 0;
  }
}

// The kernel's lanes 0 … m − 1 back into the rays they came from (lane[k] is lane k's ray).
[[gnu::always_inline]] inline void store_lanes(const Lanes& l, const std::size_t* lane, std::size_t m,
                                              Refraction<double>* out, bool* certified) {
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = lane[k];
    out[i].crossing = static_cast<Crossing>(l.crossing[k]);
    out[i].direction = {l.tx[k], l.ty[k], l.tz[k]};
    out[i].cos_t = l.ct[k];
    certified[i] = l.ok[k] != 0;
  }
}

// 0, 1, … kBlock − 1: stage_lanes' index for queries taken in order (the whole block for the
// filter, the rescaled copies of the second pass).
constexpr struct Identity {
  std::size_t index[kBlock];
  constexpr Identity() : index() {
    for (std::size_t k = 0; k < kBlock; ++k) index[k] = k;
  }
} kIdentity;

[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
bool refract_block(const RefractionQuery* queries, std::size_t count, Refraction<double>* out,
                   bool* certified) {
  // The filter, and η, vectorised over the block staged as structure-of-arrays (from the queries
  // in place, GCC transposed them with twice the shuffles for AVX2: 24 % of the batch's time on
  // a Zen 3 EPYC went to this loop). A ray certainly TIR gets the TIR answer below; the others,
  // listed in order without a branch, are staged again (into the same buffer, now free) for the
  // kernel loop.
  QueryLanes s;
  stage_lanes(queries, kIdentity.index, count, s);
  std::int64_t sure_tir[kBlock];  // 1 when certainly TIR
  double eta[kBlock];
  const auto& c = s.column;
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    sure_tir[i] = kernel::certainly_tir(c[0][i], c[1][i], c[2][i], c[3][i], c[4][i], c[5][i], c[6][i], c[7][i]) ? 1 : 0;
    eta[i] = c[6][i] / c[7][i];
  }
  Lanes l;
  std::size_t lane[kBlock], m = 0;  // lane k is ray lane[k]: the rays not certainly TIR, in order
  for (std::size_t i = 0; i < count; ++i) {
    lane[m] = i;
    m += static_cast<std::size_t>(1 - sure_tir[i]);
  }
  kernel_lanes(queries, lane, m, s, l);
  // Every ray's answer, written once, in order: the next kernel lane's, or for a certainly-TIR
  // ray the TIR answer, which lane m holds (what the kernel and the exact fallback would return
  // for it: TIR, zero direction and cos θt), so that choosing the lane is the only select and no
  // ray needs a case of its own (nor a block with no kernel lane at all).
  l.tx[m] = l.ty[m] = l.tz[m] = l.ct[m] = 0.0, l.crossing[m] = kTir, l.ok[m] = 1;
  std::size_t next_lane = 0;
  for (std::size_t i = 0; i < count; ++i) {
    // j = sure ? m : next_lane, as arithmetic: GCC 12 compiles the select into a branch on
    // `sure`, which is random (a third of random rays are certainly TIR).
    const auto sure = static_cast<std::size_t>(sure_tir[i]);
    const std::size_t j = next_lane + sure * (m - next_lane);
    out[i].crossing = static_cast<Crossing>(l.crossing[j]);
    out[i].direction = {l.tx[j], l.ty[j], l.tz[j]};
    out[i].cos_t = l.ct[j];
    out[i].eta = eta[i];
    next_lane += 1 - sure;
  }
  std::int64_t all_ok = 1;
#pragma omp simd reduction(& : all_ok)
  for (std::size_t k = 0; k < m; ++k) all_ok &= l.ok[k];
  if (all_ok != 0) return true;  // the common case: nothing declined, no second pass
  // Some lane was declined (rare): mark which rays, then look for a second pass.
  next_lane = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const bool sure = sure_tir[i] != 0;
    certified[i] = sure || l.ok[next_lane] != 0;
    next_lane += sure ? 0 : 1;
  }
  // The second pass, for declined lanes out of range (none, in the common case): lane k is a
  // rescaled copy of ray lane[k].
  m = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const RefractionQuery& q = queries[i];
    lane[m] = i;
    m += !certified[i] && !kernel_in_range(q.d, q.n, q.n1, q.n2) ? 1 : 0;
  }
  if (m == 0) return false;
  union Copies {  // not initialised: only the copies made below are read
    RefractionQuery q[kBlock];
    Copies() {}
  } scaled;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const RefractionQuery& q = queries[lane[k]];
    const double sd = kernel::unit_scale(q.d.x, q.d.y, q.d.z);
    const double sn = kernel::unit_scale(q.n.x, q.n.y, q.n.z);
    const double si = kernel::unit_scale(q.n1, q.n2, q.n2);
    if (sd == 0 || sn == 0 || si == 0) continue;  // cannot be brought into range
    new (&scaled.q[kept]) RefractionQuery{q.d * sd, q.n * sn, q.n1 * si, q.n2 * si};
    lane[kept++] = lane[k];
  }
  if (kept == 0) return false;
  kernel_lanes(scaled.q, kIdentity.index, kept, s, l);
  store_lanes(l, lane, kept, out, certified);
  return false;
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
    std::size_t declined = 0;
    if (detail::refract_block(queries.data() + start, count, out.data() + start, certified)) {
      counters.fast += count;  // the common case: every lane certified, nothing to look for
      continue;
    }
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
