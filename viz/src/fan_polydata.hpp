#pragma once
// Private to snell::viz: a RayFan as vtkPolyData (shared by the VTP writer and the scene builder),
// the fan and option checks every entry point makes, and atomic file writes.
#include <snell/viz/ray_fan.hpp>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

class vtkPNGWriter;
class vtkRenderWindow;

#include <functional>
#include <vector>
#include <string>

namespace snell::detail {

/// Throws snell::InvalidInput("<fn>: <problem>") when ray_fan_problem() finds one.
void require_drawable(const RayFan& fan, const char* fn);

/// The polydata of vtp.hpp: points (double), one polyline per ray then one line per interface,
/// point data wavelength_nm, weight, depth, color; cell data kind.
vtkSmartPointer<vtkPolyData> rays_polydata(const RayFan& fan);

/// A surface as triangles (double points) with field data name, display_color and opacity.
vtkSmartPointer<vtkPolyData> surface_polydata(const FanSurface& surface);

/// Writes path atomically: write(tmp) must create the temporary file tmp (beside path) and return
/// an empty string or what went wrong; then tmp is renamed over path. Throws snell::InvalidInput
/// naming fn and path if the directory cannot take a file, write fails or the rename fails (the
/// temporary file is removed).
void write_atomically(const std::string& path, const char* fn,
                      const std::function<std::string(const std::string& tmp)>& write);

/// Encodes what `writer` was given (its input set by the caller) as PNG in memory and writes the
/// bytes to the file tmp: an empty string, or what went wrong (for write_atomically).
std::string write_png_bytes(vtkPNGWriter& writer, const std::string& tmp);

/// Grabs what `window` has rendered (RGB, back buffer) and writes it as PNG to the file tmp
/// (write_png_bytes): an empty string, or what went wrong.
std::string write_window_png(vtkRenderWindow& window, const std::string& tmp);

/// Writes width × height pixels (row-major from the top-left, components in [0, 1], clamped) as
/// an RGB PNG at path, atomically (write_atomically; errors name fn).
void write_pixels_png(const std::string& path, const char* fn, int width, int height,
                      const std::vector<Rgb>& pixels);

}  // namespace snell::detail
