// write_chart_png / write_chart_csv (chart.hpp): a Chart as vtkTables plotted by a vtkChartXY in
// an off-screen vtkContextView -> vtkWindowToImageFilter -> PNG in memory -> atomic write; or as
// CSV text, written atomically too.
#include <snell/core/error.hpp>
#include <snell/viz/chart.hpp>
#include <snell/viz/colormap.hpp>

#include "fan_polydata.hpp"
#include "scene_builder.hpp"
#include "support.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>

namespace snell {
namespace {

constexpr int kMinSize = 64, kMaxSize = 8192;

std::string who(std::size_t k, const ChartSeries& s) {
  return "series " + std::to_string(k) + " ('" + s.name + "')";
}

std::string point_text(const std::pair<double, double>& p) {
  return "(x = " + detail::str(p.first) + ", y = " + detail::str(p.second) + ")";
}

// Calls f(value) for every value on the axis ('x' or 'y'): points, and markers that have one.
template <class F> void for_each_value(const Chart& c, char axis, F&& f) {
  for (const ChartSeries& s : c.series) {
    for (const auto& [x, y] : s.points) f(axis == 'x' ? x : y);
    for (const ChartMarker& m : s.markers) {
      if (axis == 'x') f(m.x);
      else if (m.kind == ChartMarker::Kind::point) f(m.y);
    }
  }
}

// Beyond this VTK's tick layout can spin for ever (a lone 1.7e308 on a linear axis did).
bool drawable(double v) { return std::abs(v) <= 1e300; }

// The validity of chart.hpp, except the log-axis rule (which needs the resolved scales).
std::string basic_problem(const Chart& c) {
  if (c.series.empty()) return "no series to draw";
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    if (s.points.empty()) return who(k, s) + " has no points";
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::string pw = who(k, s) + ": point " + std::to_string(i) + " " + point_text(s.points[i]);
      if (!std::isfinite(s.points[i].first) || !std::isfinite(s.points[i].second))
        return pw + " is not finite";
      if (!drawable(s.points[i].first) || !drawable(s.points[i].second))
        return pw + " lies beyond ±1e300 (VTK's charts cannot lay out such ranges)";
    }
    for (std::size_t i = 0; i < s.markers.size(); ++i) {
      const ChartMarker& m = s.markers[i];
      const std::string mw = who(k, s) + ": marker " + std::to_string(i) + " ('" + m.label + "')";
      const bool has_y = m.kind == ChartMarker::Kind::point;
      if (!std::isfinite(m.x)) return mw + ": x = " + detail::str(m.x) + " is not finite";
      if (has_y && !std::isfinite(m.y)) return mw + ": y = " + detail::str(m.y) + " is not finite";
      if (!drawable(m.x) || (has_y && !drawable(m.y)))
        return mw + " lies beyond ±1e300 (VTK's charts cannot lay out such ranges)";
    }
  }
  return {};
}

std::string log_problem(const Chart& c, char axis) {
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const double v = axis == 'x' ? s.points[i].first : s.points[i].second;
      if (!(v > 0))
        return who(k, s) + ": point " + std::to_string(i) + " " + point_text(s.points[i]) + ": " +
               axis + " = " + detail::str(v) + " is not > 0, and the " + axis + " axis is log";
    }
    for (std::size_t i = 0; i < s.markers.size(); ++i) {
      const ChartMarker& m = s.markers[i];
      if (axis == 'y' && m.kind != ChartMarker::Kind::point) continue;
      const double v = axis == 'x' ? m.x : m.y;
      if (!(v > 0))
        return who(k, s) + ": marker " + std::to_string(i) + " ('" + m.label + "'): " + axis +
               " = " + detail::str(v) + " is not > 0, and the " + axis + " axis is log";
    }
  }
  return {};
}

void require_valid(const Chart& c, const char* fn) {
  const std::string problem = chart_problem(c);
  if (!problem.empty()) throw InvalidInput(std::string(fn) + ": " + problem);
}

// The drawn range of an axis: everything on it, with a margin of 5 % of the span each side (of
// the span in decades on a log axis); a single value gets ±10 % of itself (±1 if 0; ±half a
// decade on a log axis).
double t_min_normal() { return std::log10(std::numeric_limits<double>::min()); }
double t_max() { return std::log10(std::numeric_limits<double>::max()); }

