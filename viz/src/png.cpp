// write_ray_fan_png(): the shared scene (scene_builder.hpp) in an off-screen window ->
// vtkWindowToImageFilter -> vtkPNGWriter, encoded in memory -> a temporary file -> renamed.
#include <snell/core/error.hpp>
#include <snell/viz/png.hpp>

#include "fan_polydata.hpp"
#include "scene_builder.hpp"

#include <vtkNew.h>
#include <vtkRenderWindow.h>

#include <cstdlib>
#include <string>

namespace snell {

bool offscreen_rendering_available() {
  // Creating the window object does not open a display; only Render() does.
  vtkNew<vtkRenderWindow> window;
  if (std::string(window->GetClassName()) == "vtkXOpenGLRenderWindow") {
    const char* display = std::getenv("DISPLAY");
    return display != nullptr && *display != '\0';
  }
  return true;  // EGL, OSMesa, Cocoa, Win32: no X server involved
}

void write_ray_fan_png(const RayFan& fan, const std::string& path, const ViewOptions& options) {
  constexpr const char* fn = "write_ray_fan_png";
  detail::require_valid(fan, options, fn);
  detail::require_display(fn);
  detail::write_atomically(path, fn, [&](const std::string& tmp) -> std::string {
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    detail::build_scene(window, fan, options);
    window->Render();

    return detail::write_window_png(*window, tmp);
  });
}

}  // namespace snell
