#pragma once
// snell/viz/chart.hpp — x–y charts (measurements against each other: error vs triangle count,
// throughput vs error, …) drawn off-screen with VTK's charts into a PNG, or written as CSV.
//
//   snell::Chart c;
//   c.title = "Cooke triplet as meshes";
//   c.x = {"triangles", snell::AxisScale::log};
//   c.y.label = "RMS spot error (mm)";  // automatic: log here, the values span 5000-fold
//   snell::ChartSeries& mesh = c.series.emplace_back();
//   mesh.name = "mesh";
//   mesh.points = {{1e3, 2e-4}, {1e4, 3e-6}, {1e5, 4e-8}};
//   mesh.markers.push_back({"coarsest meeting 1e-6", 3e4, 9e-7, snell::ChartMarker::Kind::point});
//   snell::write_chart_png(c, "mesh.png");
//   snell::write_chart_csv(c, "mesh.csv");
//
// Plain data. Each axis has a label (say the units in it) and a scale: linear, log (base 10), or
// automatic — log when every value on that axis (points and markers of all series) is > 0 and
// max / min > 100, else linear (resolved_scale() says which). Series i is drawn in depth_rgb(i)
// (colormap.hpp: Tableau 10, cycling every 10) as a 2-px line, points (filled circles), or both,
// and named in the legend, which goes in the corner of the plot with the least data in it. A
// marker is drawn in its series' colour: a point marker as a large cross at (x, y), a
// vertical-line marker as a dashed line at x across the plot (y unused); its label is its entry
// in the legend. Axis ranges fit everything drawn, with a margin of 5 % of the span (in decades
// on a log axis) each side (a span under 1e-12 of the values' magnitude is widened to that); a log axis is ticked at whole decades (every n-th, at most 8 ticks)
// when its range holds two or more, labelled 0.001 … 1000 plainly and 1e-6 beyond; else at 1, 2
// and 5 × 10^k.
//
// Validity (checked by every writer, which throws snell::InvalidInput naming the function, and the
// series by index and name, and the point or marker by index): at least one series; every series
// has at least one point; every x and y (and marker x, and a point marker's y) is finite and within
// ±1e300 (VTK's tick layout can hang beyond); on a log
// axis (explicit, or automatic resolved to log) every value is > 0 — such points are refused, not
// dropped, since a point silently missing from a chart is worse than no chart. width and height
// are in [64, 8192].
//
// write_chart_png renders through VTK's OpenGL window, which on Linux needs an X server even
// off-screen (png.hpp: offscreen_rendering_available(); run headless programs under
// `xvfb-run -a`; without one it throws std::runtime_error). Both writers are atomic (png.hpp):
// path holds the old file or the new one, never a part; a path that cannot be written throws
// snell::InvalidInput naming it.
#include <snell/viz/ray_fan.hpp>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace snell {

enum class AxisScale { automatic, linear, log };
std::ostream& operator<<(std::ostream& os, AxisScale s);  ///< "automatic", "linear", "log"

struct ChartAxis {
  std::string label;                       ///< with units: "trace time (ms)"
  AxisScale scale = AxisScale::automatic;
};

enum class SeriesStyle { line, points, line_and_points };
std::ostream& operator<<(std::ostream& os, SeriesStyle s);

struct ChartMarker {
  enum class Kind { point, vertical_line };
  std::string label;        ///< its legend entry: "coarsest mesh meeting 1e-6"
  double x = 0, y = 0;      ///< y is unused by a vertical line
  Kind kind = Kind::point;
};

struct ChartSeries {
  std::string name;                               ///< its legend entry
  std::vector<std::pair<double, double>> points;  ///< (x, y), drawn in this order
  SeriesStyle style = SeriesStyle::line_and_points;
  std::vector<ChartMarker> markers;               ///< special points of this series
};
/// "ChartSeries{'mesh', 12 points, line_and_points, 1 marker}".
std::ostream& operator<<(std::ostream& os, const ChartSeries& s);

struct Chart {
  std::string title;
  ChartAxis x, y;
  std::vector<ChartSeries> series;
};

/// The first problem of validity (above) with the chart, or an empty string.
std::string chart_problem(const Chart& chart);

/// The scale the axis is drawn with (never automatic): for `axis` 'x' or 'y' of the chart.
/// Throws snell::InvalidInput for another axis name.
AxisScale resolved_scale(const Chart& chart, char axis);

/// Renders the chart off-screen and writes it as an RGB PNG of width × height pixels (white
/// background).
void write_chart_png(const Chart& chart, const std::string& path, int width = 800, int height = 600);

/// Writes the chart's data as CSV (RFC 4180 quoting, numbers in the shortest form that reads back
/// exactly, e.g. 1e+05, 2e-04, 0.1): a header
/// `series,<x label>,<y label>,marker` (the labels "x" and "y" when empty), then one row per point
/// (series name, x, y, an empty marker field) in order, then one per marker (series name, x, y —
/// empty for a vertical line —, the marker's label).
void write_chart_csv(const Chart& chart, const std::string& path);

}  // namespace snell
