#pragma once
// snell::viz — pictures and files of what core traced. VTK stays behind the compiled layer.
#include <snell/viz/camera_view.hpp>
#include <snell/viz/chart.hpp>
#include <snell/viz/colormap.hpp>
#include <snell/viz/from_trace.hpp>
#include <snell/viz/png.hpp>
#include <snell/viz/ray_fan.hpp>
#include <snell/viz/spot_diagram.hpp>
#include <snell/viz/view.hpp>
#include <snell/viz/vtp.hpp>
#include <snell/viz/window.hpp>
