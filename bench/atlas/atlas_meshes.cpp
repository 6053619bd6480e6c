// bench/atlas/atlas_meshes.cpp — §3 of the atlas (issue 7): how much mesh a scene needs. An
// analytic glass ball against tessellate() meshes of it at tolerances 1e-1 … 1e-6 mm, flat-faceted
// and with shading normals (TessellationOptions::shading_normals), all traced by the Tracer; the
// approach of lens_bench's "lenses as meshes" and trace_bench's "analytic sphere against its
// meshes".
//
// The lens: a ball of radius R = 10 mm centred at the origin, constant index n = 1.5, in vacuum;
// its paraxial focus lies at EFL = nR / (2(n − 1)) = 15 mm from the centre. The beam: collimated
// along +z, a hexapolar pupil over 60 % of R (rings 20; --quick: 10), refracted path only.
//
// Per model, from each ray's escaped line (x, y) = (x0, y0) + (u, v)(z − R), u = dx/dz:
// - best focus z*: the plane of least RMS spot radius about the centroid, in closed form:
//   RMS²(z) = var(x0 + u t) + var(y0 + v t), t = z − R, minimal at
//   t* = −(cov(x0, u) + cov(y0, v)) / (var(u) + var(v));
//   focal error = |z*_mesh − z*_analytic| / z*_analytic (z from the ball's centre);
// - RMS-spot error = |RMS_mesh − RMS_analytic| / RMS_analytic, both on the analytic z* plane;
// - exit-direction error: the largest angle between a ray's mesh and analytic exit directions.
#include "atlas.hpp"

#include <snell/core/medium.hpp>
#include <snell/core/scene.hpp>
#include <snell/core/sequential.hpp>
#include <snell/core/solid.hpp>
#include <snell/core/trace.hpp>
#include <snell/geometry/tessellate.hpp>
#include <snell/viz/chart.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace snell::atlas {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kR = 10;          // mm
constexpr double kN = 1.5;
constexpr double kPupil = 0.6;     // beam radius / R
constexpr double kEfl = kN * kR / (2 * (kN - 1));  // from the centre
constexpr double kParaxialH = 1e-3 * kR;           // the paraxial check's ray height
constexpr double kParaxialTol = 1e-5;              // its allowed relative deviation from kEfl
constexpr std::size_t kMaxFaces = 10'000'000;  // ~1 GB of shaded mesh and BVH: a shared machine
constexpr double kFloor = 1e-17;   // where an error of exactly 0 is drawn on the log charts
const double kLevels[] = {1e-3, 1e-6, 1e-9};
const char* const kLevelName[] = {"1e-3", "1e-6", "1e-9"};

/// The exit lines of a trace, at z = R: (x0, y0), slopes (u, v), unit direction; ok = arrived.
struct ExitLine {
  bool ok = false;
  double x0 = 0, y0 = 0, u = 0, v = 0;
  Vec3d d{};
};

struct Model {
  std::string kind;               // "analytic", "flat", "shaded"
  double tolerance = 0;
  std::size_t triangles = 0;
  double build_s = 0, trace_s = 0;
  double analytic_trace_s = 0;    // the analytic sphere's, timed in the same turns
  int arrived = 0;
  double z_best = 0, rms_at_ref = 0;
  double focal_err = 0, rms_err = 0, dir_err = 0;
  std::vector<ExitLine> lines;
};

std::vector<ExitLine> exit_lines(const TraceResult& r) {
  std::vector<ExitLine> out(r.rays.size());
  for (std::size_t i = 0; i < r.rays.size(); ++i) {
    const RayRecord& rec = r.rays[i];
    if (!rec.error.empty() || rec.count == 0) continue;
    const Segment& s = r.segments[rec.first + rec.count - 1];
    if (s.how_ended != SegmentEnd::escaped || s.medium != -1 || !(s.direction.z > 0)) continue;
    ExitLine& e = out[i];
    e.ok = true;
    e.u = s.direction.x / s.direction.z;
    e.v = s.direction.y / s.direction.z;
    e.x0 = s.start.x + e.u * (kR - s.start.z);
    e.y0 = s.start.y + e.v * (kR - s.start.z);
    e.d = s.direction;
  }
  return out;
}

