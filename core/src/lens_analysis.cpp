// Lens analyses on top of the sequential model and its beams (lens_analysis.hpp; docs/LENSES.md,
// "Analyses").
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>

namespace snell {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What a ray that cannot be aimed (Beam::ray gave nullopt) counts as: lost before surface 1.
RealRay not_aimed() {
  RealRay r;
  r.fate = RayFate::missed_surface;
  return r;
}

/// A ray's final line (a point on it and its unit direction, after the last surface) and the
/// optical path to that point from the beam's reference wavefront (LaunchedRay::path).
struct PathRay {
  RayFate fate = RayFate::arrived;
  Vec3d point;      ///< on the last surface (absolute z)
  Vec3d direction;  ///< unit
  double optical_path = 0;
};

PathRay trace_path(const SequentialLens& lens, const Beam& beam, double n_object, double px,
                   double py) {
  const std::optional<LaunchedRay> launch = beam.ray(px, py);
  if (!launch) return {RayFate::missed_surface, {}, {}, 0};  // cannot be aimed: lost
  const RealRay r = trace_real_ray(lens, beam.wavelength_um(), launch->origin, launch->direction, 0);
  return {r.fate, r.last_surface_point, r.direction, n_object * launch->path + r.optical_path};
}

/// The rays of a beam (or several) as lines on a reference plane: intercept (x, y) and slopes
/// (dx/dz, dy/dz), weight pupil × beam.
struct Line {
  double x, y, a, b, w;
};

/// Every beam's rays in one batched trace each, to the plane z_ref: trace_real_rays's results, in
/// pupil order, beam after beam; rays that cannot be aimed are `missed_surface`.
std::vector<RealRay> trace_beam(const SequentialLens& lens, const Beam& beam,
                                const std::vector<PupilPoint>& pupil, double z_ref) {
  std::vector<Vec3d> origins, directions;
  std::vector<std::size_t> launched;  // pupil index of each traced ray
  origins.reserve(pupil.size()), directions.reserve(pupil.size()), launched.reserve(pupil.size());
  for (std::size_t i = 0; i < pupil.size(); ++i) {
    const std::optional<LaunchedRay> l = beam.ray(pupil[i].x, pupil[i].y);
    if (!l) continue;
    origins.push_back(l->origin), directions.push_back(l->direction), launched.push_back(i);
  }
  std::vector<RealRay> traced;
  trace_real_rays(lens, beam.wavelength_um(), origins, directions, z_ref, traced);
  std::vector<RealRay> out(pupil.size(), not_aimed());
  for (std::size_t k = 0; k < launched.size(); ++k) out[launched[k]] = traced[k];
  return out;
}

std::vector<Line> beam_lines(const SequentialLens& lens, std::span<const Beam> beams,
                             const std::vector<PupilPoint>& pupil, double z_ref) {
  std::vector<Line> lines;
  lines.reserve(pupil.size() * beams.size());
  for (const Beam& beam : beams) {
    const std::vector<RealRay> rays = trace_beam(lens, beam, pupil, z_ref);
    for (std::size_t i = 0; i < pupil.size(); ++i) {
      const RealRay& ray = rays[i];
      if (ray.fate != RayFate::arrived) continue;
      lines.push_back({ray.point.x, ray.point.y, ray.direction.x / ray.direction.z,
                       ray.direction.y / ray.direction.z, pupil[i].weight * beam.weight()});
    }
  }
  return lines;
}

void require_beams(std::span<const Beam> beams, const char* who) {
  if (beams.empty()) throw InvalidInput(std::string(who) + ": no beams (the first is the primary)");
}

/// Weighted RMS radius about the centroid of the lines' intercepts on the plane z_ref + s.
double rms_about_centroid(const std::vector<Line>& lines, double s) {
  double total = 0, cx = 0, cy = 0;
  for (const Line& l : lines) {
    total += l.w;
    cx += l.w * (l.x + s * l.a);
    cy += l.w * (l.y + s * l.b);
  }
  if (lines.empty() || !(total > 0)) return kNaN;
  cx /= total, cy /= total;
  double sum = 0;
  for (const Line& l : lines) {
    const double dx = l.x + s * l.a - cx, dy = l.y + s * l.b - cy;
    sum += l.w * (dx * dx + dy * dy);
  }
  return std::sqrt(sum / total);
}

}  // namespace

