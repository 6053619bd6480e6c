#pragma once
// snell/core/beam.hpp — how the rays of one field and one wavelength enter a sequential lens: from
// an object at infinity (a collimated beam at a field angle) or at a finite distance (a point of
// the object plane, given by its height or by the chief ray's angle), through pupil coordinates
// (Px, Py) of the unit disc mapped onto the paraxial entrance pupil, or — with ray aiming — onto
// the real stop. Every analysis of lens_analysis.hpp takes a Beam, so they all launch alike.
//
// Conventions: those of sequential.hpp (light along +z, surface 1's vertex at z = 0, mm, µm). A
// field angle a gives the direction (0, sin a, cos a); an object height h the object point
// (0, h, −object_distance). docs/LENSES.md ("Beams and ray aiming") has the derivations.
#include <snell/core/sequential.hpp>
#include <snell/core/vec3.hpp>

#include <iosfwd>
#include <optional>

namespace snell {

/// A field point in the y–z plane. For an object at infinity only an angle means anything; for an
/// object at a finite distance the angle is the chief ray's in object space (the line through the
/// paraxial entrance pupil's centre at that angle meets the object plane at the object point).
struct Field {
  enum class Kind { angle, object_height };
  Kind kind = Kind::angle;
  double value = 0;  ///< degrees (angle) or mm (object height)

  static Field angle(double degrees) { return {Kind::angle, degrees}; }
  static Field object_height(double mm) { return {Kind::object_height, mm}; }
  friend bool operator==(const Field&, const Field&) = default;
};
std::ostream& operator<<(std::ostream& os, const Field& f);

/// One ray of a beam, ready for trace_real_ray: its origin on surface 1's vertex plane z = 0 (the
/// same line as launched; one start plane for every ray, so optical paths compare), its unit
/// direction, and `path`, the geometric length from the beam's reference wavefront to the origin
/// (signed, along the direction): for a collimated beam the plane through (0, 0, 0) normal to it,
/// for a finite object the object point. The optical path from the wavefront is n_object · path
/// plus trace_real_ray's optical_path.
struct LaunchedRay {
  Vec3d origin;
  Vec3d direction;
  double path = 0;
};

struct BeamOptions {
  int stop_surface = 1;  ///< 1-based: the aperture stop (it fixes the entrance pupil)
  /// Ray aiming: pupil point (Px, Py) is the ray that crosses the stop surface at (Px, Py) times the
  /// paraxial stop semi-diameter, found by Newton's method on the real ray; without it, the ray
  /// through (Px, Py)·EPD/2 of the paraxial entrance-pupil plane.
  bool aim = false;
  double weight = 1;  ///< the wavelength's weight when several beams make one (polychromatic) spot
};

/// A beam: one field, one wavelength, an entrance-pupil diameter and the options. Construction
/// does the paraxial work once (paraxial_system: the entrance pupil, the stop's size, the paraxial
/// image of the object) and, when aiming, aims the chief ray. Throws snell::InvalidInput for what
/// cannot be launched: a field angle with |a| ≥ 90°, an object height with the object at
/// infinity, a non-finite field, an entrance pupil at infinity (telecentric in object space) or on
/// the object plane, a weight that is negative or not finite, and what paraxial_system refuses
/// (afocal lens, bad stop, bad EPD).
class Beam {
 public:
  Beam(const SequentialLens& lens, double wavelength_um, Field field, double epd,
       BeamOptions options = {});

  /// The ray through pupil point (px, py) of the unit disc. nullopt when aiming cannot find it (the
  /// stop point is not reached by any real ray near the paraxial guess: the ray is lost, as a
  /// vignetted one would be). Without aiming it always has a value.
  std::optional<LaunchedRay> ray(double px, double py) const;

  double wavelength_um() const { return wavelength_um_; }
  double weight() const { return options_.weight; }
  const Field& field() const { return field_; }
  double epd() const { return epd_; }
  const BeamOptions& options() const { return options_; }
  const ParaxialSystem& paraxial() const { return system_; }
  /// The paraxial image of the object plane (the rear focus for an object at infinity): where the
  /// analyses put the image plane unless told otherwise.
  double z_image() const { return system_.conjugates.z_image; }
  bool collimated() const { return collimated_; }
  /// The object point (collimated(): unused) and the collimated direction (else: unused).
  const Vec3d& object_point() const { return object_point_; }
  const Vec3d& collimated_direction() const { return direction_; }

 private:
  LaunchedRay through_entrance_pupil(double x, double y) const;  // (x, y) in mm on its plane
  std::optional<Vec3d> stop_crossing(double x, double y) const;
  std::optional<LaunchedRay> aimed(double px, double py) const;
  /// The inverse of d(stop crossing)/d(entrance-pupil point) at (x, y); false where it is singular.
  bool inverse_jacobian(double x, double y, double (&inverse)[4]) const;

  double wavelength_um_;
  Field field_;
  double epd_;
  BeamOptions options_;
  ParaxialSystem system_;
  bool collimated_ = true;
  Vec3d object_point_, direction_;
  // Aiming only: surfaces 1 … stop − 1 and the stop surface, with unlimited semi-diameters.
  SequentialLens before_stop_;
  SequentialSurface stop_surface_;
  double z_stop_ = 0;  ///< the stop surface's vertex
  // The aimed chief ray, and the Jacobian of the stop crossing with respect to the entrance-pupil
  // point there (its inverse, row-major): the start and the chord of every other ray's Newton.
  double chief_x_ = 0, chief_y_ = 0;
  Vec3d chief_crossing_;
  double inverse_jacobian_[4] = {1, 0, 0, 1};
};

}  // namespace snell