std::pair<double, double> axis_range(const Chart& c, char axis, bool log) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for_each_value(c, axis, [&](double v) {
    const double t = log ? std::log10(v) : v;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  });
  const double lo0 = lo, hi0 = hi;
  double span = hi - lo;
  // VTK's tick layout hangs on a span of a few ulps (1 and 1 + 2.2e-16): widen a span under
  // 1e-12 of the values' magnitude to that, about its middle.
  const double min_span = 1e-12 * std::max(std::abs(lo), std::abs(hi));
  if (span > 0 && span < min_span) {
    const double mid = lo + span / 2;
    lo = mid - min_span / 2, hi = mid + min_span / 2, span = hi - lo;
  }
  if (span == 0) {
    const double half = log ? 0.5 : (lo != 0 ? 0.1 * std::abs(lo) : 1.0);
    lo -= half, hi += half;
  } else if (std::isfinite(span) && std::isfinite(lo - 0.05 * span) && std::isfinite(hi + 0.05 * span)) {
    lo -= 0.05 * span, hi += 0.05 * span;
  }  // else values near ±DBL_MAX: no margin rather than an infinite range
  if (log) {
    // The margin must not take 10^lo to 0 or 10^hi to infinity (VTK hangs on a log range from 0);
    // values there (normal doubles: 10^-307.6 .. 10^308.2) keep their place, without a margin.
    lo = std::max(lo, std::min(t_min_normal(), lo0));
    hi = std::min(hi, std::max(t_max(), hi0));
    return {std::pow(10.0, lo), std::pow(10.0, hi)};
  }
  const double big = std::numeric_limits<double>::max();  // a lone ±DBL_MAX: ±10 % overflows
  return {std::max(lo, -big), std::min(hi, big)};
}

vtkSmartPointer<vtkTable> table_of(const std::vector<std::pair<double, double>>& points) {
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("x");
  ys->SetName("y");
  for (const auto& [x, y] : points) {
    xs->InsertNextValue(x);
    ys->InsertNextValue(y);
  }
  auto table = vtkSmartPointer<vtkTable>::New();
  table->AddColumn(xs);
  table->AddColumn(ys);
  return table;
}

void add_plot(vtkChartXY& chart, vtkSmartPointer<vtkPlotPoints> plot,
              const std::vector<std::pair<double, double>>& points, const std::string& label,
              const Rgb& colour) {
  plot->SetInputData(table_of(points), 0, 1);
  plot->SetColor(colour.r, colour.g, colour.b);
  plot->SetLabel(label);
  chart.AddPlot(plot);
}

// 10^k as a tick label: plain for 0.001 .. 1000, else "1e-6".
std::string decade_label(int k) {
  if (k >= 0 && k <= 3) return std::to_string(static_cast<int>(std::lround(std::pow(10.0, k))));
  if (k < 0 && k >= -3) return "0." + std::string(static_cast<std::size_t>(-k - 1), '0') + "1";
  return "1e" + std::to_string(k);
}

void configure_axis(vtkAxis* axis, const ChartAxis& a, bool log, std::pair<double, double> range) {
  axis->SetTitle(a.label);
  axis->SetLogScale(log);
  axis->SetBehavior(vtkAxis::FIXED);
  axis->SetUnscaledRange(range.first, range.second);
  if (log) {
    // VTK's own log ticks run their labels into each other (2, 3, … 9 × 10^k): tick whole decades
    // instead (every n-th, for at most 8) when the range holds two or more, else 1, 2 and 5 ×
    // 10^k when it holds two or more of those, else leave it to VTK.
    const double lo = std::log10(range.first), hi = std::log10(range.second);
    const int first = static_cast<int>(std::ceil(lo - 1e-9));
    const int last = static_cast<int>(std::floor(hi + 1e-9));
    vtkNew<vtkDoubleArray> positions;  // in the axis' scaled (log10) coordinates
    vtkNew<vtkStringArray> labels;
    if (last > first) {
      const int step = (last - first) / 8 + 1;
      for (int k = first; k <= last; k += step) {
        positions->InsertNextValue(k);
        labels->InsertNextValue(decade_label(k));
      }
    } else {
      for (int k = first - 1; k <= last; ++k)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, k);
          if (std::log10(v) < lo - 1e-9 || std::log10(v) > hi + 1e-9) continue;
          char buf[32];
          std::snprintf(buf, sizeof buf, "%g", v);
          positions->InsertNextValue(std::log10(v));
          labels->InsertNextValue(buf);
        }
    }
    if (positions->GetNumberOfTuples() >= 2) axis->SetCustomTickPositions(positions, labels);
  }
  axis->GetTitleProperties()->SetFontSize(14);
  axis->GetLabelProperties()->SetFontSize(12);
}