SpotFigures spot(const SequentialLens& lens, std::span<const Beam> beams,
                 const std::vector<PupilPoint>& pupil, double z_plane) {
  require_beams(beams, "spot");
  struct Arrival {
    Vec3d point;
    double weight;
  };
  std::vector<Arrival> hits;
  SpotFigures f;
  bool chief_found = false, centre_sampled = false;
  Vec3d chief;
  for (std::size_t b = 0; b < beams.size(); ++b) {
    const std::vector<RealRay> rays = trace_beam(lens, beams[b], pupil, z_plane);
    for (std::size_t i = 0; i < pupil.size(); ++i) {
      const PupilPoint& pp = pupil[i];
      const bool centre = b == 0 && pp.x == 0 && pp.y == 0;
      centre_sampled = centre_sampled || centre;
      if (rays[i].fate != RayFate::arrived) continue;
      hits.push_back({rays[i].point, pp.weight * beams[b].weight()});
      if (centre) chief = rays[i].point, chief_found = true;
    }
  }
  if (!centre_sampled) {
    const std::optional<LaunchedRay> l = beams[0].ray(0, 0);
    const RealRay ray = l ? trace_real_ray(lens, beams[0].wavelength_um(), l->origin, l->direction, z_plane)
                          : not_aimed();
    if (ray.fate == RayFate::arrived) chief = ray.point, chief_found = true;
  }
  f.rays = static_cast<int>(hits.size());
  double total = 0;
  for (const Arrival& h : hits) total += h.weight;
  f.chief_x = chief_found ? chief.x : kNaN;
  f.chief_y = chief_found ? chief.y : kNaN;
  if (hits.empty() || !(total > 0)) {
    f.centroid_x = f.centroid_y = f.rms_centroid = f.max_centroid = kNaN;
    f.rms_chief = f.max_chief = kNaN;
    return f;
  }
  double cx = 0, cy = 0;
  for (const Arrival& h : hits) cx += h.weight * h.point.x, cy += h.weight * h.point.y;
  cx /= total, cy /= total;
  f.centroid_x = cx, f.centroid_y = cy;
  double s_centroid = 0, s_chief = 0;
  for (const Arrival& h : hits) {
    const double dc = std::hypot(h.point.x - cx, h.point.y - cy);
    const double dh = std::hypot(h.point.x - chief.x, h.point.y - chief.y);
    s_centroid += h.weight * dc * dc, s_chief += h.weight * dh * dh;
    if (h.weight > 0) {
      f.max_centroid = std::max(f.max_centroid, dc);
      f.max_chief = std::max(f.max_chief, dh);
    }
  }
  f.rms_centroid = std::sqrt(s_centroid / total);
  f.rms_chief = chief_found ? std::sqrt(s_chief / total) : kNaN;
  if (!chief_found) f.max_chief = kNaN;
  return f;
}

std::vector<FocusSample> through_focus(const SequentialLens& lens, std::span<const Beam> beams,
                                       const std::vector<PupilPoint>& pupil, double z_from,
                                       double z_to, int steps) {
  require_beams(beams, "through_focus");
  if (steps < 1) throw InvalidInput("through_focus: steps = " + std::to_string(steps) + " < 1");
  const std::vector<Line> lines = beam_lines(lens, beams, pupil, z_from);
  std::vector<FocusSample> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int i = 0; i <= steps; ++i) {
    const double s = i == steps ? z_to - z_from : (z_to - z_from) * i / steps;
    out.push_back({z_from + s, rms_about_centroid(lines, s), static_cast<int>(lines.size())});
  }
  return out;
}

BestFocus best_focus(const SequentialLens& lens, std::span<const Beam> beams,
                     const std::vector<PupilPoint>& pupil) {
  require_beams(beams, "best_focus");
  const double z_ref = beams[0].z_image();
  const std::vector<Line> lines = beam_lines(lens, beams, pupil, z_ref);
  BestFocus b;
  b.z = z_ref;
  b.rays = static_cast<int>(lines.size());
  double total = 0, mx = 0, my = 0, ma = 0, mb = 0;
  for (const Line& l : lines) {
    total += l.w;
    mx += l.w * l.x, my += l.w * l.y, ma += l.w * l.a, mb += l.w * l.b;
  }
  if (lines.empty() || !(total > 0)) {
    b.rms = kNaN, b.converged = false;
    return b;
  }
  mx /= total, my /= total, ma /= total, mb /= total;
  // RMS²(s) = P + 2 Q s + R s² with Q = Σw δp·δa / Σw, R = Σw |δa|² / Σw (deviations from the
  // weighted means): least at s* = −Q/R.
  double Q = 0, R = 0;
  for (const Line& l : lines) {
    const double dx = l.x - mx, dy = l.y - my, da = l.a - ma, db = l.b - mb;
    Q += l.w * (dx * da + dy * db);
    R += l.w * (da * da + db * db);
  }
  Q /= total, R /= total;
  b.curvature = R;
  if (!(R > 0)) {
    b.converged = false;
    b.rms = rms_about_centroid(lines, 0);
    return b;
  }
  const double s = -Q / R;
  b.z = z_ref + s;
  b.rms = rms_about_centroid(lines, s);  // a sum of squares at s*, not P − Q²/R
  return b;
}

