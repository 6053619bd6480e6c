// lens_bench — sequential lenses (issue 5): real-ray throughput through a Cooke triplet (§7), and
// the same lenses as meshes traced by the non-sequential tracer (§5).
//
//   lens_bench [--quick] [--rays N] [--rings N] [--data DIR] [--triplet FILE] [--csv FILE]
//              [--charts PREFIX] [--no-meshes]   (part 1 only)
//
// 1. Throughput. An on-axis collimated beam (hexapolar pupil, about N rays, default 10⁶;
//    --quick: 10⁴) through the triplet's 6 surfaces by trace_real_ray(), with 1 and 2 threads
//    (TBB parallel_for over rays, each ray's result stored at its index, so the run is
//    deterministic and the two runs are compared bit for bit). Figures are ray–surface
//    intersections per second (surfaces each ray reached, summed, over the best wall time of 3
//    runs). Ratios: against batoid's figures stated in issue 5 (12.5 M/s on 1 thread, 21.7 M/s on 2,
//    measured by the author on this machine — batoid is NOT run here), and against a
//    textbook loop in this program (plain double sphere intersection and textbook Snell, indices
//    computed once), the same rays through the same surfaces.
// 2. Lenses as meshes. Each element of the singlet (DIR/lenses/singlet_nbk7_f100.json) and of the
//    triplet becomes an analytic LensShape solid placed along z (lens_solids,
//    geometry/lens_file.hpp), then a tessellate() mesh at 1e-2 … 1e-6 mm. A collimated on-axis beam (hexapolar, N rings, default 20; --quick: 6) is
//    traced by the Tracer (refracted path only); each ray's escaped segment is intersected with the
//    paraxial image plane, and the RMS spot radius about the centroid is compared with spot()'s
//    (sequential, analytic). The analytic solids through the Tracer must agree with spot() to
//    rounding: a cross-check of both. --csv FILE writes the mesh rows; --charts PREFIX draws them
//    (PREFIX-triangles.png: error against triangles; PREFIX-time.png: against trace time; each with
//    its .csv; needs snell::viz and an X server, xvfb-run -a).
#include <snell/core/error.hpp>
#include <snell/core/lens_analysis.hpp>
#include <snell/core/sequential.hpp>
#include <snell/core/trace.hpp>
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/tessellate.hpp>
#if SNELL_BENCH_HAVE_VIZ
#include <snell/viz/chart.hpp>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <ctime>
#include <tuple>
#include <variant>
#include <vector>

#ifndef SNELL_SHARED_DATA
#define SNELL_SHARED_DATA "../shared/data"
#endif
#ifndef SNELL_BENCH_DATA
#define SNELL_BENCH_DATA "bench/data"
#endif

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The stated batoid figures (issue 5 §7), not measured by this program.
constexpr double batoid_1_thread = 12.5e6, batoid_2_threads = 21.7e6;

struct BeamRay { snell::Vec3d origin, direction; };

std::vector<BeamRay> on_axis_beam(int rings, double epd, double z) {
  std::vector<BeamRay> rays;
  for (const auto& [px, py] : snell::hexapolar(rings))
    rays.push_back({{px * epd / 2, py * epd / 2, z}, {0, 0, 1}});
  return rays;
}

// ---- textbook baseline: spheres (or planes) and Snell's law in plain double ------------------
struct TextbookSurface {
  double z_vertex, curvature, semi_diameter, n_before, n_after;
};
struct TextbookResult { double x = 0, y = 0; int surfaces = 0; };