// The legend's corner: the one of top right, top left, bottom right, bottom left (preferred in
// that order) whose box (the outer 45 % across, 40 % up or down) holds the least of what is
// drawn — points, markers, and samples along lines — in the axes' drawn coordinates.
std::pair<int, int> legend_corner(const Chart& c, bool log_x, bool log_y,
                                  std::pair<double, double> xr, std::pair<double, double> yr) {
  const auto t = [](double v, bool log) { return log ? std::log10(v) : v; };
  const double x0 = t(xr.first, log_x), x1 = t(xr.second, log_x);
  const double y0 = t(yr.first, log_y), y1 = t(yr.second, log_y);
  std::array<int, 4> count{};  // TR, TL, BR, BL
  const auto add = [&](double u, double v) {  // u, v in [0, 1] across the plot
    const bool right = u > 0.55, left = u < 0.45, top = v > 0.6, bottom = v < 0.4;
    count[0] += right && top, count[1] += left && top;
    count[2] += right && bottom, count[3] += left && bottom;
  };
  const auto at = [&](double x, double y) {
    return std::pair{(t(x, log_x) - x0) / (x1 - x0), (t(y, log_y) - y0) / (y1 - y0)};
  };
  for (const ChartSeries& s : c.series) {
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const auto [u, v] = at(s.points[i].first, s.points[i].second);
      add(u, v);
      if (s.style != SeriesStyle::points && i + 1 < s.points.size()) {
        const auto [u1, v1] = at(s.points[i + 1].first, s.points[i + 1].second);
        for (int j = 1; j < 10; ++j) add(u + (u1 - u) * j / 10, v + (v1 - v) * j / 10);
      }
    }
    for (const ChartMarker& m : s.markers) {
      if (m.kind == ChartMarker::Kind::point) {
        const auto [u, v] = at(m.x, m.y);
        add(u, v);
      } else {
        for (int j = 0; j <= 10; ++j) add(at(m.x, yr.first).first, j / 10.0);
      }
    }
  }
  const std::size_t best = static_cast<std::size_t>(
      std::min_element(count.begin(), count.end()) - count.begin());
  return {best % 2 == 0 ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT,
          best < 2 ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM};
}

void build_chart(vtkChartXY& chart, const Chart& c) {
  const bool log_x = resolved_scale(c, 'x') == AxisScale::log;
  const bool log_y = resolved_scale(c, 'y') == AxisScale::log;
  const auto x_range = axis_range(c, 'x', log_x), y_range = axis_range(c, 'y', log_y);
  chart.SetTitle(c.title);
  chart.GetTitleProperties()->SetFontSize(16);
  chart.SetShowLegend(true);
  chart.GetLegend()->GetLabelProperties()->SetFontSize(12);
  const auto [horizontal, vertical] = legend_corner(c, log_x, log_y, x_range, y_range);
  chart.GetLegend()->SetHorizontalAlignment(horizontal);
  chart.GetLegend()->SetVerticalAlignment(vertical);
  configure_axis(chart.GetAxis(vtkAxis::BOTTOM), c.x, log_x, x_range);
  configure_axis(chart.GetAxis(vtkAxis::LEFT), c.y, log_y, y_range);

  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    const Rgb colour = depth_rgb(static_cast<int>(k));
    vtkSmartPointer<vtkPlotPoints> plot;
    if (s.style == SeriesStyle::points) {
      plot = vtkSmartPointer<vtkPlotPoints>::New();
    } else {
      plot = vtkSmartPointer<vtkPlotLine>::New();
      plot->SetWidth(2.0);
    }
    plot->SetMarkerStyle(s.style == SeriesStyle::line ? vtkPlotPoints::NONE : vtkPlotPoints::CIRCLE);
    if (s.style != SeriesStyle::line) plot->SetMarkerSize(7.0);
    add_plot(chart, plot, s.points, s.name, colour);

    for (const ChartMarker& m : s.markers) {
      if (m.kind == ChartMarker::Kind::point) {
        auto marker = vtkSmartPointer<vtkPlotPoints>::New();
        marker->SetMarkerStyle(vtkPlotPoints::CROSS);
        marker->SetMarkerSize(16.0);
        marker->SetWidth(2.5);
        add_plot(chart, marker, {{m.x, m.y}}, m.label, colour);
      } else {
        auto line = vtkSmartPointer<vtkPlotLine>::New();
        line->SetMarkerStyle(vtkPlotPoints::NONE);
        line->SetWidth(1.5);
        line->GetPen()->SetLineType(vtkPen::DASH_LINE);
        add_plot(chart, line, {{m.x, y_range.first}, {m.x, y_range.second}}, m.label, colour);
      }
    }
  }
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest that reads back exactly
  out.append(buf, r.ptr);
}

