#pragma once
// snell::design — inverse design: find the parameters that make the optics do what is asked.
// Built on Ceres Solver, which stays behind the compiled layer.
#include <snell/design/index_fit.hpp>
#include <snell/design/lens_design.hpp>
#include <snell/design/refraction_residual.hpp>
#include <snell/design/transverse_ray_residual.hpp>
#include <snell/design/wavefront_residual.hpp>