TransverseRayFan transverse_ray_fan(const SequentialLens& lens, const Beam& beam, double z_plane,
                                    int n_points) {
  if (n_points < 2)
    throw InvalidInput("transverse_ray_fan: n_points = " + std::to_string(n_points) + " < 2");
  const auto trace = [&](double px, double py) {
    const std::optional<LaunchedRay> l = beam.ray(px, py);
    if (!l) return not_aimed();
    return trace_real_ray(lens, beam.wavelength_um(), l->origin, l->direction, z_plane);
  };
  TransverseRayFan fan;
  const RealRay chief = trace(0, 0);
  fan.chief_arrived = chief.fate == RayFate::arrived;
  fan.chief = fan.chief_arrived ? chief.point : Vec3d{kNaN, kNaN, kNaN};
  const auto point = [&](double px, double py, double p) {
    const RealRay ray = trace(px, py);
    FanPoint f;
    f.pupil = p;
    f.arrived = ray.fate == RayFate::arrived;
    f.ex = f.arrived ? ray.point.x - fan.chief.x : kNaN;
    f.ey = f.arrived ? ray.point.y - fan.chief.y : kNaN;
    return f;
  };
  const int m = n_points - 1;
  for (int i = 0; i < n_points; ++i) {
    const double p = static_cast<double>(2 * i - m) / m;  // exact numerator: antisymmetric
    fan.tangential.push_back(point(0, p, p));
    fan.sagittal.push_back(point(p, 0, p));
  }
  return fan;
}

std::vector<ChromaticFocus> chromatic_focal_shift(const SequentialLens& lens,
                                                  const std::vector<double>& wavelengths_um) {
  if (wavelengths_um.empty())
    throw InvalidInput("chromatic_focal_shift: no wavelengths (the first is the primary)");
  std::vector<ChromaticFocus> out;
  out.reserve(wavelengths_um.size());
  for (double w : wavelengths_um) out.push_back({w, paraxial(lens, w).z_image, 0});
  for (ChromaticFocus& c : out) c.shift = c.z_image - out.front().z_image;
  return out;
}

