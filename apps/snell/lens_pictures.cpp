// The pictures of `snell lens` (lens_pictures.hpp): spot diagrams and the layout through the
// non-sequential tracer.
#include "lens_pictures.hpp"

#include <snell/core/error.hpp>
#include <snell/core/trace.hpp>
#include <snell/viz.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace snell::cli {
namespace {

constexpr int kLayoutRays = 11;  // per field, across the entrance pupil

std::string field_label(const Field& field) {
  char buf[48];
  if (field.kind == Field::Kind::angle) std::snprintf(buf, sizeof buf, "field %g deg", field.value);
  else std::snprintf(buf, sizeof buf, "object height %g mm", field.value);
  return buf;
}

// The spot of one field as spot() traces it (the beam's rays through the pupil points, onto its
// paraxial image plane), each point relative to the chief ray's; the circle is the RMS radius about
// the chief ray. A lost chief ray: about the centroid instead (the label says so).
SpotField spot_points(const LensFile& file, const Beam& beam, const std::vector<PupilPoint>& pupil,
                      const SpotFigures& figures) {
  std::vector<Vec3d> origins, directions;
  for (const PupilPoint& p : pupil)
    if (const auto l = beam.ray(p.x, p.y)) origins.push_back(l->origin), directions.push_back(l->direction);
  std::vector<RealRay> rays;
  trace_real_rays(file.lens, beam.wavelength_um(), origins, directions, beam.z_image(), rays);
  SpotField f{field_label(beam.field()), {}, figures.rms_chief};
  double cx = figures.chief_x, cy = figures.chief_y;
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    cx = figures.centroid_x, cy = figures.centroid_y;
    f.rms = figures.rms_centroid;
    f.label += " (about the centroid)";
  }
  for (const RealRay& ray : rays)
    if (ray.fate == RayFate::arrived) f.points.emplace_back(ray.point.x - cx, ray.point.y - cy);
  return f;
}

// The lens as solids, a fan of kLayoutRays rays per field across the pupil (in the y-z plane, the
// beam's own rays: through the paraxial entrance pupil, or aimed), traced by the non-sequential
// tracer on the refracted path only. Rays that the sequential trace vignettes (or loses otherwise)
// are left out, as spot() leaves them out: the solids have no barrel, so they would glance off an
// element's edge. Each ray starts before every element (or at a finite object nearer than that)
// and is cut at the paraxial image plane; the optical axis and the image plane are drawn as lines.
void write_layout(const LensFile& file, const std::vector<Beam>& beams, const std::string& png) {
  Scene scene;
  scene.ambient = file.lens.object_medium;
  scene.objects = lens_solids(file);
  const double epd = file.entrance_pupil_diameter;
  const double z_image = beams.front().z_image();
  double z_pupil = beams.front().paraxial().pupils.z_entrance;
  if (!std::isfinite(z_pupil)) z_pupil = 0;
  // Start every ray in the object medium before every element (a front surface's sag is < epd).
  double z_start = std::min(z_pupil, 0.0) - std::max(0.15 * std::abs(z_image), epd);
  if (std::isfinite(file.lens.object_distance)) z_start = std::max(z_start, -file.lens.object_distance);
  std::vector<SourceRay> rays;
  double h = epd / 2;  // half the image plane's line: the semi-diameters and the rays' heights
  for (const SequentialSurface& s : file.lens.surfaces) h = std::max(h, s.semi_diameter);
  for (const Beam& beam : beams) {
    for (int i = 0; i < kLayoutRays; ++i) {
      const double py = (2.0 * i - (kLayoutRays - 1)) / (kLayoutRays - 1);
      const auto l = beam.ray(0, py);
      if (!l) continue;
      const RealRay r = trace_real_ray(file.lens, beam.wavelength_um(), l->origin, l->direction, z_image);
      if (r.fate != RayFate::arrived) continue;
      h = std::max(h, std::abs(r.point.y));
      const Vec3d start = l->origin + l->direction * ((z_start - l->origin.z) / l->direction.z);
      h = std::max(h, std::abs(start.y));
      rays.push_back({start, l->direction, beam.wavelength_um(), 1});
    }
  }
  const Tracer tracer(scene);
  TraceOptions options;
  options.fresnel_reflections = false;
  options.escape_length = 2 * (std::abs(z_image) + std::abs(z_start));  // past the image plane
  const TraceResult result = tracer.trace(rays, options);
  RayFan fan = ray_fan_from_trace(tracer.scene(), result);
  for (RayPolyline& ray : fan.rays) {
    for (std::size_t i = 1; i < ray.points.size(); ++i) {
      const Vec3d p = ray.points[i - 1], q = ray.points[i];
      if (p.z < z_image && q.z > z_image) {
        const double t = (z_image - p.z) / (q.z - p.z);
        ray.points[i] = p + (q - p) * t;
        ray.points.resize(i + 1);
        break;
      }
    }
  }
  fan.interfaces.push_back({{0, 0, z_start}, {0, 0, z_image}});           // the optical axis
  fan.interfaces.push_back({{0, -1.1 * h, z_image}, {0, 1.1 * h, z_image}});  // the image plane
  ViewOptions view;
  view.plane = SectionPlane::yz;
  view.section_offset = 0;
  view.width = 800;
  view.height = 1200;
  write_ray_fan_png(fan, png, view);
}
}  // namespace

bool layout_rendering_available() { return offscreen_rendering_available(); }

std::string write_lens_pictures(const LensFile& file, const std::vector<Beam>& beams,
                                const std::vector<PupilPoint>& pupil,
                                const std::vector<SpotFigures>& figures, const std::string& spot_png,
                                const std::string& layout_png) {
  try {
    if (!spot_png.empty()) {
      std::vector<SpotField> spots;
      for (std::size_t k = 0; k < beams.size() && k < figures.size(); ++k)
        spots.push_back(spot_points(file, beams[k], pupil, figures[k]));
      write_spot_diagram_png(spots, spot_png);
    }
    if (!layout_png.empty() && !beams.empty()) write_layout(file, beams, layout_png);
  } catch (const InvalidInput& e) {  // an unwritable file, a lens the solids cannot model
    return e.what();
  } catch (const std::runtime_error& e) {  // no display after all
    return std::string("--layout: ") + e.what();
  }
  return {};
}

}  // namespace snell::cli