TextbookResult textbook_trace(const std::vector<TextbookSurface>& surfaces, snell::Vec3d o,
                              snell::Vec3d d, double z_plane) {
  TextbookResult r;
  for (const TextbookSurface& s : surfaces) {
    snell::Vec3d p, normal;
    if (s.curvature == 0) {
      const double t = (s.z_vertex - o.z) / d.z;
      p = o + t * d;
      normal = {0, 0, 1};
    } else {
      // |o + t d − C|² = R², C on the axis at the vertex + R: the vertex side's root.
      const double R = 1 / s.curvature;
      const snell::Vec3d oc{o.x, o.y, o.z - (s.z_vertex + R)};
      const double b = dot(d, oc), c = dot(oc, oc) - R * R, disc = b * b - c;
      if (disc < 0) return r;
      const double t = -b - std::copysign(std::sqrt(disc), R);
      p = o + t * d;
      normal = (1 / R) * snell::Vec3d{p.x, p.y, p.z - (s.z_vertex + R)};
    }
    if (p.x * p.x + p.y * p.y > s.semi_diameter * s.semi_diameter) return r;
    ++r.surfaces;
    if (dot(normal, d) > 0) normal = -1.0 * normal;
    const double eta = s.n_before / s.n_after, cos_i = -dot(normal, d);
    const double k = 1 - eta * eta * (1 - cos_i * cos_i);
    if (k < 0) return r;
    d = eta * d + (eta * cos_i - std::sqrt(k)) * normal;
    o = p;
  }
  const double t = (z_plane - o.z) / d.z;
  r.x = o.x + t * d.x, r.y = o.y + t * d.y;
  return r;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Wall time of the fastest run, and the CPU time (all threads of the process) of that run: on a
/// shared machine, work / CPU time shows what the code does when the wall clock cannot.
struct Timed { double wall = 1e300, cpu = 0; };

// Runs body(begin, end) over blocks of [0, n) (at least `grain` long) on `threads` threads; the
// best of `runs` runs.
template <class Body>
Timed best_time_blocks(std::size_t n, int threads, int runs, std::size_t grain, const Body& body) {
  tbb::task_arena arena(threads);
  Timed best;
  for (int run = 0; run < runs; ++run) {
    const auto start = Clock::now();
    const double cpu_start = process_cpu_seconds();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                        [&](const tbb::blocked_range<std::size_t>& range) { body(range.begin(), range.end()); });
    });
    const double wall = seconds_since(start), cpu = process_cpu_seconds() - cpu_start;
    if (wall < best.wall) best = {wall, cpu};
  }
  return best;
}

// Runs body(i) for i in [0, n), in blocks of at least 256.
template <class Body> Timed best_time(std::size_t n, int threads, int runs, const Body& body) {
  return best_time_blocks(n, threads, runs, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) body(i);
  });
}

