#pragma once
// snell/design/paraxial_residual.hpp — paraxial operands of the lens-design merit, templated on
// the scalar so that ceres::Jet flows through them: the power (1/EFL) and Seidel's primary
// spherical aberration coefficient S_I, and ParaxialOperandResidual, one weighted operand as a
// functor for ceres::DynamicAutoDiffCostFunction (no dependency on Ceres, like
// TransverseRayResidual); and the thickness hinges (centre or edge gap at least / at most a
// limit, ThicknessHingeResidual), which are geometric rather than paraxial but share the operand
// list.
//
// Both come from the y–nu trace of sequential.cpp's paraxial(), in S: at each surface
// n′u′ = n u − y c (n′ − n), then y += t u′ to the next vertex, with the indices signed as there
// (n′ = −n at a mirror, negative while the light travels towards −z; Welford's formulas below hold
// for mirrors with those signs, his §8.4: a spherical mirror in air has S_I = −2 c³ h⁴, a
// paraboloid 0).
//   φ = −n′u′ for the ray y = 1, u = 0, EFL = 1/φ (as ParaxialFigures::efl); BFL = −y′/u′ of the
//   same ray at the last surface, the last vertex to the paraxial focus (as ParaxialFigures::bfl,
//   signed along z: negative after an odd number of mirrors when the focus lies before the vertex).
//   S_I = Σ_surfaces [ −A² y Δ(u/n) + 8 a (n′ − n) y⁴ ]   (Welford, Aberrations of Optical Systems,
//   §7.3 and §8.4) for the marginal ray y = h (the entrance pupil's semi-diameter; stop at surface
//   1, object at infinity, u = 0), A = n (y c + u) = n′ (y c + u′) the refraction invariant,
//   Δ(u/n) = u′/n′ − u/n; a = k c³/8 + A4 is the surface's quartic sag coefficient beyond the
//   sphere's (z = c r²/2 + (1 + k) c³ r⁴/8 + A4 r⁴ + …), the aspheric correction to S_I. Units mm;
//   S_I > 0 is under-corrected (a positive singlet), and the transverse third-order spherical
//   aberration of the marginal ray on the paraxial image plane is S_I / (2 n′ u′) with u′ = dy/dz
//   as in the trace above (Welford's −S_I / (2 n′ u′) takes u′ = −dy/dz; tested for a mirror in
//   tests/design/lens_design_test.cpp, SeidelSphericalOfAMirror).
#include <snell/core/real_ray.hpp>
#include <snell/core/scalar.hpp>
#include <snell/design/transverse_ray_residual.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace snell {

/// The y–nu trace of the ray y = 1, u = 0 from n_object through the surfaces (the same operations
/// as ParaxialFigures'): its height on the last surface, its slope and the (signed) index after it.
template <class S>
struct ParaxialRayAtLastSurface {
  S y, u;
  double n;
};
template <class S>
ParaxialRayAtLastSurface<S> trace_axial_paraxial_ray(const std::vector<ConicSurface<S>>& surfaces, double n_object) {
  S y(1), u(0);
  double n = n_object;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ConicSurface<S>& s = surfaces[i];
    const double n2 = signed_index_after(s, n);
    const S nu = S(n) * u - y * s.curvature * S(n2 - n);
    u = nu / S(n2);
    n = n2;
    if (i + 1 < surfaces.size()) y = y + s.thickness * u;
  }
  return {y, u, n};
}

/// The power φ = −n′u′ (1/mm) of the surfaces for the ray y = 1, u = 0, n_object before surface 1
/// (EFL = 1/φ, as ParaxialFigures::efl; φ = 0 is afocal).
template <class S>
S paraxial_power(const std::vector<ConicSurface<S>>& surfaces, double n_object) {
  const ParaxialRayAtLastSurface<S> r = trace_axial_paraxial_ray(surfaces, n_object);
  return -(S(r.n) * r.u);
}

/// The back focal length −y′/u′ (mm): the last vertex to the paraxial focus, for the ray y = 1,
/// u = 0 (ParaxialFigures::bfl); infinite (±inf or NaN) when afocal, u′ = 0.
template <class S>
S paraxial_bfl(const std::vector<ConicSurface<S>>& surfaces, double n_object) {
  const ParaxialRayAtLastSurface<S> r = trace_axial_paraxial_ray(surfaces, n_object);
  return -r.y / r.u;
}

/// Seidel's S_I (mm) for the marginal ray of height h at surface 1 from an object at infinity.
template <class S>
S seidel_spherical(const std::vector<ConicSurface<S>>& surfaces, double n_object, double h) {
  S y(h), u(0), sum(0);
  double n = n_object;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ConicSurface<S>& s = surfaces[i];
    const double n2 = signed_index_after(s, n);
    const S A = S(n) * (y * s.curvature + u);
    const S u2 = (S(n) * u - y * s.curvature * S(n2 - n)) / S(n2);
    const S delta = u2 / S(n2) - u / S(n);
    const S c3 = s.curvature * s.curvature * s.curvature;
    S a = s.conic * c3 / S(8);
    if (!s.aspheric.empty()) a = a + s.aspheric[0];
    const S y2 = y * y;
    sum = sum - A * A * y * delta + S(8) * a * S(n2 - n) * y2 * y2;
    u = u2;
    n = n2;
    if (i + 1 < surfaces.size()) y = y + s.thickness * u;
  }
  return sum;
}

