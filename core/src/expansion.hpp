#pragma once
// Private: exact arithmetic on floating-point expansions (Shewchuk 1997), for the signs of small
// polynomials in doubles without leaving the stack. An expansion is a sum of doubles, stored in
// increasing magnitude and non-overlapping, so its sign is the sign of its last (largest)
// component. Sums and products by a double are exact (error-free transformations, FMA products);
// no overflow or underflow is assumed (callers use this only for inputs whose products stay
// inside double's normal range, and fall back to GMP otherwise).
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>

namespace snell::detail {

template <std::size_t Capacity>
class Expansion {
 public:
  Expansion() = default;
  explicit Expansion(double x) { push(x); }
  // Copies move the components in use only: the rest are never read, and are not even zeroed
  // (the largest expansion the predicates use holds 192 doubles, most of them unused; zeroing
  // and copying whole arrays was a sixth of the exact path's instructions on aimed rays).
  Expansion(const Expansion& o) : n_(o.n_) {
    for (std::size_t i = 0; i < n_; ++i) c_[i] = o.c_[i];
  }
  Expansion& operator=(const Expansion& o) {
    n_ = o.n_;
    for (std::size_t i = 0; i < n_; ++i) c_[i] = o.c_[i];
    return *this;
  }

  /// a - b exactly (two terms at most).
  static Expansion difference(double a, double b) {
    const double x = a - b, bv = a - x, av = x + bv;
    const double y = (a - av) + (bv - b);
    Expansion e;
    e.push(y);
    e.push(x);
    return e;
  }

  std::size_t size() const { return n_; }
  int sign() const {
    return n_ == 0 ? 0 : (c_[n_ - 1] > 0 ? 1 : -1);
  }

  /// this + f, exactly (Shewchuk's GROW-EXPANSION, once per component of f, with zero
  /// elimination), returned as a new expansion of this capacity.
  template <std::size_t C2>
  Expansion<Capacity> plus(const Expansion<C2>& f) const {
    Expansion<Capacity> out = *this;
    out.add(f);
    return out;
  }
  /// this += f, in place: each component is written at an index no greater than the one read.
  template <std::size_t C2>
  void add(const Expansion<C2>& f) {
    for (std::size_t j = 0; j < f.size(); ++j) add(f[j]);
  }
  void add(double b) {
    double q = b;
    std::size_t w = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double s = q + c_[i], bv = s - q, av = s - bv;
      const double h = (q - av) + (c_[i] - bv);
      q = s;
      if (h != 0) c_[w++] = h;
    }
    n_ = w;
    push(q);
  }
  Expansion negated() const {
    Expansion out = *this;
    for (std::size_t i = 0; i < n_; ++i) out.c_[i] = -out.c_[i];
    return out;
  }

  /// this × b, exactly (SCALE-EXPANSION with zero elimination).
  template <std::size_t C2 = Capacity * 2>
  Expansion<C2> times(double b) const {
    Expansion<C2> out;
    if (n_ == 0 || b == 0) return out;
    double q = c_[0] * b;
    out.push(std::fma(c_[0], b, -q));
    for (std::size_t i = 1; i < n_; ++i) {
      const double t_hi = c_[i] * b, t_lo = std::fma(c_[i], b, -t_hi);
      // (q, h) = two_sum(q, t_lo)
      double s = q + t_lo, bv = s - q, av = s - bv;
      out.push((q - av) + (t_lo - bv));
      // (q, h) = fast_two_sum(t_hi, s)
      q = t_hi + s;
      out.push(s - (q - t_hi));
    }
    out.push(q);
    return out;
  }

  /// this × f, exactly: Σ_j this × f_j.
  template <std::size_t C2, std::size_t Out>
  Expansion<Out> times(const Expansion<C2>& f) const {
    Expansion<Out> out;
    for (std::size_t j = 0; j < f.size(); ++j) out.add(times<Out>(f[j]));
    return out;
  }

  double operator[](std::size_t i) const { return c_[i]; }
  void push(double x) {
    if (x == 0) return;  // zero elimination keeps expansions short
    assert(n_ < Capacity && "Expansion capacity too small for this product");
    c_[n_++] = x;
  }

 private:
  std::array<double, Capacity> c_;  // c_[0, n_) in use; the rest uninitialised
  std::size_t n_ = 0;
};

}  // namespace snell::detail
