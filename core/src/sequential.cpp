// Sequential tracing of rotationally symmetric lenses (sequential.hpp; the model in
// docs/LENSES.md).
#include <snell/core/error.hpp>
#include <snell/core/real_ray.hpp>
#include <snell/core/refraction.hpp>
#include <snell/core/sequential.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

namespace snell {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;  // u = 2⁻⁵³
constexpr double gamma(int n) { return n * kUnitRoundoff / (1 - n * kUnitRoundoff); }
// The rounding budget of f(t) = z − sag: ρ = x² + y² (x, y themselves rounded: ~5 roundings),
// √(1 − (1 + k) c² ρ) (~5), the conic quotient (~3), Horner over ≤ 7 coefficients (2 per term,
// 14), the final two subtractions (2): under 30, rounded up to 32 so that the bound's own
// rounding is covered. The bound multiplies Σ|terms| (and ρ·|d sag/dρ| for the rounding of ρ).
constexpr int kAsphericTermsMax = 7;
constexpr int kNewtonIterationsMax = 50;
const double kNewtonGamma = gamma(32);

bool has_aspheric(std::span<const double> aspheric) {
  if (aspheric.size() > static_cast<std::size_t>(kAsphericTermsMax))
    throw InvalidInput("sequential surface: " + std::to_string(aspheric.size()) +
                       " aspheric coefficients, at most 7 (A4 … A16)");
  for (double a : aspheric)
    if (a != 0) return true;
  return false;
}
bool has_aspheric(const SequentialSurface& s) { return has_aspheric(std::span<const double>(s.aspheric)); }

/// The sag's pieces at ρ = r²: conic part, its ρ-derivative, aspheric part, its ρ-derivative,
/// √(1 − (1 + k) c² ρ), and Σ (j + 1)|A_2j| ρ^j for the rounding bound.
struct SagTerms {
  double conic = 0, d_conic = 0, aspheric = 0, d_aspheric = 0, root = 1, aspheric_bound = 0;
};
std::optional<SagTerms> sag_terms(double c, double k, std::span<const double> aspheric,
                                  double rho) {
  const double kk = 1 + k;
  SagTerms t;
  const double D = 1 - kk * c * c * rho;
  if (!(D > 0)) return std::nullopt;  // also NaN; at D = 0 the slope is infinite
  t.root = std::sqrt(D);
  t.conic = c * rho / (1 + t.root);
  t.d_conic = c / (2 * t.root);  // from c(ρ + (1 + k) s²) = 2s: s' = c / (2 (1 − c (1 + k) s))
  // a(ρ) = ρ² Σ_i A_i ρ^i (A_0 = A4), a'(ρ) = ρ Σ_i (i + 2) A_i ρ^i, by Horner.
  double q = 0, dq = 0, bound = 0;
  for (std::size_t i = aspheric.size(); i-- > 0;) {
    q = q * rho + aspheric[i];
    dq = dq * rho + static_cast<double>(i + 2) * aspheric[i];
    bound = bound * rho + static_cast<double>(i + 3) * std::fabs(aspheric[i]);
  }
  t.aspheric = rho * rho * q;
  t.d_aspheric = rho * dq;
  t.aspheric_bound = rho * rho * bound;
  return t;
}
std::optional<SagTerms> sag_terms(const SequentialSurface& s, double rho) {
  return sag_terms(s.curvature, s.conic, s.aspheric, rho);
}

}  // namespace

namespace detail {
void check_mirror_medium(int surface, double n_before, double n_after) {
  if (n_after == n_before) return;
  std::ostringstream os;
  os.precision(17);
  os << "surface " << surface << " is a mirror, but its medium_after has index " << n_after
     << " and the medium before it " << n_before
     << ": the reflected light returns into the medium it came in (give that medium)";
  throw InvalidInput(os.str());
}
}  // namespace detail

int final_direction_sign(const SequentialLens& lens) {
  int sign = 1;
  for (const SequentialSurface& s : lens.surfaces)
    if (s.mirror) sign = -sign;
  return sign;
}