/// The plane of least RMS radius about the centroid (closed form), as z from the centre.
double best_focus(const std::vector<ExitLine>& lines) {
  double n = 0, mx = 0, my = 0, mu = 0, mv = 0;
  for (const ExitLine& e : lines)
    if (e.ok) n += 1, mx += e.x0, my += e.y0, mu += e.u, mv += e.v;
  mx /= n, my /= n, mu /= n, mv /= n;
  double cov = 0, var = 0;
  for (const ExitLine& e : lines)
    if (e.ok) {
      cov += (e.x0 - mx) * (e.u - mu) + (e.y0 - my) * (e.v - mv);
      var += (e.u - mu) * (e.u - mu) + (e.v - mv) * (e.v - mv);
    }
  return kR - cov / var;
}

/// RMS spot radius about the centroid on the plane z.
double rms_at(const std::vector<ExitLine>& lines, double z) {
  double n = 0, cx = 0, cy = 0;
  for (const ExitLine& e : lines)
    if (e.ok) n += 1, cx += e.x0 + e.u * (z - kR), cy += e.y0 + e.v * (z - kR);
  cx /= n, cy /= n;
  double s = 0;
  for (const ExitLine& e : lines)
    if (e.ok) {
      const double dx = e.x0 + e.u * (z - kR) - cx, dy = e.y0 + e.v * (z - kR) - cy;
      s += dx * dx + dy * dy;
    }
  return std::sqrt(s / n);
}

double angle_between(const Vec3d& a, const Vec3d& b) {
  const Vec3d c{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  return std::atan2(std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z), a.x * b.x + a.y * b.y + a.z * b.z);
}

TraceOptions refracted_one_thread() {
  TraceOptions options;
  options.fresnel_reflections = false;
  options.threads = 1;
  return options;
}

/// Builds the Tracer for `scene` (m.build_s) and traces `rays` once for the accuracy figures.
Tracer build_model(Scene scene, const std::vector<SourceRay>& rays, Model& m) {
  const auto build = Clock::now();
  Tracer tracer(std::move(scene));
  m.build_s = seconds_since(build);
  m.lines = exit_lines(tracer.trace(rays, refracted_one_thread()));
  for (const ExitLine& e : m.lines) m.arrived += e.ok;
  return tracer;
}

/// Times the tracers on `rays` (1 thread, refracted path only) taking turns, one trace each per
/// round, for at least `runs` rounds and `min_seconds`, so that a busy spell on the shared
/// machine hits all of them alike; best[i] is tracer i's best time (s).
void time_turns(const std::vector<const Tracer*>& tracers, const std::vector<SourceRay>& rays, int runs,
                double min_seconds, std::vector<double>& best) {
  const TraceOptions options = refracted_one_thread();
  best.assign(tracers.size(), 1e300);
  volatile std::size_t sink = 0;
  for (const Tracer* t : tracers) sink = sink + t->trace(rays, options).segments.size();  // warm-up
  const auto first = Clock::now();
  for (int r = 0; r < runs || seconds_since(first) < min_seconds; ++r)
    for (std::size_t i = 0; i < tracers.size(); ++i) {
      const auto start = Clock::now();
      sink = sink + tracers[i]->trace(rays, options).segments.size();
      best[i] = std::min(best[i], seconds_since(start));
    }
}

/// The 1-minute load average (/proc/loadavg), or -1.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return l;
}

/// The process's peak resident memory in MB (VmHWM in /proc/self/status), or -1.
double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024;
  return -1;
}

std::string tol_name(double t) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0e", t);
  return buf;
}

}  // namespace

