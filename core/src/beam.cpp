// Beams: how a field's rays enter a sequential lens, with or without ray aiming (beam.hpp;
// docs/LENSES.md, "Beams and ray aiming").
#include <snell/core/beam.hpp>
#include <snell/core/error.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

namespace snell {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;
constexpr int kAimEvaluationsMax = 40;

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string describe(const Field& f) {
  std::ostringstream os;
  os << f;
  return os.str();
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const Field& f) {
  if (f.kind == Field::Kind::angle) return os << "field angle " << f.value << "°";
  return os << "object height " << f.value << " mm";
}

Beam::Beam(const SequentialLens& lens, double wavelength_um, Field field, double epd,
           BeamOptions options)
    : wavelength_um_(wavelength_um), field_(field), epd_(epd), options_(options) {
  const std::string what = "Beam (" + describe(field) + "): ";
  if (!std::isfinite(field.value)) throw InvalidInput(what + "the field value is not finite");
  if (!(options.weight >= 0) || !std::isfinite(options.weight))
    throw InvalidInput(what + "weight " + number(options.weight) + " is not a finite number ≥ 0");
  if (lens.object_distance == -std::numeric_limits<double>::infinity())
    throw InvalidInput(what + "the object distance is −infinity (use +infinity for an object at "
                              "infinity)");
  system_ = paraxial_system(lens, wavelength_um, options.stop_surface, epd);
  const double z_entrance = system_.pupils.z_entrance;
  if (!std::isfinite(z_entrance))
    throw InvalidInput(what + "the entrance pupil is at infinity (telecentric in object space): "
                              "no plane to launch the rays through");
  collimated_ = std::isinf(lens.object_distance);
  if (field.kind == Field::Kind::angle && !(std::fabs(field.value) < 90))
    throw InvalidInput(what + "a field angle must lie strictly between −90° and 90°");
  const double a = field.value * std::numbers::pi / 180;
  if (collimated_) {
    if (field.kind != Field::Kind::angle)
      throw InvalidInput(what + "an object at infinity has field angles, not object heights");
    direction_ = {0, std::sin(a), std::cos(a)};
  } else {
    const double z_object = -lens.object_distance;
    if (z_object == z_entrance)
      throw InvalidInput(what + "the entrance pupil lies on the object plane (z = " +
                         number(z_object) + "): every ray would leave one point of it");
    // An angle is the chief ray's: the line through the pupil's centre at angle a meets the object
    // plane at height tan(a) (z_object − z_entrance).
    const double h = field.kind == Field::Kind::object_height ? field.value
                                                              : std::tan(a) * (z_object - z_entrance);
    object_point_ = {0, h, z_object};
  }
  if (!options.aim) return;

  // Ray aiming: the surfaces before the stop, their apertures removed (a ray must be able to reach
  // every point of the stop while it is being aimed; the real trace vignettes it afterwards).
  const int stop = options.stop_surface;
  before_stop_.object_medium = lens.object_medium;
  for (int i = 0; i + 1 < stop; ++i) {
    before_stop_.surfaces.push_back(lens.surfaces[static_cast<std::size_t>(i)]);
    before_stop_.surfaces.back().semi_diameter = 0;
    z_stop_ += lens.surfaces[static_cast<std::size_t>(i)].thickness;
  }
  stop_surface_ = lens.surfaces[static_cast<std::size_t>(stop - 1)];
  if (!(system_.pupils.stop_semi_diameter > 0))
    throw InvalidInput(what + "the stop's paraxial semi-diameter is 0: nothing to aim at");
  // The chief ray: full Newton from the pupil's centre to the stop's centre.
  double x = 0, y = 0;
  const auto chief = [&]() -> bool {
    for (int evaluation = 0; evaluation < kAimEvaluationsMax; ++evaluation) {
      const std::optional<Vec3d> c = stop_crossing(x, y);
      if (!c) return false;
      chief_crossing_ = *c;
      const double tolerance = 1e-12 * system_.pupils.stop_semi_diameter;
      if (!inverse_jacobian(x, y, inverse_jacobian_)) return false;
      if (std::hypot(c->x, c->y) <= tolerance) return true;
      x -= inverse_jacobian_[0] * c->x + inverse_jacobian_[1] * c->y;
      y -= inverse_jacobian_[2] * c->x + inverse_jacobian_[3] * c->y;
    }
    return false;
  };
  if (!chief())
    throw InvalidInput(what + "ray aiming cannot find the chief ray through the stop's centre "
                              "(surface " + std::to_string(stop) + ")");
  chief_x_ = x, chief_y_ = y;
}

LaunchedRay Beam::through_entrance_pupil(double x, double y) const {
  const Vec3d on_pupil{x, y, system_.pupils.z_entrance};
  LaunchedRay r;
  if (collimated_) {
    r.direction = direction_;
    r.origin = on_pupil + (-on_pupil.z / direction_.z) * direction_;  // the same line, on z = 0
    r.path = dot(r.origin, r.direction);
    return r;
  }
  Vec3d d = normalized(on_pupil - object_point_);
  if (d.z < 0) d = -1.0 * d;  // a virtual object behind the pupil: light still runs along +z
  r.direction = d;
  r.origin = object_point_ + (-object_point_.z / d.z) * d;
  r.path = dot(r.origin - object_point_, d);
  return r;
}

std::optional<Vec3d> Beam::stop_crossing(double x, double y) const {
  const LaunchedRay launch = through_entrance_pupil(x, y);
  Vec3d p = launch.origin, d = launch.direction;
  if (!before_stop_.surfaces.empty()) {
    const RealRay r = trace_real_ray(before_stop_, wavelength_um_, p, d, z_stop_);
    if (r.fate != RayFate::arrived) return std::nullopt;
    p = r.point, d = r.direction;
  }
  const auto hit = intersect_surface(stop_surface_, {p.x, p.y, p.z - z_stop_}, d);
  if (!hit) return std::nullopt;
  return hit->point;
}

bool Beam::inverse_jacobian(double x, double y, double (&inverse)[4]) const {
  // Central differences: the Jacobian only steers Newton's iteration; the root is as accurate as
  // the stop crossing itself, whatever the Jacobian's error.
  const double h = 1e-6 * epd_;
  const auto px = stop_crossing(x + h, y), mx = stop_crossing(x - h, y);
  const auto py = stop_crossing(x, y + h), my = stop_crossing(x, y - h);
  if (!px || !mx || !py || !my) return false;
  const double j00 = (px->x - mx->x) / (2 * h), j01 = (py->x - my->x) / (2 * h);
  const double j10 = (px->y - mx->y) / (2 * h), j11 = (py->y - my->y) / (2 * h);
  const double det = j00 * j11 - j01 * j10;
  if (!(det != 0) || !std::isfinite(det)) return false;
  inverse[0] = j11 / det, inverse[1] = -j01 / det, inverse[2] = -j10 / det, inverse[3] = j00 / det;
  return true;
}

std::optional<LaunchedRay> Beam::aimed(double px, double py) const {
  const double r_stop = system_.pupils.stop_semi_diameter;
  const double tx = px * r_stop, ty = py * r_stop, tolerance = 1e-12 * r_stop;
  // Start from the linear prediction about the chief ray, then chord steps with the chief's
  // Jacobian; a chord step that does not shrink the residual recomputes the Jacobian there.
  double J[4] = {inverse_jacobian_[0], inverse_jacobian_[1], inverse_jacobian_[2], inverse_jacobian_[3]};
  const double ex = tx - chief_crossing_.x, ey = ty - chief_crossing_.y;
  double x = chief_x_ + J[0] * ex + J[1] * ey, y = chief_y_ + J[2] * ex + J[3] * ey;
  double previous = std::numeric_limits<double>::infinity();
  for (int evaluation = 0; evaluation < kAimEvaluationsMax; ++evaluation) {
    const std::optional<Vec3d> c = stop_crossing(x, y);
    if (!c) return std::nullopt;
    const double fx = c->x - tx, fy = c->y - ty, residual = std::hypot(fx, fy);
    if (residual <= tolerance) return through_entrance_pupil(x, y);
    if (!(residual < 0.5 * previous)) {
      evaluation += 4;
      if (!inverse_jacobian(x, y, J)) return std::nullopt;
    }
    previous = residual;
    const double sx = J[0] * fx + J[1] * fy, sy = J[2] * fx + J[3] * fy;
    x -= sx, y -= sy;
    // Stalled at rounding level: the crossing cannot get closer than its own error.
    if (std::hypot(sx, sy) <= 4 * kUnitRoundoff * (std::hypot(x, y) + epd_))
      return through_entrance_pupil(x, y);
  }
  return std::nullopt;
}

std::optional<LaunchedRay> Beam::ray(double px, double py) const {
  if (!std::isfinite(px) || !std::isfinite(py))
    throw InvalidInput("Beam::ray: pupil point (" + number(px) + ", " + number(py) +
                       ") is not finite");
  if (!options_.aim) return through_entrance_pupil(px * epd_ / 2, py * epd_ / 2);
  if (px == 0 && py == 0) return through_entrance_pupil(chief_x_, chief_y_);
  return aimed(px, py);
}

}  // namespace snell