double sag(const SequentialSurface& s, double r) {
  has_aspheric(s);  // validates the coefficient count
  const auto t = sag_terms(s, r * r);
  if (!t) {
    // D = 0 exactly is the conic's rim: the sag is defined there (the slope is not).
    const double c = s.curvature, kk = 1 + s.conic;
    if (1 - kk * c * c * r * r == 0) {
      double a = 0;
      for (std::size_t i = s.aspheric.size(); i-- > 0;) a = a * r * r + s.aspheric[i];
      return c * r * r + r * r * r * r * a;
    }
    return std::nan("");
  }
  return t->conic + t->aspheric;
}

std::optional<SurfaceIntersection> intersect_surface(const SequentialSurface& s, const Vec3d& p,
                                                     const Vec3d& d) {
  return intersect_surface(s.curvature, s.conic, s.aspheric, p, d);
}

std::optional<SurfaceIntersection> intersect_surface(double curvature, double conic_constant,
                                                     std::span<const double> aspheric,
                                                     const Vec3d& p, const Vec3d& d) {
  // The conic in closed form (real_ray.hpp's intersect_conic, shared with the Jet trace).
  const std::optional<ConicHit<double>> conic = intersect_conic(curvature, conic_constant, p, d);
  if (!has_aspheric(aspheric)) {
    if (!conic) return std::nullopt;
    SurfaceIntersection h;
    h.t = conic->t;
    h.point = conic->point;
    h.normal = conic->normal;
    return h;
  }
  // Newton on f(t) = z(t) − sag(ρ(t)) from the conic's root, or the vertex plane's.
  const double c = curvature;
  double t = 0;
  if (conic)
    t = conic->t;
  else if (d.z != 0)
    t = -p.z / d.z;
  else
    return std::nullopt;
  for (int it = 1; it <= kNewtonIterationsMax; ++it) {
    const double x = p.x + t * d.x, y = p.y + t * d.y, rho = x * x + y * y;
    const auto st = sag_terms(c, conic_constant, aspheric, rho);
    if (!st) return std::nullopt;
    const double tdz = t * d.z;
    const double f = p.z + tdz - st->conic - st->aspheric;
    const double slope = st->d_conic + st->d_aspheric;  // d sag / dρ
    const double fp = d.z - slope * 2 * (x * d.x + y * d.y);
    if (fp == 0 || !std::isfinite(fp) || !std::isfinite(f)) return std::nullopt;
    const double ef = kNewtonGamma * (std::fabs(p.z) + std::fabs(tdz) + std::fabs(st->conic) +
                                      rho * std::fabs(st->d_conic) + st->aspheric_bound);
    const double step = f / fp;
    t -= step;
    if (std::fabs(f) <= ef || std::fabs(step) <= 2 * kUnitRoundoff * std::fabs(t)) {
      SurfaceIntersection h;
      h.t = t;
      h.point = p + t * d;
      const auto at = sag_terms(c, conic_constant, aspheric, h.point.x * h.point.x + h.point.y * h.point.y);
      if (!at) return std::nullopt;
      // ∇(z − sag) = (−2x s', −2y s', 1), times −√D so that it stays finite at the conic's rim
      // and equals the conic's (c x, c y, c (1 + k) z − 1) when there are no aspheric terms.
      const double g = c + 2 * at->root * at->d_aspheric;
      h.normal = {h.point.x * g, h.point.y * g, -at->root};
      h.iterations = it;
      return h;
    }
  }
  return std::nullopt;
}

std::ostream& operator<<(std::ostream& os, const SurfaceIntersection& h) {
  return os << "SurfaceIntersection{t=" << h.t << ", point=(" << h.point.x << ", " << h.point.y
            << ", " << h.point.z << "), normal=(" << h.normal.x << ", " << h.normal.y << ", "
            << h.normal.z << "), iterations=" << h.iterations << "}";
}