void throughput(const snell::LensFile& file, int rings, int runs) {
  const snell::SequentialLens& lens = file.lens;
  const double wl = file.wavelength_um;
  const snell::ParaxialFigures paraxial = snell::paraxial(lens, wl);
  const double z_image = paraxial.z_image;
  const std::vector<BeamRay> beam = on_axis_beam(rings, file.entrance_pupil_diameter, 0);
  const std::size_t n = beam.size(), surfaces = lens.surfaces.size();

  std::vector<TextbookSurface> textbook;
  double z = 0, n_before = lens.object_medium.index(wl);
  for (const snell::SequentialSurface& s : lens.surfaces) {
    const double n_after = s.medium_after.index(wl);
    textbook.push_back({z, s.curvature, s.semi_diameter > 0 ? s.semi_diameter : 1e300, n_before, n_after});
    z += s.thickness, n_before = n_after;
  }

  std::printf("## 1. Real-ray throughput: %s, %zu surfaces, on-axis collimated beam, %zu rays "
              "(hexapolar, %d rings), EPD %.4g mm, to the paraxial image plane z = %.6f mm (EFL %.4f mm, BFL %.4f mm)\n\n",
              file.name.c_str(), surfaces, n, rings, file.entrance_pupil_diameter, z_image, paraxial.efl,
              paraxial.bfl);

  // The same lens with every medium replaced by a constant of its index at this wavelength: the
  // same rays bit for bit, without a dispersion formula per surface per ray (a diagnostic of
  // where trace_real_ray's time goes).
  snell::SequentialLens constant = lens;
  constant.object_medium = snell::Medium::constant(lens.object_medium.index(wl), "object");
  for (snell::SequentialSurface& s : constant.surfaces)
    s.medium_after = snell::Medium::constant(s.medium_after.index(wl), s.medium_after.name());

  std::vector<snell::RealRay> real[2], real_constant(n), batched[2];
  std::vector<TextbookResult> text[2];
  Timed t_real[2], t_text[2], t_constant[2], t_batched[2];
  std::vector<snell::Vec3d> origins(n), directions(n);
  for (std::size_t i = 0; i < n; ++i) origins[i] = beam[i].origin, directions[i] = beam[i].direction;
  for (int k = 0; k < 2; ++k) {
    const int threads = k + 1;
    real[k].assign(n, {});
    text[k].assign(n, {});
    t_real[k] = best_time(n, threads, runs, [&](std::size_t i) {
      real[k][i] = snell::trace_real_ray(lens, wl, beam[i].origin, beam[i].direction, z_image);
    });
    t_constant[k] = best_time(n, threads, runs, [&](std::size_t i) {
      real_constant[i] = snell::trace_real_ray(constant, wl, beam[i].origin, beam[i].direction, z_image);
    });
    batched[k].assign(n, {});
    t_batched[k] = best_time_blocks(n, threads, runs, 1024, [&](std::size_t begin, std::size_t end) {
      std::vector<snell::RealRay> block;
      snell::trace_real_rays(lens, wl, {origins.data() + begin, end - begin},
                             {directions.data() + begin, end - begin}, z_image, block);
      std::copy(block.begin(), block.end(), batched[k].begin() + static_cast<std::ptrdiff_t>(begin));
    });
    t_text[k] = best_time(n, threads, runs, [&](std::size_t i) {
      text[k][i] = textbook_trace(textbook, beam[i].origin, beam[i].direction, z_image);
    });
  }
  // Intersections: surfaces each ray reached (all of them when it arrived).
  std::size_t hits_real = 0, hits_text = 0, arrived = 0;
  double worst = 0;
  bool identical = true;
  for (std::size_t i = 0; i < n; ++i) {
    const snell::RealRay& r = real[0][i];
    const bool ok = r.fate == snell::RayFate::arrived;
    arrived += ok;
    hits_real += ok ? surfaces : static_cast<std::size_t>(r.surface - 1);
    hits_text += static_cast<std::size_t>(text[0][i].surfaces);
    if (ok && text[0][i].surfaces == static_cast<int>(surfaces))
      worst = std::max(worst, std::hypot(r.point.x - text[0][i].x, r.point.y - text[0][i].y));
    const snell::RealRay& r2 = real[1][i];
    identical = identical && std::memcmp(&real_constant[i].point, &r.point, sizeof r.point) == 0;
    for (int k = 0; k < 2; ++k)
      identical = identical && batched[k][i].fate == r.fate &&
                  std::memcmp(&batched[k][i].point, &r.point, sizeof r.point) == 0;
    identical = identical && r2.fate == r.fate && std::memcmp(&r2.point, &r.point, sizeof r.point) == 0 &&
                text[1][i].x == text[0][i].x && text[1][i].y == text[0][i].y;
  }
  const double real_hits = static_cast<double>(hits_real), text_hits = static_cast<double>(hits_text);
  const double snell1 = real_hits / t_real[0].wall, snell2 = real_hits / t_real[1].wall;
  const double text1 = text_hits / t_text[0].wall, text2 = text_hits / t_text[1].wall;
  std::printf("| engine | M intersections/s, 1 thread | 2 threads | ratio 2/1 | vs textbook (same run), 1 / 2 threads | vs batoid (issue's figures), 1 / 2 threads |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::printf("| snell trace_real_ray (certified refraction) | %.2f | %.2f | %.2f | %.3f / %.3f | %.3f / %.3f |\n",
              snell1 * 1e-6, snell2 * 1e-6, snell2 / snell1, snell1 / text1, snell2 / text2,
              snell1 / batoid_1_thread, snell2 / batoid_2_threads);
  const double batch1 = real_hits / t_batched[0].wall, batch2 = real_hits / t_batched[1].wall;
  std::printf("| snell trace_real_rays (batched, certified) | %.2f | %.2f | %.2f | %.3f / %.3f | %.3f / %.3f |\n",
              batch1 * 1e-6, batch2 * 1e-6, batch2 / batch1, batch1 / text1, batch2 / text2,
              batch1 / batoid_1_thread, batch2 / batoid_2_threads);
  const double const1 = real_hits / t_constant[0].wall, const2 = real_hits / t_constant[1].wall;
  std::printf("| snell trace_real_ray, media as constants (diagnostic) | %.2f | %.2f | %.2f | %.3f / %.3f | %.3f / %.3f |\n",
              const1 * 1e-6, const2 * 1e-6, const2 / const1, const1 / text1, const2 / text2,
              const1 / batoid_1_thread, const2 / batoid_2_threads);
  std::printf("| textbook double sphere + Snell | %.2f | %.2f | %.2f | 1 / 1 | %.3f / %.3f |\n",
              text1 * 1e-6, text2 * 1e-6, text2 / text1, text1 / batoid_1_thread, text2 / batoid_2_threads);
  std::printf("| batoid (stated in issue 5, not run here) | 12.5 | 21.7 | %.2f | | 1 / 1 |\n\n",
              batoid_2_threads / batoid_1_thread);
  std::printf("Per CPU-second (process CPU time of the same best runs; what the threads did when they ran):\n"
              "snell %.2f / %.2f M intersections per CPU-s (1 / 2 threads), media as constants %.2f / %.2f, "
              "textbook %.2f / %.2f.\n",
              real_hits / t_real[0].cpu * 1e-6, real_hits / t_real[1].cpu * 1e-6,
              real_hits / t_constant[0].cpu * 1e-6, real_hits / t_constant[1].cpu * 1e-6,
              text_hits / t_text[0].cpu * 1e-6, text_hits / t_text[1].cpu * 1e-6);
  std::printf("Rays arrived: %zu of %zu; intersections counted: snell %zu, textbook %zu; best of %d runs.\n"
              "Largest snell-textbook distance on the image plane: %.3e mm. 1- and 2-thread results "
              "(and the constant-media and batched runs) bit-identical: %s.\n\n",
              arrived, n, hits_real, hits_text, runs, worst, identical ? "yes" : "NO");
}