WavefrontFigures wavefront_error(const SequentialLens& lens, const Beam& beam,
                                 const std::vector<PupilPoint>& pupil,
                                 const WavefrontOptions& options) {
  const ParaxialSystem& sys = beam.paraxial();
  const double z_exit = sys.pupils.z_exit;
  if (!std::isfinite(z_exit))
    throw InvalidInput("wavefront_error: the exit pupil is at infinity (telecentric in image "
                       "space), the reference sphere would be a plane");
  const double z_image = options.z_image.value_or(beam.z_image());
  const double n_object = lens.object_medium.index(beam.wavelength_um());
  const double n_image = lens.surfaces.back().medium_after.index(beam.wavelength_um());
  const double wave_mm = beam.wavelength_um() * 1e-3;

  // The chief ray fixes the reference sphere: centre I on the image plane, through E on the
  // exit-pupil plane.
  const PathRay chief = trace_path(lens, beam, n_object, 0, 0);
  if (chief.fate != RayFate::arrived)
    throw InvalidInput("wavefront_error: the chief ray does not reach the image");
  const Vec3d& cd = chief.direction;
  const Vec3d I = chief.point + ((z_image - chief.point.z) / cd.z) * cd;
  const Vec3d E = chief.point + ((z_exit - chief.point.z) / cd.z) * cd;
  const Vec3d EI = E - I;
  const double radius = norm(EI);

  // Optical path from the reference wavefront to the ray's intersection with the sphere on E's
  // side; NaN when the line misses the sphere.
  const auto opl = [&](const PathRay& r) {
    // |q − I + s d|² = R²: s² + 2 b s + c = 0 with c = |q − I|² − |E − I|² written as
    // (q − E)·(q − I + E − I), which does not cancel when q is near E.
    const Vec3d qI = r.point - I;
    const double b = dot(qI, r.direction), c = dot(r.point - E, qI + EI);
    const double disc = b * b - c;
    if (disc < 0) return kNaN;
    const double q1 = -b - std::copysign(std::sqrt(disc), b);
    double s = q1;
    if (q1 != 0) {
      const double s2 = c / q1;
      const auto side = [&](double t) { return dot(qI + t * r.direction, EI); };
      if (side(s2) > side(s)) s = s2;
    }
    return r.optical_path + n_image * s;
  };
  const double opl_chief = opl(chief);

  WavefrontFigures w;
  w.reference_centre = I;
  w.reference_radius = radius;
  w.samples.reserve(pupil.size());
  double total = 0, mx = 0, my = 0, mw = 0;
  for (const PupilPoint& pp : pupil) {
    const PathRay r = trace_path(lens, beam, n_object, pp.x, pp.y);
    OpdSample s{pp, kNaN, false};
    if (r.fate == RayFate::arrived) {
      const double v = opl(r);
      if (std::isfinite(v)) {
        s.opd_waves = (v - opl_chief) / wave_mm;
        s.arrived = true;
        total += pp.weight;
        mx += pp.weight * pp.x, my += pp.weight * pp.y, mw += pp.weight * s.opd_waves;
        ++w.rays;
      }
    }
    w.samples.push_back(s);
  }
  if (w.rays == 0 || !(total > 0)) {
    w.rms_waves = w.peak_to_valley_waves = w.piston_waves = kNaN;
    return w;
  }
  mx /= total, my /= total, mw /= total;
  // Weighted least squares W ≈ a + tx Px + ty Py, in coordinates centred on the weighted means.
  double tx = 0, ty = 0;
  if (options.remove_tilt) {
    double sxx = 0, sxy = 0, syy = 0, sxw = 0, syw = 0;
    for (const OpdSample& s : w.samples) {
      if (!s.arrived) continue;
      const double dx = s.pupil.x - mx, dy = s.pupil.y - my, dw = s.opd_waves - mw, g = s.pupil.weight;
      sxx += g * dx * dx, sxy += g * dx * dy, syy += g * dy * dy;
      sxw += g * dx * dw, syw += g * dy * dw;
    }
    const double det = sxx * syy - sxy * sxy;
    if (det > 0) {
      tx = (syy * sxw - sxy * syw) / det;
      ty = (sxx * syw - sxy * sxw) / det;
    } else if (sxx > 0) {  // the samples span one direction only (a fan): remove what they span
      tx = sxw / sxx;
    } else if (syy > 0) {
      ty = syw / syy;
    }
  }
  w.tilt_x_waves = tx, w.tilt_y_waves = ty;
  w.piston_waves = mw - tx * mx - ty * my;
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const OpdSample& s : w.samples) {
    if (!s.arrived) continue;
    const double e = s.opd_waves - mw - tx * (s.pupil.x - mx) - ty * (s.pupil.y - my);
    sum += s.pupil.weight * e * e;
    if (s.pupil.weight > 0) lo = std::min(lo, e), hi = std::max(hi, e);
  }
  w.rms_waves = std::sqrt(sum / total);
  w.peak_to_valley_waves = hi >= lo ? hi - lo : 0;
  return w;
}

std::ostream& operator<<(std::ostream& os, const SpotFigures& s) {
  return os << "SpotFigures{rays=" << s.rays << ", centroid=(" << s.centroid_x << ", "
            << s.centroid_y << "), chief=(" << s.chief_x << ", " << s.chief_y
            << "), rms_centroid=" << s.rms_centroid << ", max_centroid=" << s.max_centroid
            << ", rms_chief=" << s.rms_chief << ", max_chief=" << s.max_chief << "}";
}

std::ostream& operator<<(std::ostream& os, const FocusSample& s) {
  return os << "FocusSample{z=" << s.z << ", rms=" << s.rms << ", rays=" << s.rays << "}";
}

std::ostream& operator<<(std::ostream& os, const BestFocus& b) {
  return os << "BestFocus{z=" << b.z << ", rms=" << b.rms << ", rays=" << b.rays
            << ", curvature=" << b.curvature << ", converged=" << b.converged << "}";
}

std::ostream& operator<<(std::ostream& os, const FanPoint& p) {
  return os << "FanPoint{pupil=" << p.pupil << ", ex=" << p.ex << ", ey=" << p.ey
            << ", arrived=" << p.arrived << "}";
}

std::ostream& operator<<(std::ostream& os, const ChromaticFocus& c) {
  return os << "ChromaticFocus{wavelength_um=" << c.wavelength_um << ", z_image=" << c.z_image
            << ", shift=" << c.shift << "}";
}

std::ostream& operator<<(std::ostream& os, const WavefrontFigures& w) {
  return os << "WavefrontFigures{rays=" << w.rays << ", rms_waves=" << w.rms_waves
            << ", peak_to_valley_waves=" << w.peak_to_valley_waves
            << ", piston_waves=" << w.piston_waves << ", tilt=(" << w.tilt_x_waves << ", "
            << w.tilt_y_waves << "), reference_centre=(" << w.reference_centre.x << ", "
            << w.reference_centre.y << ", " << w.reference_centre.z
            << "), reference_radius=" << w.reference_radius << "}";
}

}  // namespace snell