namespace {

/// Two paraxial rays through the system, and the heights at one surface on the way.
struct ParaxialTrace {
  double n_object = 1, n_image = 1;
  double A = 0, B = 0, C = 0, D = 0;  ///< [y', n'u'] = [[A, B], [C, D]] [y, nu] at the last surface
  double z_last = 0;
  double petzval = 0;
  double a_stop = 0, b_stop = 0;  ///< y at the stop surface of the rays (1, 0) and (0, 1)
  double u1 = 0, y1 = 0;          ///< ray (1, 0) as the original trace computed it
};

ParaxialTrace paraxial_trace(const SequentialLens& lens, double wavelength_um, int stop_surface) {
  if (lens.surfaces.empty()) throw InvalidInput("paraxial: the lens has no surfaces");
  ParaxialTrace r;
  // y–nu trace: at each surface n'u' = n u - y c (n' - n), then y += t u' to the next vertex.
  // Ray 1: y = 1, u = 0 (kept in exactly the operations of the first slice, so that EFL and BFL
  // do not move by a rounding); ray 2: y = 0, nu = 1. Indices are signed: negative while the
  // light travels towards −z (after an odd number of mirrors), n' = −n at a mirror.
  double n = lens.object_medium.index(wavelength_um);
  r.n_object = n;
  double y = 1, u = 0, y2 = 0, nu2 = 1;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const SequentialSurface& s = lens.surfaces[i];
    if (static_cast<int>(i) + 1 == stop_surface) r.a_stop = y, r.b_stop = y2;
    const double n_physical = s.medium_after.index(wavelength_um);
    if (s.mirror) detail::check_mirror_medium(static_cast<int>(i) + 1, std::fabs(n), n_physical);
    const double n_after = s.mirror ? -n : std::copysign(n_physical, n);
    const double power = s.curvature * (n_after - n);
    r.petzval += power / (n * n_after);
    const double nu = n * u - y * s.curvature * (n_after - n);
    u = nu / n_after;
    nu2 -= y2 * power;
    n = n_after;
    if (i + 1 < lens.surfaces.size()) {
      y += s.thickness * u;
      y2 += s.thickness * nu2 / n;
      r.z_last += s.thickness;
    }
  }
  r.n_image = n;
  r.y1 = y, r.u1 = u;
  r.A = y, r.C = n * u, r.B = y2, r.D = nu2;
  return r;
}

ParaxialFigures figures_of(const ParaxialTrace& r) {
  if (r.u1 == 0) throw InvalidInput("paraxial: the lens is afocal (no finite focus)");
  ParaxialFigures f;
  f.efl = -1 / (r.n_image * r.u1);  // 1 / total power; the rear focal length in air
  f.bfl = -r.y1 / r.u1;
  f.z_image = r.z_last + f.bfl;
  const double phi = -r.C;
  f.ffl = r.n_object * r.D / phi;
  f.z_front_focus = -f.ffl;
  f.z_front_principal = f.z_front_focus + r.n_object / phi;
  f.z_rear_principal = f.z_image - r.n_image / phi;
  f.petzval_sum = r.petzval;
  return f;
}

}  // namespace

ParaxialFigures paraxial(const SequentialLens& lens, double wavelength_um) {
  return figures_of(paraxial_trace(lens, wavelength_um, 0));
}

