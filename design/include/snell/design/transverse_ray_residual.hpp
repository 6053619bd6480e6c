#pragma once
// snell/design/transverse_ray_residual.hpp — how far one real ray lands from the chief ray on the
// image plane, as a function of the lens's variable curvatures, conic constants, aspheric
// coefficients and thicknesses.
//
// A residual functor in the form Ceres' DynamicAutoDiffCostFunction expects (operator() over the
// scalar taking one parameter block, returning false where the residual is undefined), without any
// dependency on Ceres: it is written against snell::trace_conic_ray<S> (core/real_ray.hpp), so
// ceres::Jet flows through the closed-form conic intersections, the one-Newton-step aspheric
// intersections (implicit differentiation) and the certified refraction algebra, and the
// derivative is that of the real-ray trace itself.
//
//   auto* cost = new ceres::DynamicAutoDiffCostFunction<snell::TransverseRayResidual>(
//       new snell::TransverseRayResidual(surfaces, n_object, variables, ray, chief, z, weight));
//   cost->AddParameterBlock(static_cast<int>(variables.size()));
//   cost->SetNumResiduals(2);
//
// Residual: √w · (x − x_chief, y − y_chief) on the plane z = z_image, w the pupil point's
// quadrature weight (times its field's and wavelength's weights in a polychromatic, multi-field
// merit), so that ½Σ|r|² is half the weighted mean square spot radius about the chief ray. The
// parameter block holds the variables' values, in order; every other surface parameter is frozen
// at its value in `surfaces`. The chief ray is traced through `surfaces` too, unless the second
// constructor gives it surfaces of its own: the same lens at another wavelength (other indices),
// so that a ray of one colour is measured from the chief ray of the primary colour, as a
// polychromatic spot about the chief ray is.
//
// Undefined (returns false, Ceres rejects the step; never a NaN): the ray or the chief ray misses
// a surface, is vignetted or totally internally reflected, does not travel towards the image
// plane (d_z <= 0 after the last surface; d_z >= 0 after an odd number of mirrors, when the light
// leaves towards −z), or any value is not finite.
#include <snell/core/real_ray.hpp>
#include <snell/core/scalar.hpp>
#include <snell/core/vec3.hpp>

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace snell {

/// Which parameter of a surface a design variable is: its curvature, conic constant, one
/// even-aspheric coefficient, or its thickness (the axial gap to the next vertex).
enum class LensParameter { curvature, conic, aspheric, thickness };

/// A variable's place: surface (0-based index into the surfaces), parameter, and for an aspheric
/// coefficient its index into ConicSurface::aspheric (0 is A4, 6 is A16), which must exist.
struct LensVariableSlot {
  std::size_t surface = 0;
  LensParameter parameter = LensParameter::curvature;
  std::size_t term = 0;
};

/// The surfaces in S with the variables' values (params, in the order of `variables`) put in
/// their slots; false (and no NaN passed on) if a value is not finite. Shared by the residuals.
template <class S>
bool apply_variables(const std::vector<ConicSurface<double>>& base,
                     const std::vector<LensVariableSlot>& variables, const S* params,
                     std::vector<ConicSurface<S>>& s) {
  s.clear();
  s.reserve(base.size());
  for (const ConicSurface<double>& b : base) {
    ConicSurface<S>& t = s.emplace_back();
    t.curvature = S(b.curvature), t.conic = S(b.conic), t.thickness = S(b.thickness);
    t.index_after = b.index_after, t.semi_diameter = b.semi_diameter, t.mirror = b.mirror;
    for (const double a : b.aspheric) t.aspheric.push_back(S(a));
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const S& v = params[i];
    if (!std::isfinite(value_of(v))) return false;
    ConicSurface<S>& target = s[variables[i].surface];
    switch (variables[i].parameter) {
      case LensParameter::curvature: target.curvature = v; break;
      case LensParameter::conic: target.conic = v; break;
      case LensParameter::thickness: target.thickness = v; break;
      case LensParameter::aspheric: target.aspheric[variables[i].term] = v; break;
    }
  }
  return true;
}

class TransverseRayResidual {
 public:
  static constexpr int num_residuals = 2;

  struct Ray {
    Vec3d origin, direction;
  };

  TransverseRayResidual(std::vector<ConicSurface<double>> surfaces, double index_before,
                        std::vector<LensVariableSlot> variables, Ray ray, Ray chief,
                        double z_image, double weight)
      : surfaces_(std::move(surfaces)),
        index_before_(index_before),
        variables_(std::move(variables)),
        ray_(ray),
        chief_(chief),
        z_image_(z_image),
        sqrt_weight_(std::sqrt(weight)) {}

  /// The ray through `surfaces` (index_before before surface 1), the chief ray through
  /// `chief_surfaces` (chief_index_before): the same lens, with the same variables' slots, at the
  /// primary wavelength.
  TransverseRayResidual(std::vector<ConicSurface<double>> surfaces, double index_before,
                        std::vector<ConicSurface<double>> chief_surfaces,
                        double chief_index_before, std::vector<LensVariableSlot> variables,
                        Ray ray, Ray chief, double z_image, double weight)
      : TransverseRayResidual(std::move(surfaces), index_before, std::move(variables), ray, chief,
                              z_image, weight) {
    chief_surfaces_ = std::move(chief_surfaces);
    chief_index_before_ = chief_index_before;
  }

  template <class S>
  bool operator()(const S* const* parameters, S* residual) const {
    std::vector<ConicSurface<S>> s, sc;
    if (!apply_variables<S>(surfaces_, variables_, parameters[0], s)) return false;
    const bool own_chief = !chief_surfaces_.empty();
    if (own_chief && !apply_variables<S>(chief_surfaces_, variables_, parameters[0], sc))
      return false;
    const auto point = [&](const std::vector<ConicSurface<S>>& through, double index_before,
                           const Ray& r, Vec3<S>& out) {
      const ConicRay<S> traced = trace_conic_ray<S>(
          through, index_before, lift<S>(r.origin), lift<S>(r.direction), z_image_);
      if (traced.fate != RayFate::arrived ||
          !(final_direction_sign(through) * value_of(traced.direction.z) > 0))
        return false;
      out = traced.point;
      return std::isfinite(value_of(out.x)) && std::isfinite(value_of(out.y));
    };
    Vec3<S> p, q;
    if (!point(s, index_before_, ray_, p)) return false;
    if (!(own_chief ? point(sc, chief_index_before_, chief_, q)
                    : point(s, index_before_, chief_, q)))
      return false;
    residual[0] = S(sqrt_weight_) * (p.x - q.x);
    residual[1] = S(sqrt_weight_) * (p.y - q.y);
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
  Ray ray_, chief_;
  double z_image_;
  double sqrt_weight_;
  std::vector<ConicSurface<double>> chief_surfaces_;  ///< empty: the chief ray through surfaces_
  double chief_index_before_ = 1;
};

}  // namespace snell