void append_field(std::string& out, const std::string& s) {  // RFC 4180
  if (s.find_first_of(",\"\r\n") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

std::string csv_text(const Chart& c) {
  std::string out;
  out += "series,";
  append_field(out, c.x.label.empty() ? "x" : c.x.label);
  out += ',';
  append_field(out, c.y.label.empty() ? "y" : c.y.label);
  out += ",marker\n";
  for (const ChartSeries& s : c.series)
    for (const auto& [x, y] : s.points) {
      append_field(out, s.name);
      out += ',';
      append_number(out, x);
      out += ',';
      append_number(out, y);
      out += ",\n";
    }
  for (const ChartSeries& s : c.series)
    for (const ChartMarker& m : s.markers) {
      append_field(out, s.name);
      out += ',';
      append_number(out, m.x);
      out += ',';
      if (m.kind == ChartMarker::Kind::point) append_number(out, m.y);
      out += ',';
      append_field(out, m.label);
      out += '\n';
    }
  return out;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, AxisScale s) {
  switch (s) {
    case AxisScale::automatic: return os << "automatic";
    case AxisScale::linear: return os << "linear";
    case AxisScale::log: return os << "log";
  }
  return os << "AxisScale(" << static_cast<int>(s) << ")";
}

std::ostream& operator<<(std::ostream& os, SeriesStyle s) {
  switch (s) {
    case SeriesStyle::line: return os << "line";
    case SeriesStyle::points: return os << "points";
    case SeriesStyle::line_and_points: return os << "line_and_points";
  }
  return os << "SeriesStyle(" << static_cast<int>(s) << ")";
}

std::ostream& operator<<(std::ostream& os, const ChartSeries& s) {
  return os << "ChartSeries{'" << s.name << "', " << s.points.size() << " points, " << s.style
            << ", " << s.markers.size() << (s.markers.size() == 1 ? " marker}" : " markers}");
}

AxisScale resolved_scale(const Chart& chart, char axis) {
  if (axis != 'x' && axis != 'y')
    throw InvalidInput(std::string("resolved_scale: axis '") + axis + "' is not 'x' or 'y'");
  const AxisScale s = axis == 'x' ? chart.x.scale : chart.y.scale;
  if (s != AxisScale::automatic) return s;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  bool positive = true, any = false;
  for_each_value(chart, axis, [&](double v) {
    any = true;
    if (!(v > 0) || !std::isfinite(v)) positive = false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  });
  return any && positive && hi / lo > 100 ? AxisScale::log : AxisScale::linear;
}

std::string chart_problem(const Chart& chart) {
  std::string problem = basic_problem(chart);
  for (char axis : {'x', 'y'})
    if (problem.empty() && resolved_scale(chart, axis) == AxisScale::log)
      problem = log_problem(chart, axis);
  return problem;
}

void write_chart_png(const Chart& chart, const std::string& path, int width, int height) {
  constexpr const char* fn = "write_chart_png";
  for (const auto& [name, v] : {std::pair{"width", width}, std::pair{"height", height}})
    if (v < kMinSize || v > kMaxSize)
      throw InvalidInput(std::string(fn) + ": " + name + " = " + std::to_string(v) +
                         " is outside [" + std::to_string(kMinSize) + ", " +
                         std::to_string(kMaxSize) + "]");
  require_valid(chart, fn);
  detail::require_display(fn);
  detail::write_atomically(path, fn, [&](const std::string& tmp) -> std::string {
    vtkNew<vtkContextView> view;
    vtkRenderWindow* window = view->GetRenderWindow();
    window->SetOffScreenRendering(1);
    window->SetSize(width, height);
    view->GetRenderer()->SetBackground(1, 1, 1);
    vtkNew<vtkChartXY> xy;
    build_chart(*xy, chart);
    view->GetScene()->AddItem(xy);
    window->Render();

    return detail::write_window_png(*window, tmp);
  });
}

void write_chart_csv(const Chart& chart, const std::string& path) {
  constexpr const char* fn = "write_chart_csv";
  require_valid(chart, fn);
  const std::string text = csv_text(chart);
  detail::write_atomically(path, fn, [&](const std::string& tmp) -> std::string {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    return out ? std::string() : "writing the temporary file failed";
  });
}

}  // namespace snell