ParaxialSystem paraxial_system(const SequentialLens& lens, double wavelength_um, int stop_surface,
                               double epd) {
  if (stop_surface < 1 || stop_surface > static_cast<int>(lens.surfaces.size()))
    throw InvalidInput("paraxial_system: stop_surface " + std::to_string(stop_surface) +
                       " is not a surface number (1.." + std::to_string(lens.surfaces.size()) + ")");
  if (!(epd > 0) || !std::isfinite(epd))
    throw InvalidInput("paraxial_system: epd " + std::to_string(epd) + " is not positive and finite");
  if (std::isnan(lens.object_distance))
    throw InvalidInput("paraxial_system: the object distance is NaN");
  const ParaxialTrace r = paraxial_trace(lens, wavelength_um, stop_surface);
  ParaxialSystem sys;
  if (r.u1 != 0) {
    sys.figures = figures_of(r);
  } else {  // afocal: no focus, but pupils and the image of a finite object all exist
    sys.afocal = true;
    const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
    sys.figures = {inf, inf, inf, inf, -inf, nan, nan, r.petzval};
  }
  ConjugateFigures& conj = sys.conjugates;
  conj.z_object = -lens.object_distance;
  if (std::isinf(lens.object_distance)) {
    conj.z_image = sys.figures.z_image;
    conj.magnification = 0;
  } else {
    // The ray from the axial object point with u = 1: (y, nu) = (d, n) at surface 1.
    const double d = lens.object_distance;
    const double y_last = r.A * d + r.B * r.n_object, nu_last = r.C * d + r.D * r.n_object;
    conj.z_image = nu_last == 0 ? std::copysign(std::numeric_limits<double>::infinity(), y_last)
                                : r.z_last - r.n_image * y_last / nu_last;
    conj.magnification = r.n_object / nu_last;  // n u / (n' u'), u = 1
  }
  PupilFigures& p = sys.pupils;
  const double a = r.a_stop, b = r.b_stop, inf = std::numeric_limits<double>::infinity();
  // The chief ray a y + b nu = 0 at the stop: (y, nu) = (−b, a) at surface 1; it crosses the axis
  // in object space at z = −y n / nu = b n / a (±inf when a = 0: telecentric in object space).
  p.z_entrance = b * r.n_object / a;
  p.entrance_diameter = epd;
  // The marginal ray (epd/2, 0) has height a·epd/2 at the stop.
  p.stop_semi_diameter = std::fabs(a) * epd / 2;
  const double y_chief = -r.A * b + r.B * a, nu_chief = -r.C * b + r.D * a;
  if (nu_chief == 0) {
    p.z_exit = std::copysign(inf, y_chief);
    p.exit_diameter = inf;
  } else {
    const double to_exit = -r.n_image * y_chief / nu_chief;  // from the last vertex
    p.z_exit = r.z_last + to_exit;
    const double h = epd / 2;
    p.exit_diameter = 2 * std::fabs(r.A * h + to_exit * r.C * h / r.n_image);
  }
  return sys;
}

std::ostream& operator<<(std::ostream& os, const ParaxialFigures& f) {
  return os << "ParaxialFigures{efl=" << f.efl << ", bfl=" << f.bfl << ", z_image=" << f.z_image
            << ", ffl=" << f.ffl << ", z_front_focus=" << f.z_front_focus
            << ", z_front_principal=" << f.z_front_principal
            << ", z_rear_principal=" << f.z_rear_principal << ", petzval_sum=" << f.petzval_sum << "}";
}

std::ostream& operator<<(std::ostream& os, const PupilFigures& p) {
  return os << "PupilFigures{z_entrance=" << p.z_entrance << ", entrance_diameter=" << p.entrance_diameter
            << ", z_exit=" << p.z_exit << ", exit_diameter=" << p.exit_diameter
            << ", stop_semi_diameter=" << p.stop_semi_diameter << "}";
}

RealRay trace_real_ray(const SequentialLens& lens, double wavelength_um, const Vec3d& origin,
                       const Vec3d& direction, double z_plane) {
  RealRay r;
  Vec3d o = origin, d = normalized(direction);
  double n = lens.object_medium.index(wavelength_um), z_vertex = 0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const SequentialSurface& s = lens.surfaces[i];
    const int number = static_cast<int>(i) + 1;
    const auto hit = intersect_surface(s, {o.x, o.y, o.z - z_vertex}, d);
    if (!hit) {
      r.fate = RayFate::missed_surface, r.surface = number;
      return r;
    }
    const Vec3d& q = hit->point;
    if (s.semi_diameter > 0 && q.x * q.x + q.y * q.y > s.semi_diameter * s.semi_diameter) {
      r.fate = RayFate::vignetted, r.surface = number;
      return r;
    }
    const double n_after = s.medium_after.index(wavelength_um);
    r.optical_path += n * hit->t;  // |d| = 1, so t is the signed length
    if (s.mirror) {
      detail::check_mirror_medium(number, n, n_after);
      d = reflect(d, hit->normal);
    } else {
      const Refraction<double> out = refract(d, hit->normal, n, n_after);
      if (!out.refracted()) {
        r.fate = RayFate::total_internal_reflection, r.surface = number;
        return r;
      }
      d = out.direction;
    }
    o = {q.x, q.y, q.z + z_vertex};
    n = n_after;
    z_vertex += s.thickness;
  }
  const double t = (z_plane - o.z) / d.z;
  r.point = o + t * d;
  r.direction = d;
  r.last_surface_point = o;
  return r;
}

