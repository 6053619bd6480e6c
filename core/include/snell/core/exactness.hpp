#pragma once
// snell/core/exactness.hpp — the exactness policy, in one place (docs/EXACTNESS.md has the proofs).
//
// Every discrete decision snell takes (refract or total internal reflection, which side of a
// surface a ray is on) is *certified*: it is the decision the exact real-number formula takes for
// the given double inputs. The pattern is always the same:
//   1. a fast path evaluates the formula in floating point (double, or pairs of doubles where the
//      result must be accurate to the last bit) together with a rigorous bound on its rounding
//      error, written next to each operation (pbrt-style);
//   2. if the bound cannot certify the sign (or, for continuous results, the requested accuracy),
//      the same formula is re-evaluated exactly: GMP rationals for signs, MPFR at a precision
//      chosen from the inputs' exponents for irrational values, rounded to nearest at the end.
// Continuous results (directions, cosines, Fresnel terms) carry a stated accuracy instead: see the
// header of each function.
//
// The counters below say how often each path ran on this thread; tests use them to prove that a
// hard case really exercised the exact fallback, and benchmarks report the fraction.
#include <cstdint>

namespace snell {

struct ExactnessCounters {
  // Refraction results (refract, fresnel, interact, reflect):
  std::uint64_t fast = 0;   ///< certified by the floating-point filter
  std::uint64_t exact = 0;  ///< needed the exact fallback
  // Ray–triangle predicates (intersect, nearer, spawn):
  std::uint64_t predicate_exact = 0;  ///< signs or comparisons the filter could not certify
  std::uint64_t symbolic_ties = 0;    ///< exact zeros broken by Simulation of Simplicity
};

/// This thread's counters (thread-local, so parallel traces do not contend on them).
ExactnessCounters& exactness_counters();

}  // namespace snell
