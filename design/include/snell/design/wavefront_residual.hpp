#pragma once
// snell/design/wavefront_residual.hpp — the optical path difference of a beam's pupil rays
// against the reference sphere, as a function of the lens's variable curvatures, conic constants,
// aspheric coefficients and thicknesses: the residuals of the RMS-wavefront operand
// (LensQuantity::wavefront_rms).
//
// A residual functor in the form Ceres' DynamicAutoDiffCostFunction expects, without any
// dependency on Ceres (like TransverseRayResidual): one beam (one field at one wavelength), one
// residual per pupil ray, written against trace_conic_ray<S> (core/real_ray.hpp), whose
// optical_path carries Σ n·t in S, so the derivative is that of the real-ray trace.
//
//   auto* cost = new ceres::DynamicAutoDiffCostFunction<snell::WavefrontResidual>(
//       new snell::WavefrontResidual(surfaces, n_object, variables, stop, chief, rays, weights, z));
//   cost->AddParameterBlock(static_cast<int>(variables.size()));
//   cost->SetNumResiduals(static_cast<int>(rays.size()));
//
// The definition is core's wavefront_error (lens_analysis.hpp) with the image plane the merit's
// fixed z_image, at the beam's own wavelength, without tilt removal — the usual "RMS wavefront
// error referenced to the chief ray":
//   - the reference sphere is centred on the chief ray's intercept I with the plane z = z_image
//     and passes through the chief ray's intercept E with the paraxial exit-pupil plane (the image
//     of the stop by the surfaces after it, traced here in S by the y–nu trace, so it moves with
//     the variables);
//   - each ray's optical path runs from the beam's reference wavefront (n_object × Ray::path,
//     LaunchedRay::path) along its real path (n·t per segment, t signed) to its intersection with
//     the sphere on E's side, by the same operations as wavefront_error;
//   - OPD_i = OPL_i − OPL_chief (mm), and the residual is √w_i (OPD_i − p), p = Σ w_j OPD_j / Σ w_j
//     the weighted mean (the piston), so that Σ r² = Σ w · (weighted mean square OPD about the
//     piston): with w_i the quadrature weights (sum 1) times a beam weight W, Σ r² = W · RMS².
// Residuals in mm, not waves, so that several wavelengths add as path differences (an RMS of
// 1/14 wave at 0.5876 µm, Maréchal's criterion, is 4.2e-5 mm).
//
// Undefined (returns false, Ceres rejects the step; never a NaN): a ray or the chief ray misses a
// surface, is vignetted or totally internally reflected, does not travel towards the image plane,
// misses the reference sphere, the exit pupil is at infinity (telecentric in image space), or any
// value is not finite.
#include <snell/core/real_ray.hpp>
#include <snell/core/scalar.hpp>
#include <snell/core/vec3.hpp>
#include <snell/design/transverse_ray_residual.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace snell {

/// The paraxial exit pupil's z (mm from surface 1's vertex): the axial crossing, in image space,
/// of a paraxial ray through the centre of surface `stop` (0-based), traced by the y–nu trace
/// from there (as paraxial_system's PupilFigures::z_exit). nullopt when the ray leaves parallel to
/// the axis (an exit pupil at infinity).
template <class S>
std::optional<S> paraxial_exit_pupil_z(const std::vector<ConicSurface<S>>& surfaces,
                                       std::size_t stop) {
  S y(0), nu(1), z_last(0);
  double n = 1;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const ConicSurface<S>& s = surfaces[i];
    const double n2 = signed_index_after(s, n);  // n′ = −n at a mirror (sequential.hpp)
    if (i >= stop) nu = nu - y * s.curvature * S(n2 - n);
    n = n2;
    if (i + 1 < surfaces.size()) {
      if (i >= stop) y = y + s.thickness * nu / S(n);
      z_last = z_last + s.thickness;
    }
  }
  if (value_of(nu) == 0) return std::nullopt;
  return z_last - S(n) * y / nu;
}

class WavefrontResidual {
 public:
  /// A launched ray (LaunchedRay): origin, direction and the geometric path from the beam's
  /// reference wavefront to the origin.
  struct Ray {
    Vec3d origin, direction;
    double path = 0;
  };