void trace_real_rays(const SequentialLens& lens, double wavelength_um, std::span<const Vec3d> origins,
                     std::span<const Vec3d> directions, double z_plane, std::vector<RealRay>& out) {
  if (origins.size() != directions.size())
    throw InvalidInput("trace_real_rays: " + std::to_string(origins.size()) + " origins but " +
                       std::to_string(directions.size()) + " directions");
  out.assign(origins.size(), RealRay{});
  std::vector<double> index_after(lens.surfaces.size());
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i)
    index_after[i] = lens.surfaces[i].medium_after.index(wavelength_um);
  const double index_before = lens.object_medium.index(wavelength_um);
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i)
    if (lens.surfaces[i].mirror)
      detail::check_mirror_medium(static_cast<int>(i) + 1, i == 0 ? index_before : index_after[i - 1],
                                  index_after[i]);

  // Blocks small enough to stay in cache, large enough for the batch kernel's vector width.
  constexpr std::size_t kBlock = 256;
  std::vector<Vec3d> o(kBlock), d(kBlock);
  std::vector<std::size_t> alive(kBlock);
  std::vector<RefractionQuery> queries(kBlock);
  std::vector<Refraction<double>> refracted(kBlock);
  std::vector<Vec3d> points(kBlock);
  std::vector<double> path(kBlock), step(kBlock);
  for (std::size_t begin = 0; begin < origins.size(); begin += kBlock) {
    const std::size_t count = std::min(kBlock, origins.size() - begin);
    std::size_t n_alive = count;
    for (std::size_t k = 0; k < count; ++k) {
      o[k] = origins[begin + k], d[k] = normalized(directions[begin + k]);
      path[k] = 0;
      alive[k] = k;
    }
    double n = index_before, z_vertex = 0;
    for (std::size_t i = 0; i < lens.surfaces.size() && n_alive > 0; ++i) {
      const SequentialSurface& s = lens.surfaces[i];
      const int number = static_cast<int>(i) + 1;
      // Intersect every live ray (as trace_real_ray does, ray by ray); the survivors form the
      // batch, in order.
      std::size_t m = 0;
      for (std::size_t a = 0; a < n_alive; ++a) {
        const std::size_t k = alive[a];
        const auto hit = intersect_surface(s, {o[k].x, o[k].y, o[k].z - z_vertex}, d[k]);
        RealRay& r = out[begin + k];
        if (!hit) {
          r.fate = RayFate::missed_surface, r.surface = number;
          continue;
        }
        const Vec3d& q = hit->point;
        if (s.semi_diameter > 0 && q.x * q.x + q.y * q.y > s.semi_diameter * s.semi_diameter) {
          r.fate = RayFate::vignetted, r.surface = number;
          continue;
        }
        queries[m] = {d[k], hit->normal, n, index_after[i]};
        points[m] = q;
        step[m] = hit->t;
        alive[m++] = k;
      }
      // A mirror reflects each ray (snell::reflect, as trace_real_ray); the rest go through the
      // batch refraction kernel.
      if (!s.mirror)
        refract(std::span<const RefractionQuery>(queries.data(), m),
                std::span<Refraction<double>>(refracted.data(), m));
      n_alive = 0;
      for (std::size_t a = 0; a < m; ++a) {
        const std::size_t k = alive[a];
        if (s.mirror) {
          path[k] += n * step[a];
          d[k] = reflect(d[k], queries[a].n);
          o[k] = {points[a].x, points[a].y, points[a].z + z_vertex};
          alive[n_alive++] = k;
          continue;
        }
        if (!refracted[a].refracted()) {
          out[begin + k].fate = RayFate::total_internal_reflection, out[begin + k].surface = number;
          continue;
        }
        path[k] += n * step[a];
        d[k] = refracted[a].direction;
        o[k] = {points[a].x, points[a].y, points[a].z + z_vertex};
        alive[n_alive++] = k;
      }
      n = index_after[i];
      z_vertex += s.thickness;
    }
    for (std::size_t a = 0; a < n_alive; ++a) {
      const std::size_t k = alive[a];
      const double t = (z_plane - o[k].z) / d[k].z;
      out[begin + k].point = o[k] + t * d[k];
      out[begin + k].direction = d[k];
      out[begin + k].last_surface_point = o[k];
      out[begin + k].optical_path = path[k];
    }
  }
}