AtlasSection meshes_section(const AtlasContext& ctx) {
  AtlasSection sec;
  sec.title = "§3 How much mesh a scene needs";
  const double load_start = load_average();
  const int rings = ctx.quick ? 10 : 20;
  const int runs = ctx.quick ? 3 : 7;
  const double min_seconds = ctx.quick ? 0 : 0.5;
  std::vector<double> tolerances{1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  if (ctx.quick) tolerances = {1e-1, 1e-2, 1e-3};

  const AnalyticSolid ball(SphereShape{kR});
  const Medium glass = Medium::constant(kN, "n = 1.5");
  Scene base;  // vacuum around the ball
  std::vector<SourceRay> rays;
  for (const auto& [px, py] : hexapolar(rings))
    rays.push_back({{kPupil * kR * px, kPupil * kR * py, -2 * kR}, {0, 0, 1}});

  // ---- the analytic reference ----
  Scene analytic_scene = base;
  analytic_scene.objects.push_back({"ball", glass, 0, ball});
  Model a;
  const Tracer analytic_tracer = build_model(analytic_scene, rays, a);
  a.trace_s = 1e300;
  a.kind = "analytic";
  a.z_best = best_focus(a.lines);
  a.rms_at_ref = rms_at(a.lines, a.z_best);

  // Paraxial check: meridional rays at h = ±1e-3 R cross the axis at the ball's EFL from the
  // centre (spherical aberration moves them by O((h/R)²), ~1e-7 here).
  double paraxial_z = 0;
  {
    const Tracer tracer(analytic_scene);
    TraceOptions options;
    options.fresnel_reflections = false;
    const std::vector<SourceRay> p{{{kParaxialH, 0, -2 * kR}, {0, 0, 1}}, {{-kParaxialH, 0, -2 * kR}, {0, 0, 1}}};
    const std::vector<ExitLine> l = exit_lines(tracer.trace(p, options));
    paraxial_z = l[0].ok && l[1].ok ? 0.5 * ((kR - l[0].x0 / l[0].u) + (kR - l[1].x0 / l[1].u)) : NAN;
  }
  const double paraxial_dev = std::fabs(paraxial_z - kEfl) / kEfl;
  std::printf("  analytic ball: %d of %zu rays arrived, best focus z* = %.12f mm, RMS there %.6e mm; "
              "paraxial focus %.12f mm (EFL %.6g, relative deviation %.2e)\n",
              a.arrived, rays.size(), a.z_best, a.rms_at_ref, paraxial_z, kEfl, paraxial_dev);
  std::fflush(stdout);

  // ---- the meshes ----
  std::vector<Model> models;  // flat and shaded interleaved per tolerance
  std::vector<std::pair<double, std::string>> not_built;  // over kMaxFaces
  for (double tol : tolerances) {
    std::vector<Model> pair;
    std::vector<Tracer> pair_tracers;
    for (const bool shaded : {false, true}) {
      Model m;
      TessellationOptions t;
      t.tolerance = tol;
      t.shading_normals = shaded;
      t.max_faces = kMaxFaces;
      const auto start = Clock::now();
      TriangleMesh mesh;
      try {
        mesh = tessellate(ball, t);
      } catch (const std::exception& e) {
        std::printf("  %s mesh at %s mm not built: %s\n", shaded ? "shaded" : "flat", tol_name(tol).c_str(), e.what());
        if (!shaded) not_built.push_back({tol, e.what()});
        continue;
      }
      const double tess_s = seconds_since(start);
      const std::size_t triangles = mesh.faces.size();
      Scene s = base;
      s.objects.push_back({"ball", glass, 0, std::move(mesh)});
      pair_tracers.push_back(build_model(std::move(s), rays, m));
      m.kind = shaded ? "shaded" : "flat";
      m.tolerance = tol;
      m.triangles = triangles;
      m.build_s += tess_s;
      m.z_best = m.arrived > 2 ? best_focus(m.lines) : NAN;
      m.rms_at_ref = m.arrived > 0 ? rms_at(m.lines, a.z_best) : NAN;
      m.focal_err = std::fabs(m.z_best - a.z_best) / a.z_best;
      m.rms_err = std::fabs(m.rms_at_ref - a.rms_at_ref) / a.rms_at_ref;
      for (std::size_t i = 0; i < rays.size(); ++i)
        m.dir_err = m.lines[i].ok && a.lines[i].ok ? std::max(m.dir_err, angle_between(m.lines[i].d, a.lines[i].d))
                                                   : INFINITY;
      m.lines.clear();
      pair.push_back(std::move(m));
    }
    // Time the analytic sphere and this tolerance's meshes in turns.
    std::vector<const Tracer*> turn{&analytic_tracer};
    for (const Tracer& t : pair_tracers) turn.push_back(&t);
    std::vector<double> best;
    time_turns(turn, rays, runs, min_seconds, best);
    a.trace_s = std::min(a.trace_s, best[0]);
    for (std::size_t k = 0; k < pair.size(); ++k) {
      Model& m = pair[k];
      m.trace_s = best[k + 1];
      m.analytic_trace_s = best[0];
      std::printf("  %-6s tol %s mm: %9zu triangles, build %.2f s, trace %.3f ms, %d arrived, focal err %.2e, "
                  "RMS err %.2e, max exit-direction err %.2e rad\n",
                  m.kind.c_str(), tol_name(tol).c_str(), m.triangles, m.build_s, m.trace_s * 1e3, m.arrived,
                  m.focal_err, m.rms_err, m.dir_err);
      std::fflush(stdout);
      models.push_back(std::move(m));
    }
  }
  if (a.trace_s == 1e300) {  // no mesh was built: time the analytic sphere alone
    std::vector<double> best;
    time_turns({&analytic_tracer}, rays, runs, min_seconds, best);
    a.trace_s = best[0];
  }

  // Coarsest mesh of each kind meeting each level: every ray arrived, focal and RMS-spot errors
  // both within it (meshes in increasing triangle count, so the first is the coarsest).
  auto meets = [&](const Model& m, double level) {
    return m.arrived == a.arrived && m.focal_err <= level && m.rms_err <= level;
  };
  const char* const kinds[] = {"flat", "shaded"};
  const Model* coarsest[2][3] = {};
  std::size_t largest[2] = {};
  for (int k = 0; k < 2; ++k)
    for (const Model& m : models)
      if (m.kind == kinds[k]) {
        largest[k] = std::max(largest[k], m.triangles);
        for (int l = 0; l < 3; ++l)
          if (!coarsest[k][l] && meets(m, kLevels[l])) coarsest[k][l] = &m;
      }

  // ---- CSV ----
  {
    std::ostringstream csv;
    csv << "model,tolerance (mm),triangles,build s,trace s (1 thread),rays arrived,best focus z (mm),"
           "RMS on analytic best focus (mm),focal error (relative),RMS-spot error (relative),"
           "max exit-direction error (rad)\n";
    char buf[512];
    std::snprintf(buf, sizeof buf, "analytic,,0,%.6g,%.6g,%d,%.17g,%.17g,0,0,0\n", a.build_s, a.trace_s, a.arrived,
                  a.z_best, a.rms_at_ref);
    csv << buf;
    for (const Model& m : models) {
      std::snprintf(buf, sizeof buf, "%s,%s,%zu,%.6g,%.6g,%d,%.17g,%.17g,%.6g,%.6g,%.6g\n", m.kind.c_str(),
                    tol_name(m.tolerance).c_str(), m.triangles, m.build_s, m.trace_s, m.arrived, m.z_best,
                    m.rms_at_ref, m.focal_err, m.rms_err, m.dir_err);
      csv << buf;
    }
    write_text(ctx.files / "meshes_ball.csv", csv.str());
    sec.files.push_back("atlas/meshes_ball.csv");
  }

  // ---- charts: relative error against triangles and against trace time ----
  auto make_chart = [&](bool by_time) {
    Chart c;
    c.title = by_time ? "Ball lens as meshes: relative error against trace time (1 thread)"
                      : "Ball lens as meshes: relative error against triangle count";
    c.x = {by_time ? "trace time (ms, 1 thread)" : "triangles", AxisScale::log};
    c.y = {"relative error (0 drawn at 1e-17)", AxisScale::log};
    double xlo = 1e300, xhi = 0;
    for (int k = 0; k < 2; ++k)
      for (int q = 0; q < 2; ++q) {
        ChartSeries& s = c.series.emplace_back();
        s.name = std::string(k ? "shading normals" : "flat facets") + (q ? ": RMS-spot error" : ": focal error");
        for (const Model& m : models)
          if (m.kind == kinds[k] && m.arrived > 0) {
            const double x = by_time ? m.trace_s * 1e3 : double(m.triangles);
            const double y = std::isfinite(q ? m.rms_err : m.focal_err) ? std::max(q ? m.rms_err : m.focal_err, kFloor) : 1;
            s.points.emplace_back(x, y);
            xlo = std::min(xlo, x), xhi = std::max(xhi, x);
          }
        if (q == 1)  // the coarsest meshes meeting each level, on the kind's RMS-spot series
          for (int l = 0; l < 3; ++l)
            if (const Model* m = coarsest[k][l])
              s.markers.push_back({std::string(kinds[k]) + ": coarsest meeting " + kLevelName[l],
                                   by_time ? m->trace_s * 1e3 : double(m->triangles),
                                   std::max({m->rms_err, m->focal_err, kFloor}), ChartMarker::Kind::point});
        if (s.points.empty()) c.series.pop_back();
      }
    if (by_time) {
      ChartSeries& s = c.series.emplace_back();
      s.name = "analytic sphere (error 0, drawn on the 1e-9 line)";
      s.points = {{a.trace_s * 1e3, kLevels[2]}};
      s.style = SeriesStyle::points;
      s.markers.push_back({"analytic sphere's trace time", a.trace_s * 1e3, 0, ChartMarker::Kind::vertical_line});
      xlo = std::min(xlo, a.trace_s * 1e3);
    }
    for (int l = 0; l < 3 && xhi > 0; ++l) {
      ChartSeries& s = c.series.emplace_back();
      s.name = std::string("level ") + kLevelName[l];
      s.style = SeriesStyle::line;
      s.points = {{xlo, kLevels[l]}, {xhi, kLevels[l]}};
    }
    return c;
  };
  for (const bool by_time : {false, true}) {
    const Chart c = make_chart(by_time);
    const std::string stem = by_time ? "meshes_error_time" : "meshes_error_triangles";
    write_chart_csv(c, (ctx.files / (stem + ".csv")).string());
    sec.files.push_back("atlas/" + stem + ".csv");
    if (ctx.png) {
      write_chart_png(c, (ctx.files / (stem + ".png")).string(), 900, 600);
      sec.files.push_back("atlas/" + stem + ".png");
    }
  }

  // ---- checks ----
  auto check = [&](bool ok, const std::string& line) {
    std::printf("  check %s: %s\n", ok ? "ok" : "FAILED", line.c_str());
    if (!ok) sec.failed_checks.push_back(line);
  };
  {
    char line[256];
    std::snprintf(line, sizeof line, "analytic ball: paraxial focus %.12f mm against EFL nR/(2(n-1)) = %g mm, "
                  "relative deviation %.2e (tolerance %g)", paraxial_z, kEfl, paraxial_dev, kParaxialTol);
    check(paraxial_dev <= kParaxialTol, line);
    std::snprintf(line, sizeof line, "analytic ball: %d of %zu rays arrived", a.arrived, rays.size());
    check(a.arrived == int(rays.size()), line);
  }
  int compared = 0, shaded_better_rms = 0, shaded_better_dir = 0, shaded_better_focal = 0;
  for (std::size_t i = 0; i + 1 < models.size(); ++i)
    if (models[i].kind == "flat" && models[i + 1].kind == "shaded" && models[i].tolerance == models[i + 1].tolerance) {
      const Model &f = models[i], &s = models[i + 1];
      ++compared;
      shaded_better_rms += s.rms_err < f.rms_err;
      shaded_better_dir += s.dir_err < f.dir_err;
      shaded_better_focal += s.focal_err < f.focal_err;
      char line[256];
      std::snprintf(line, sizeof line, "tolerance %s mm: shaded below flat in RMS-spot error (%.2e < %.2e) and in "
                    "exit-direction error (%.2e < %.2e rad)", tol_name(f.tolerance).c_str(), s.rms_err, f.rms_err,
                    s.dir_err, f.dir_err);
      check(s.rms_err < f.rms_err && s.dir_err < f.dir_err && s.arrived == a.arrived, line);
    }
  check(compared + int(not_built.size()) == int(tolerances.size()) && compared >= 3,
        "every tolerance meshed in both kinds or refused for more than " + std::to_string(kMaxFaces) +
            " faces (" + std::to_string(compared) + " meshed, " + std::to_string(not_built.size()) + " refused, of " +
            std::to_string(tolerances.size()) + ")");

  const double load_end = load_average(), peak_mb = peak_rss_mb();

  // ---- Markdown ----
  std::ostringstream md;
  md << "## §3 How much mesh a scene needs\n\n"
     << "A ball lens — `SphereShape`, R = " << kR << " mm, constant n = " << kN << ", in vacuum, "
     << "centred at the origin — traced by the non-sequential `Tracer` (refracted path only, one "
     << "thread) as the analytic solid (the reference) and as `tessellate()` meshes at tolerances ";
  for (std::size_t i = 0; i < tolerances.size(); ++i) md << (i ? ", " : "") << tol_name(tolerances[i]);
  md << " mm, each **flat-faceted** and with **shading normals** "
     << "(`TessellationOptions::shading_normals`: the true surface's normal at each face corner, "
     << "interpolated by the Tracer; docs/MESHES.md). The beam: collimated along +z, a hexapolar pupil "
     << "of " << rings << " rings (" << rays.size() << " rays) over " << int(kPupil * 100) << " % of R.\n\n"
     << "- **Best focus** z\\*: each ray's exit line, (x, y) = (x₀, y₀) + (u, v)(z − R) with u = dx/dz, "
     << "gives the RMS spot radius about the centroid on any plane in closed form, "
     << "RMS²(z) = var(x₀ + u t) + var(y₀ + v t), t = z − R, least at t\\* = −(cov(x₀, u) + cov(y₀, v)) / "
     << "(var(u) + var(v)). **Focal error** = |z\\*_mesh − z\\*_analytic| / z\\*_analytic (z from the "
     << "ball's centre).\n"
     << "- **RMS-spot error** = |RMS_mesh − RMS_analytic| / RMS_analytic, both on the analytic z\\* plane.\n"
     << "- **Exit-direction error**: the largest angle over the rays between the mesh's and the "
     << "analytic exit direction (rad; not part of the levels).\n"
     << "- A mesh **meets** a level when every ray arrived and its focal and RMS-spot errors are both "
     << "within it; the coarsest is the first of increasing triangle count that does.\n"
     << "- **Build** is tessellate() plus the Tracer's construction (BVH); **trace** is the best of "
     << runs << " or more runs"
     << (min_seconds > 0 ? " totalling ≥ " + format_g(min_seconds) + " s" : std::string())
     << " (steady clock, one thread), the analytic sphere and a tolerance's two meshes taking turns "
     << "run by run, so that a busy spell hits them alike; *× analytic time* is against the analytic "
     << "sphere's time from the same turns (its own row: the best over all of them). The machine's 1-minute load average was "
     << format_g(load_start, 3) << " when the section started and " << format_g(load_end, 3)
     << " when it ended (2 cores, shared: times are the best of many runs, but a loaded machine "
     << "still slows them); the process's peak resident memory was " << format_g(peak_mb, 3) << " MB.\n\n"
     << "Analytic reference: best focus z\\* = " << format_g(a.z_best, 12) << " mm, RMS spot there "
     << format_g(a.rms_at_ref, 6) << " mm, trace " << format_g(a.trace_s * 1e3, 3) << " ms. Its paraxial "
     << "focus (meridional rays at h = ±" << format_g(kParaxialH) << " mm, axis crossing) lies at "
     << format_g(paraxial_z, 12) << " mm from the centre against the closed form EFL = nR / (2(n − 1)) = "
     << format_g(kEfl) << " mm: relative deviation " << format_g(paraxial_dev, 2) << " (check: ≤ "
     << format_g(kParaxialTol) << "; spherical aberration at that height is O((h/R)²)).\n\n";
  md << "![Relative error against triangle count](atlas/meshes_error_triangles.png)\n\n"
     << "*Chart* (`atlas/meshes_error_triangles.png`, data in `meshes_error_triangles.csv`): focal and "
     << "RMS-spot error against triangles, flat and shaded; the 1e-3, 1e-6 and 1e-9 levels as flat "
     << "lines; crosses on the coarsest mesh of each kind meeting each level (on its RMS-spot series, "
     << "at the larger of its two errors).\n\n"
     << "![Relative error against trace time](atlas/meshes_error_time.png)\n\n"
     << "*Chart* (`atlas/meshes_error_time.png`, data in `meshes_error_time.csv`): the same against "
     << "trace time; the dashed line is the analytic sphere's trace time.\n\n";
  md << md_row({"model", "tolerance (mm)", "triangles", "build s", "trace ms", "× analytic time", "rays arrived",
                "focal error", "RMS-spot error", "max exit-direction error (rad)"})
     << md_row({"---", "---", "---", "---", "---", "---", "---", "---", "---", "---"})
     << md_row({"analytic sphere", "", "0", format_g(a.build_s, 2), format_g(a.trace_s * 1e3, 3), "1",
                std::to_string(a.arrived), "0", "0", "0"});
  for (const Model& m : models)
    md << md_row({m.kind == "flat" ? "flat facets" : "shading normals", tol_name(m.tolerance),
                  std::to_string(m.triangles), format_g(m.build_s, 2), format_g(m.trace_s * 1e3, 3),
                  format_g(m.trace_s / m.analytic_trace_s, 3), std::to_string(m.arrived), format_g(m.focal_err, 2),
                  format_g(m.rms_err, 2), format_g(m.dir_err, 2)});
  for (const auto& [tol, why] : not_built)
    md << "\nNot built at " << tol_name(tol) << " mm (over the section's cap of " << kMaxFaces
       << " faces, set for this shared machine's memory and the run's time — memory grows with the "
       << "faces, and the largest meshes built here already took the peak above): `" << why << "`\n";
  md << "\n**Coarsest mesh meeting each level** (focal and RMS-spot error both within it):\n\n"
     << md_row({"kind", "1e-3", "1e-6", "1e-9"}) << md_row({"---", "---", "---", "---"});
  for (int k = 0; k < 2; ++k) {
    std::vector<std::string> row{k ? "shading normals" : "flat facets"};
    for (int l = 0; l < 3; ++l) {
      const Model* m = coarsest[k][l];
      row.push_back(m ? std::to_string(m->triangles) + " triangles (tolerance " + tol_name(m->tolerance) + " mm)"
                      : "none up to " + std::to_string(largest[k]) + " triangles");
    }
    md << md_row(row);
  }
  {
    // The shaded series' slope over its last two tolerances, to say where the levels not met lie.
    std::vector<const Model*> sh;
    for (const Model& m : models)
      if (m.kind == "shaded") sh.push_back(&m);
    if (sh.size() >= 2 && !not_built.empty()) {
      const Model &p = *sh[sh.size() - 2], &q = *sh.back();
      const double worst_p = std::max(p.rms_err, p.focal_err), worst_q = std::max(q.rms_err, q.focal_err);
      const double per_decade = worst_q / worst_p;
      md << "\nWith shading normals the larger of the two errors fell ×" << format_g(per_decade, 2)
         << " per decade of tolerance over the last two built (" << tol_name(p.tolerance) << " → "
         << tol_name(q.tolerance) << " mm), triangles ×" << format_g(double(q.triangles) / double(p.triangles), 3)
         << ". Extrapolated, not measured: the refused " << tol_name(not_built.front().first)
         << " mm mesh would give about " << format_g(worst_q * per_decade, 2) << ".\n";
    }
  }
  md << "\nShading normals gave the smaller RMS-spot error at " << shaded_better_rms << " of " << compared
     << " tolerances, the smaller exit-direction error at " << shaded_better_dir << ", and the smaller "
     << "focal error at " << shaded_better_focal << ".\n";
  sec.markdown = md.str();
  return sec;
}

}  // namespace snell::atlas