// ---- lenses as solids and meshes --------------------------------------------------------------
struct MeshRow {
  std::string model;
  std::size_t triangles = 0;
  double build_s = 0, trace_s = 0, rms = 0, rel_error = 0;
  int arrived = 0;
  double displacement = 0;  ///< RMS over rays of |mesh point − analytic-solid point|, mm
  std::vector<std::pair<double, double>> points;  ///< per source ray; NaN if it did not arrive
};

/// RMS over the rays both reached of the distance between their image-plane points.
double rms_displacement(const MeshRow& a, const MeshRow& b) {
  double s = 0;
  int count = 0;
  for (std::size_t i = 0; i < a.points.size() && i < b.points.size(); ++i) {
    const double d = std::hypot(a.points[i].first - b.points[i].first, a.points[i].second - b.points[i].second);
    if (std::isnan(d)) continue;
    s += d * d, ++count;
  }
  return count > 0 ? std::sqrt(s / count) : std::nan("");
}

/// RMS spot radius about the centroid on z = z_image, from each ray's escaped segment.
MeshRow trace_spot(const snell::Scene& scene, const std::vector<snell::SourceRay>& rays,
                   double z_image, int runs) {
  MeshRow row;
  const auto build = Clock::now();
  const snell::Tracer tracer(scene);
  row.build_s = seconds_since(build);
  snell::TraceOptions options;
  options.fresnel_reflections = false;
  options.threads = 1;
  snell::TraceResult result;
  row.trace_s = 1e300;
  for (int run = 0; run < runs; ++run) {
    const auto start = Clock::now();
    result = tracer.trace(rays, options);
    row.trace_s = std::min(row.trace_s, seconds_since(start));
  }
  std::vector<std::pair<double, double>> hits;
  row.points.assign(result.rays.size(), {std::nan(""), std::nan("")});
  for (std::size_t r = 0; r < result.rays.size(); ++r) {
    const snell::RayRecord& rec = result.rays[r];
    if (!rec.error.empty() || rec.count == 0) continue;
    const snell::Segment& last = result.segments[rec.first + rec.count - 1];
    if (last.how_ended != snell::SegmentEnd::escaped || last.medium != -1 || last.direction.z <= 0 ||
        last.start.z > z_image)
      continue;
    const double t = (z_image - last.start.z) / last.direction.z;
    hits.emplace_back(last.start.x + t * last.direction.x, last.start.y + t * last.direction.y);
    row.points[r] = hits.back();
  }
  row.arrived = static_cast<int>(hits.size());
  if (hits.empty()) return row;
  double cx = 0, cy = 0;
  for (const auto& [x, y] : hits) cx += x, cy += y;
  cx /= row.arrived, cy /= row.arrived;
  double s = 0;
  for (const auto& [x, y] : hits) {
    const double r = std::hypot(x - cx, y - cy);
    s += r * r;
  }
  row.rms = std::sqrt(s / row.arrived);
  return row;
}