std::vector<std::pair<double, double>> hexapolar(int rings) {
  if (rings < 0) throw InvalidInput("hexapolar: rings = " + std::to_string(rings) + " < 0");
  std::vector<std::pair<double, double>> points{{0.0, 0.0}};
  for (int k = 1; k <= rings; ++k) {
    const double radius = static_cast<double>(k) / rings;
    for (int j = 0; j < 6 * k; ++j) {
      const double azimuth = 2 * std::numbers::pi * j / (6 * k);
      points.emplace_back(radius * std::cos(azimuth), radius * std::sin(azimuth));
    }
  }
  return points;
}

std::ostream& operator<<(std::ostream& os, const PupilPoint& p) {
  return os << "PupilPoint{" << p.x << ", " << p.y << ", weight=" << p.weight << "}";
}

std::vector<PupilPoint> with_unit_weights(const std::vector<std::pair<double, double>>& points) {
  std::vector<PupilPoint> out;
  out.reserve(points.size());
  for (const auto& [x, y] : points) out.push_back({x, y, 1.0});
  return out;
}

std::vector<PupilPoint> square_grid(int n) {
  if (n < 1) throw InvalidInput("square_grid: n = " + std::to_string(n) + " < 1");
  std::vector<PupilPoint> points;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // Integers until the last step: the disc test (2i + 1 − n)² + (2j + 1 − n)² ≤ n² is exact.
      const long long a = 2LL * i + 1 - n, b = 2LL * j + 1 - n;
      if (a * a + b * b > static_cast<long long>(n) * n) continue;
      points.push_back({static_cast<double>(a) / n, static_cast<double>(b) / n, 1.0});
    }
  return points;
}

std::vector<PupilPoint> gaussian_quadrature(int rings, int arms) {
  if (rings < 1) throw InvalidInput("gaussian_quadrature: rings = " + std::to_string(rings) + " < 1");
  if (arms < 1) throw InvalidInput("gaussian_quadrature: arms = " + std::to_string(arms) + " < 1");
  // Gauss–Legendre nodes of [−1, 1]: Newton on P_n from Tricomi's estimate cos(π(i − 1/4)/(n + 1/2)),
  // P_n and P_n' by the three-term recurrence; converges to a few ulps in a handful of steps.
  std::vector<PupilPoint> points;
  const int n = rings;
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(std::numbers::pi * (i - 0.25) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) <= 4 * kUnitRoundoff) break;
    }
    // Recompute P_n' at the final node for the weight 2 / ((1 − x²) P_n'(x)²).
    double p0 = 1, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1, p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1);
    const double w = 2 / ((1 - x * x) * dp * dp);
    // Map to ρ ∈ [0, 1]: ρ = (1 + x)/2, weight w/2 (the weights of [0, 1] sum to 1).
    const double rho = (1 + x) / 2, r = std::sqrt(rho);
    for (int j = 0; j < arms; ++j) {
      const double azimuth = 2 * std::numbers::pi * j / arms;
      points.push_back({r * std::cos(azimuth), r * std::sin(azimuth), w / 2 / arms});
    }
  }
  return points;
}

}  // namespace snell