/// What an operand of the lens-design merit measures: the paraxial EFL, BFL or S_I
/// (ParaxialOperandResidual), a thickness hinge (ThicknessHingeResidual), or the RMS wavefront
/// error over the merit's fields and wavelengths (WavefrontResidual, wavefront_residual.hpp).
enum class LensQuantity {
  efl,
  seidel_spherical,
  centre_thickness_min,  ///< hinge: the gap after a surface, on axis, at least target
  centre_thickness_max,  ///< at most target
  edge_thickness_min,    ///< hinge: the gap at height h, t + sag_next(h) − sag(h), at least target
  edge_thickness_max,    ///< at most target
  bfl,                   ///< the back focal length (paraxial_bfl), target in mm
  wavefront_rms,         ///< per-ray OPD residuals (piston removed) of every merit beam; target 0
};

/// True for the four thickness hinges (ThicknessHingeResidual).
inline bool is_thickness_hinge(LensQuantity q) {
  return q == LensQuantity::centre_thickness_min || q == LensQuantity::centre_thickness_max ||
         q == LensQuantity::edge_thickness_min || q == LensQuantity::edge_thickness_max;
}

/// The gap after surface i (0-based, i + 1 must exist) at height h: t_i + sag_{i+1}(h) − sag_i(h)
/// (h = 0: the centre thickness), as a physical length: negated in a space the light crosses
/// towards −z (after a mirror), where t_i < 0. false where a sag is undefined at h.
template <class S>
bool gap_at_height(const std::vector<ConicSurface<S>>& s, std::size_t i, double h, S& out) {
  // The axial gap is signed along z; its physical length is −gap while the light travels towards −z
  // (after an odd number of mirrors up to surface i).
  double sign = 1;
  for (std::size_t j = 0; j <= i; ++j)
    if (s[j].mirror) sign = -sign;
  if (h == 0) {
    out = S(sign) * s[i].thickness;
    return true;
  }
  const S rho(h * h);
  const auto a = aspheric_sag<S>(s[i].curvature, s[i].conic, std::span<const S>(s[i].aspheric), rho);
  const auto b = aspheric_sag<S>(s[i + 1].curvature, s[i + 1].conic,
                                 std::span<const S>(s[i + 1].aspheric), rho);
  if (!a || !b) return false;
  out = S(sign) * (s[i].thickness + (b->conic + b->aspheric) - (a->conic + a->aspheric));
  return true;
}

/// One hinge residual: weight · max(0, target − gap) for a minimum, weight · max(0, gap − target)
/// for a maximum (zero, with zero derivative, while the limit holds), the gap after surface
/// `surface` (0-based) on axis or at height h.
class ThicknessHingeResidual {
 public:
  static constexpr int num_residuals = 1;

  ThicknessHingeResidual(std::vector<ConicSurface<double>> surfaces,
                         std::vector<LensVariableSlot> variables, std::size_t surface, double height,
                         bool minimum, double target, double weight)
      : surfaces_(std::move(surfaces)),
        variables_(std::move(variables)),
        surface_(surface),
        height_(height),
        minimum_(minimum),
        target_(target),
        weight_(weight) {}

  template <class S>
  bool operator()(const S* const* parameters, S* residual) const {
    std::vector<ConicSurface<S>> s;
    if (!apply_variables<S>(surfaces_, variables_, parameters[0], s)) return false;
    S gap;
    if (!gap_at_height<S>(s, surface_, height_, gap)) return false;
    const S excess = minimum_ ? S(target_) - gap : gap - S(target_);
    residual[0] = value_of(excess) > 0 ? S(weight_) * excess : S(0);
    return std::isfinite(value_of(residual[0]));
  }

 private:
  std::vector<ConicSurface<double>> surfaces_;
  std::vector<LensVariableSlot> variables_;
  std::size_t surface_;
  double height_;
  bool minimum_;
  double target_, weight_;
};

/// One residual over the variables' parameter block: weight · (S_I − target) for
/// seidel_spherical; weight · (BFL − target) for bfl (undefined, false, when afocal: the BFL is
/// then infinite, so unlike the EFL's a start of the wrong sign cannot pass through it); for efl weight · target · (1 − target · φ), which is weight · (EFL − target)
/// · target/EFL, i.e. weight · (EFL − target) to first order at the target, and smooth through
/// φ = 0 (afocal), where EFL itself is infinite — so a start of the wrong sign of power can reach
/// the target.
class ParaxialOperandResidual {
 public:
  static constexpr int num_residuals = 1;

  ParaxialOperandResidual(std::vector<ConicSurface<double>> surfaces, double index_before,
                          std::vector<LensVariableSlot> variables, LensQuantity quantity,
                          double target, double weight, double marginal_height)
      : surfaces_(std::move(surfaces)),
        index_before_(index_before),
        variables_(std::move(variables)),
        quantity_(quantity),
        target_(target),
        weight_(weight),
        h_(marginal_height) {}

  template <class S>
  bool operator()(const S* const* parameters, S* residual) const {
    std::vector<ConicSurface<S>> s;
    if (!apply_variables<S>(surfaces_, variables_, parameters[0], s)) return false;
    if (quantity_ == LensQuantity::efl) {
      const S phi = paraxial_power<S>(s, index_before_);
      residual[0] = S(weight_ * target_) * (S(1) - S(target_) * phi);
    } else if (quantity_ == LensQuantity::bfl) {
      residual[0] = S(weight_) * (paraxial_bfl<S>(s, index_before_) - S(target_));
    } else {
      residual[0] = S(weight_) * (seidel_spherical<S>(s, index_before_, h_) - S(target_));
    }
    return std::isfinite(value_of(residual[0]));
  }

 private:
  std::vector<ConicSurface<double>> surfaces_;
  double index_before_;
  std::vector<LensVariableSlot> variables_;
  LensQuantity quantity_;
  double target_, weight_, h_;
};

}  // namespace snell