/// One lens's meshes of one kind (flat facets, or shading normals) for the charts: (triangles,
/// relative RMS error, trace ms) per tolerance, the analytic solids' trace time, and the coarsest
/// meshes meeting 1e-3 and 1e-6 (0 triangles: none).
struct MeshSeries {
  std::string lens;
  struct Point {
    double triangles, rel_error, trace_ms;
  };
  std::vector<Point> points;
  double analytic_trace_ms = 0;
  std::size_t tri_1e3 = 0, tri_1e6 = 0;
  double err_1e3 = 0, err_1e6 = 0;
};

std::vector<MeshSeries> meshes(const snell::LensFile& file, int rings, bool quick, std::FILE* csv) {
  const double wl = file.wavelength_um;
  const double z_image = snell::paraxial(file.lens, wl).z_image;
  const auto pupil = snell::with_unit_weights(snell::hexapolar(rings));
  // On axis the beam's rays are lines parallel to z: the same wherever the entrance pupil lies.
  const snell::Beam axial(file.lens, wl, snell::Field::angle(0), file.entrance_pupil_diameter,
                          {.stop_surface = file.stop_surface});
  const snell::SpotFigures seq = snell::spot(file.lens, axial, pupil, z_image);

  const std::vector<snell::SceneObject> parts = snell::lens_solids(file);  // one per element
  snell::Scene base;
  base.ambient = file.lens.object_medium;
  const double z_source = -1;  // in air before the first vertex; same ray lines as spot()'s
  std::vector<snell::SourceRay> rays;
  for (const BeamRay& b : on_axis_beam(rings, file.entrance_pupil_diameter, z_source))
    rays.push_back({b.origin, b.direction, wl, 1});

  std::printf("### %s: %zu element(s), %zu rays (hexapolar, %d rings), EPD %.4g mm, image plane z = %.6f mm\n\n",
              file.name.c_str(), parts.size(), rays.size(), rings, file.entrance_pupil_diameter, z_image);
  std::printf("Sequential spot() (analytic): %d rays arrived, RMS about the centroid %.15e mm\n",
              seq.rays, seq.rms_centroid);

  snell::Scene analytic = base;
  analytic.objects = parts;
  const MeshRow a = trace_spot(analytic, rays, z_image, 3);
  const double a_rel = std::abs(a.rms - seq.rms_centroid) / seq.rms_centroid;
  std::printf("Tracer, analytic LensShape solids:  %d rays arrived, RMS about the centroid %.15e mm, "
              "relative difference %.3e %s\n\n",
              a.arrived, a.rms, a_rel, a_rel <= 1e-12 ? "(agree to ~1e-12)" : "(DISAGREE beyond 1e-12)");

  std::printf("| model | triangles | tessellate + BVH s | trace ms (1 thread) | rays arrived | RMS spot (mm) | relative RMS error | per-ray point error, RMS (mm) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::printf("| sequential spot() | 0 | | | %d | %.6e | 0 | |\n", seq.rays, seq.rms_centroid);
  std::printf("| analytic solids, Tracer | 0 | %.3f | %.2f | %d | %.6e | %.1e | 0 |\n", a.build_s,
              a.trace_s * 1e3, a.arrived, a.rms, a_rel);
  if (csv) std::fprintf(csv, "%s,analytic,0,0,%.6e,%.6e,%d,%.17g,%.6e,0\n", file.name.c_str(),
                        a.build_s, a.trace_s, a.arrived, a.rms, a_rel);
  MeshSeries base_series;
  base_series.analytic_trace_ms = a.trace_s * 1e3;

  std::vector<double> tolerances{1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  if (quick) tolerances = {1e-2, 1e-3};
  std::vector<MeshSeries> out;
  // Flat facets, then the same meshes with shading normals (TessellationOptions::shading_normals:
  // the true surface's normal at every face corner, interpolated by the Tracer).
  for (const bool shaded : {false, true}) {
    const char* kind = shaded ? "mesh + shading normals" : "mesh";
    MeshSeries series = base_series;
    series.lens = file.name + (shaded ? " (shading normals)" : " (flat facets)");
    for (double tolerance : tolerances) {
      snell::Scene meshed = base;
      std::size_t triangles = 0;
      const auto start = Clock::now();
      try {
        for (std::size_t i = 0; i < parts.size(); ++i) {
          snell::TessellationOptions options;
          options.tolerance = tolerance;
          options.max_faces = 50'000'000;
          options.shading_normals = shaded;
          snell::TriangleMesh mesh = snell::tessellate(std::get<snell::AnalyticSolid>(parts[i].shape), options);
          triangles += mesh.faces.size();
          meshed.objects.push_back({parts[i].name, parts[i].medium, 0, std::move(mesh)});
        }
      } catch (const snell::InvalidInput& e) {
        std::printf("| %s, tolerance %.0e mm | not built: %s | | | | | | |\n", kind, tolerance, e.what());
        continue;
      }
      const double tessellate_s = seconds_since(start);
      MeshRow m = trace_spot(meshed, rays, z_image, tolerance >= 1e-4 ? 3 : 1);
      m.build_s += tessellate_s;
      m.triangles = triangles;
      m.rel_error = std::abs(m.rms - seq.rms_centroid) / seq.rms_centroid;
      m.displacement = rms_displacement(a, m);
      std::printf("| %s, tolerance %.0e mm | %zu | %.2f | %.2f | %d | %.6e | %.2e | %.2e |\n", kind, tolerance,
                  triangles, m.build_s, m.trace_s * 1e3, m.arrived, m.rms, m.rel_error, m.displacement);
      if (csv) std::fprintf(csv, "%s,%s,%.0e,%zu,%.6e,%.6e,%d,%.17g,%.6e,%.6e\n", file.name.c_str(),
                            shaded ? "mesh_shaded" : "mesh", tolerance, triangles, m.build_s, m.trace_s,
                            m.arrived, m.rms, m.rel_error, m.displacement);
      const bool all = m.arrived == seq.rays;
      if (all && m.rel_error <= 1e-3 && series.tri_1e3 == 0) series.tri_1e3 = triangles, series.err_1e3 = m.rel_error;
      if (all && m.rel_error <= 1e-6 && series.tri_1e6 == 0) series.tri_1e6 = triangles, series.err_1e6 = m.rel_error;
      if (m.rel_error > 0)  // a log chart: an exact match (never seen) would have no place on it
        series.points.push_back({static_cast<double>(triangles), m.rel_error, m.trace_s * 1e3});
    }
    out.push_back(std::move(series));
  }
  std::printf("\n");
  for (const MeshSeries& series : out)
    for (const auto& [what, tri, err] : {std::tuple{"1e-3", series.tri_1e3, series.err_1e3},
                                         std::tuple{"1e-6", series.tri_1e6, series.err_1e6}}) {
      if (tri > 0)
        std::printf("Coarsest %s within %s relative RMS error: %zu triangles (error %.2e)\n",
                    series.lens.c_str(), what, tri, err);
      else
        std::printf("Coarsest %s within %s relative RMS error: none of those tried\n", series.lens.c_str(), what);
    }
  std::printf("\n");
  return out;
}

#if SNELL_BENCH_HAVE_VIZ
/// Issue 5 §5's charts: relative RMS-spot error against triangle count, and against trace time
/// (the analytic solids' time as a vertical line), one series per lens; the coarsest meshes that
/// meet 1e-3 and 1e-6 are marked. Written as PREFIX-triangles.png/.csv and PREFIX-time.png/.csv.
void write_mesh_charts(const std::vector<MeshSeries>& lenses, const std::string& prefix) {
  snell::Chart by_triangles, by_time;
  by_triangles.title = "Lenses as meshes: RMS-spot error against triangle count";
  by_triangles.x = {"triangles", snell::AxisScale::log};
  by_triangles.y = {"relative RMS-spot error (vs analytic)", snell::AxisScale::log};
  by_time.title = "Lenses as meshes: RMS-spot error against trace time (1 thread)";
  by_time.x = {"trace time (ms)", snell::AxisScale::log};
  by_time.y = by_triangles.y;
  for (const MeshSeries& lens : lenses) {
    if (lens.points.empty()) continue;
    snell::ChartSeries& a = by_triangles.series.emplace_back();
    snell::ChartSeries& b = by_time.series.emplace_back();
    a.name = b.name = lens.lens;
    for (const MeshSeries::Point& p : lens.points) {
      a.points.emplace_back(p.triangles, p.rel_error);
      b.points.emplace_back(p.trace_ms, p.rel_error);
    }
    if (lens.tri_1e3 > 0)
      a.markers.push_back({lens.lens + ": coarsest within 1e-3", static_cast<double>(lens.tri_1e3), lens.err_1e3});
    if (lens.tri_1e6 > 0)
      a.markers.push_back({lens.lens + ": coarsest within 1e-6", static_cast<double>(lens.tri_1e6), lens.err_1e6});
    if (lens.lens.find("(flat facets)") != std::string::npos)  // once per lens
      b.markers.push_back({lens.lens.substr(0, lens.lens.find(" (")) + ": analytic solids", lens.analytic_trace_ms, 0,
                           snell::ChartMarker::Kind::vertical_line});
  }
  if (by_triangles.series.empty()) return;
  // The accuracy asked for, as a flat line across the triangle counts tried: how far off it is.
  double lo = 1e300, hi = 0;
  for (const snell::ChartSeries& s : by_triangles.series)
    for (const auto& [x, y] : s.points) lo = std::min(lo, x), hi = std::max(hi, x);
  snell::ChartSeries& target = by_triangles.series.emplace_back();
  target.name = "1e-3 relative error (the accuracy asked for)";
  target.points = {{lo, 1e-3}, {hi, 1e-3}};
  target.style = snell::SeriesStyle::line;
  snell::write_chart_csv(by_triangles, prefix + "-triangles.csv");
  snell::write_chart_csv(by_time, prefix + "-time.csv");
  snell::write_chart_png(by_triangles, prefix + "-triangles.png");
  snell::write_chart_png(by_time, prefix + "-time.png");
  std::printf("Charts: %s-triangles.png, %s-time.png (and .csv)\n", prefix.c_str(), prefix.c_str());
}
#endif

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  long rays = 1'000'000;
  int rings = 20;
  std::string data = SNELL_SHARED_DATA, triplet = SNELL_BENCH_DATA "/cooke_triplet.json", csv_path, charts;
  bool rays_set = false, rings_set = false, no_meshes = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--rays" && i + 1 < argc) rays = std::atol(argv[++i]), rays_set = true;
    else if (a == "--rings" && i + 1 < argc) rings = std::atoi(argv[++i]), rings_set = true;
    else if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--triplet" && i + 1 < argc) triplet = argv[++i];
    else if (a == "--csv" && i + 1 < argc) csv_path = argv[++i];
    else if (a == "--no-meshes") no_meshes = true;
    else if (a == "--charts" && i + 1 < argc) charts = argv[++i];
    else {
      std::fprintf(stderr, "usage: lens_bench [--quick] [--rays N] [--rings N] [--data DIR] "
                           "[--triplet FILE] [--csv FILE] [--charts PREFIX] [--no-meshes]\n");
      return 2;
    }
  }
  if (quick && !rays_set) rays = 10'000;
  if (quick && !rings_set) rings = 6;
  if (rays < 1 || rings < 1) {
    std::fprintf(stderr, "lens_bench: --rays and --rings must be >= 1\n");
    return 2;
  }
  // Hexapolar rings whose 1 + 3 R (R + 1) points come closest to the rays asked for.
  const int beam_rings = std::max(1, static_cast<int>(std::lround((std::sqrt(9.0 + 12.0 * static_cast<double>(rays - 1)) - 3) / 6)));
  try {
    const snell::LensFile cooke = snell::read_neutral_lens(triplet);
    const snell::LensFile singlet = snell::read_neutral_lens(data + "/lenses/singlet_nbk7_f100.json");
    throughput(cooke, beam_rings, quick ? 1 : 3);
    if (no_meshes) return 0;

    std::FILE* csv = nullptr;
    if (!csv_path.empty()) {
      csv = std::fopen(csv_path.c_str(), "w");
      if (!csv) {
        std::fprintf(stderr, "lens_bench: cannot write %s\n", csv_path.c_str());
        return 1;
      }
      std::fprintf(csv, "lens,model,tolerance_mm,triangles,build_s,trace_s,rays_arrived,rms_mm,relative_rms_error,rms_point_error_mm\n");
    }
    std::printf("## 2. Lenses as meshes: analytic LensShape solids and tessellate() meshes in the "
                "Tracer (refracted path only), against sequential spot()\n\n");
    std::vector<MeshSeries> lenses = meshes(singlet, rings, quick, csv);
    for (MeshSeries& s : meshes(cooke, rings, quick, csv)) lenses.push_back(std::move(s));
    if (csv) std::fclose(csv);
    if (!charts.empty()) {
#if SNELL_BENCH_HAVE_VIZ
      write_mesh_charts(lenses, charts);
#else
      std::fprintf(stderr, "lens_bench: --charts needs snell::viz (built with SNELL_BUILD_VIZ=ON)\n");
      return 1;
#endif
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lens_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
