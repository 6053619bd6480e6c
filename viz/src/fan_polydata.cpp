#include "fan_polydata.hpp"

#include <snell/core/error.hpp>
#include <snell/viz/colormap.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace snell::detail {
namespace {

unsigned char to_byte(double c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

}  // namespace

void require_drawable(const RayFan& fan, const char* fn) {
  if (const std::string p = ray_fan_problem(fan); !p.empty()) {
    throw InvalidInput(std::string(fn) + ": " + p);
  }
}

vtkSmartPointer<vtkPolyData> rays_polydata(const RayFan& fan) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto wavelength = vtkSmartPointer<vtkDoubleArray>::New();
  wavelength->SetName("wavelength_nm");
  auto weight = vtkSmartPointer<vtkDoubleArray>::New();
  weight->SetName("weight");
  auto depth = vtkSmartPointer<vtkIntArray>::New();
  depth->SetName("depth");
  auto color = vtkSmartPointer<vtkUnsignedCharArray>::New();
  color->SetName("color");
  color->SetNumberOfComponents(3);
  auto kind = vtkSmartPointer<vtkUnsignedCharArray>::New();
  kind->SetName("kind");

  std::vector<vtkIdType> ids;
  for (const RayPolyline& r : fan.rays) {
    const Rgb c = wavelength_rgb(r.wavelength_nm);
    const unsigned char rgb[3] = {to_byte(c.r), to_byte(c.g), to_byte(c.b)};
    ids.clear();
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      const Vec3d& p = r.points[i];
      ids.push_back(points->InsertNextPoint(p.x, p.y, p.z));
      wavelength->InsertNextValue(r.wavelength_nm);
      weight->InsertNextValue(r.weight);
      depth->InsertNextValue(r.depth + static_cast<int>(i));
      color->InsertNextTypedTuple(rgb);
    }
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    kind->InsertNextValue(0);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const unsigned char grey[3] = {128, 128, 128};
  for (const LineSegment& s : fan.interfaces) {
    const vtkIdType segment[2] = {points->InsertNextPoint(s.a.x, s.a.y, s.a.z),
                                  points->InsertNextPoint(s.b.x, s.b.y, s.b.z)};
    lines->InsertNextCell(2, segment);
    for (int k = 0; k < 2; ++k) {
      wavelength->InsertNextValue(nan);
      weight->InsertNextValue(nan);
      depth->InsertNextValue(-1);
      color->InsertNextTypedTuple(grey);
    }
    kind->InsertNextValue(1);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetPointData()->AddArray(wavelength);
  poly->GetPointData()->AddArray(weight);
  poly->GetPointData()->AddArray(depth);
  poly->GetPointData()->AddArray(color);
  poly->GetCellData()->AddArray(kind);
  return poly;
}

vtkSmartPointer<vtkPolyData> surface_polydata(const FanSurface& surface) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(surface.mesh.vertices.size()));
  for (std::size_t i = 0; i < surface.mesh.vertices.size(); ++i) {
    const Vec3d& p = surface.mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z);
  }
  auto triangles = vtkSmartPointer<vtkCellArray>::New();
  for (const TriangleMesh::Face& f : surface.mesh.faces) {
    const vtkIdType ids[3] = {f[0], f[1], f[2]};
    triangles->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);

  auto name = vtkSmartPointer<vtkStringArray>::New();
  name->SetName("name");
  name->InsertNextValue(surface.name);
  auto display_color = vtkSmartPointer<vtkDoubleArray>::New();
  display_color->SetName("display_color");
  display_color->SetNumberOfComponents(3);
  const double rgb[3] = {surface.color.r, surface.color.g, surface.color.b};
  display_color->InsertNextTuple(rgb);
  auto opacity = vtkSmartPointer<vtkDoubleArray>::New();
  opacity->SetName("opacity");
  opacity->InsertNextValue(surface.opacity);
  poly->GetFieldData()->AddArray(name);
  poly->GetFieldData()->AddArray(display_color);
  poly->GetFieldData()->AddArray(opacity);
  return poly;
}

std::string write_png_bytes(vtkPNGWriter& writer, const std::string& tmp) {
  writer.WriteToMemoryOn();
  writer.Write();
  vtkUnsignedCharArray* bytes = writer.GetResult();
  if (bytes == nullptr || bytes->GetNumberOfValues() == 0) return "the PNG encoder gave no bytes";
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes->GetPointer(0)),
            static_cast<std::streamsize>(bytes->GetNumberOfValues()));
  out.close();
  if (!out) return "writing the temporary file '" + tmp + "' failed";
  return {};
}

std::string write_window_png(vtkRenderWindow& window, const std::string& tmp) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(&window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  return write_png_bytes(*writer, tmp);
}

void write_pixels_png(const std::string& path, const char* fn, int width, int height,
                      const std::vector<Rgb>& pixels) {
  write_atomically(path, fn, [&](const std::string& tmp) -> std::string {
    vtkNew<vtkImageData> data;
    data->SetDimensions(width, height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
    const auto byte = [](double v) {
      return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
    };
    const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
    // VTK's images start at the bottom-left; ours at the top-left.
    for (std::size_t row = 0; row < h; ++row)
      for (std::size_t col = 0; col < w; ++col) {
        const Rgb& c = pixels[row * w + col];
        unsigned char* p = out + 3 * ((h - 1 - row) * w + col);
        p[0] = byte(c.r), p[1] = byte(c.g), p[2] = byte(c.b);
      }
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputData(data);
    return write_png_bytes(*writer, tmp);
  });
}

void write_atomically(const std::string& path, const char* fn,
                      const std::function<std::string(const std::string& tmp)>& write) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  if (target.filename().empty()) {
    throw InvalidInput(std::string(fn) + ": '" + path + "' names no file");
  }
  // A hidden name beside path, unique to this process and call (appended piece by piece:
  // GCC 12's -Wrestrict misfires on a chain of string concatenations here).
  std::string name(".");
  name.append(target.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(counter++));
  const std::string tmp = (target.parent_path() / name).string();
  {
    // Probing first gives a clear message (VTK's writers only set an error code and print).
    errno = 0;
    std::ofstream probe(tmp, std::ios::binary | std::ios::trunc);
    if (!probe) {
      const int e = errno;
      throw InvalidInput(std::string(fn) + ": cannot write '" + path + "'" +
                         (e != 0 ? std::string(": ") + std::strerror(e) : std::string()));
    }
  }
  std::string problem;
  try {
    problem = write(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  if (problem.empty()) fs::rename(tmp, target, ec);
  if (!problem.empty() || ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InvalidInput(std::string(fn) + ": could not write '" + path +
                       "': " + (problem.empty() ? ec.message() : problem));
  }
}

}  // namespace snell::detail