  /// The beam's rays through `surfaces` (index_before before surface 1; the stop is surface
  /// `stop`, 0-based), measured from `chief`, the beam's own chief ray; weights[i] ≥ 0 is ray i's.
  WavefrontResidual(std::vector<ConicSurface<double>> surfaces, double index_before,
                    std::vector<LensVariableSlot> variables, std::size_t stop, Ray chief,
                    std::vector<Ray> rays, std::vector<double> weights, double z_image)
      : surfaces_(std::move(surfaces)),
        index_before_(index_before),
        variables_(std::move(variables)),
        stop_(stop),
        chief_(chief),
        rays_(std::move(rays)),
        weights_(std::move(weights)),
        z_image_(z_image) {
    for (const double w : weights_) sqrt_weights_.push_back(std::sqrt(w)), total_ += w;
  }
  int num_residuals() const { return static_cast<int>(rays_.size()); }

  /// The OPDs (mm) before piston removal, ray by ray, in S; false where undefined (see above).
  template <class S>
  bool opd(const S* parameters, std::vector<S>& out) const {
    std::vector<ConicSurface<S>> s;
    if (!apply_variables<S>(surfaces_, variables_, parameters, s)) return false;
    const double n_image = s.back().index_after;
    const std::optional<S> z_exit = paraxial_exit_pupil_z<S>(s, stop_);
    if (!z_exit || !std::isfinite(value_of(*z_exit))) return false;
    const auto trace = [&](const Ray& r, ConicRay<S>& out_ray) {
      out_ray = trace_conic_ray<S>(s, index_before_, lift<S>(r.origin), lift<S>(r.direction), z_image_);
      return out_ray.fate == RayFate::arrived &&
             final_direction_sign(s) * value_of(out_ray.direction.z) > 0 &&
             std::isfinite(value_of(out_ray.point.x)) && std::isfinite(value_of(out_ray.point.y));
    };
    ConicRay<S> chief;
    if (!trace(chief_, chief)) return false;
    // The reference sphere, as wavefront_error: centre I on the image plane, through E.
    const Vec3<S>& cd = chief.direction;
    const Vec3<S>& cq = chief.last_surface_point;
    const Vec3<S> I = chief.point;
    const Vec3<S> E = cq + ((*z_exit - cq.z) / cd.z) * cd;
    const Vec3<S> EI = E - I;
    // The optical path to the sphere on E's side (wavefront_error's operations): |q − I + s d|² =
    // R², s² + 2 b s + c = 0, c = (q − E)·(q − I + E − I), free of cancellation near E.
    const auto opl = [&](const Ray& launch, const ConicRay<S>& r, S& value) {
      using std::sqrt;
      const Vec3<S> qI = r.last_surface_point - I;
      const S b = dot(qI, r.direction), c = dot(r.last_surface_point - E, qI + EI);
      const S disc = b * b - c;
      if (!(value_of(disc) > 0)) return false;
      const S root = sqrt(disc);
      const S q1 = std::signbit(value_of(b)) ? S(-b + root) : S(-b - root);
      S step = q1;
      if (value_of(q1) != 0) {
        const S s2 = c / q1;
        const auto side = [&](const S& t) { return value_of(dot(qI + t * r.direction, EI)); };
        if (side(s2) > side(step)) step = s2;
      }
      value = S(index_before_ * launch.path) + r.optical_path + S(n_image) * step;
      return std::isfinite(value_of(value));
    };
    S opl_chief;
    if (!opl(chief_, chief, opl_chief)) return false;
    out.resize(rays_.size());
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      ConicRay<S> r;
      S v;
      if (!trace(rays_[i], r) || !opl(rays_[i], r, v)) return false;
      out[i] = v - opl_chief;
    }
    return true;
  }

  template <class S>
  bool operator()(const S* const* parameters, S* residual) const {
    std::vector<S> w;
    if (!opd<S>(parameters[0], w)) return false;
    S piston(0);
    for (std::size_t i = 0; i < w.size(); ++i) piston = piston + S(weights_[i]) * w[i];
    if (total_ > 0) piston = piston / S(total_);
    for (std::size_t i = 0; i < w.size(); ++i) residual[i] = S(sqrt_weights_[i]) * (w[i] - piston);
    return true;
  }

 private:
  template <class S>
  static Vec3<S> lift(const Vec3d& v) {
    return Vec3<S>(S(v.x), S(v.y), S(v.z));
  }

  std::vector<ConicSurface<double>> surfaces_;
  double index_before_;
  std::vector<LensVariableSlot> variables_;
  std::size_t stop_;
  Ray chief_;
  std::vector<Ray> rays_;
  std::vector<double> weights_, sqrt_weights_;
  double total_ = 0;
  double z_image_;
};

}  // namespace snell
