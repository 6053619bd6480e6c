#pragma once
// apps/snell/lens_pictures.hpp — the pictures of `snell lens` (--spot, --layout): the viz side of
// the command, kept apart from cmd_lens.cpp's figures and tables.
#include <snell/core/lens_analysis.hpp>
#include <snell/geometry/lens_file.hpp>

#include <string>
#include <utility>
#include <vector>

namespace snell::cli {

/// Whether --layout can render here (an X server for VTK's window).
bool layout_rendering_available();

/// Writes the spot diagram to spot_png and the layout to layout_png (each skipped when empty).
/// beams: the primary wavelength's beam of every field, in the file's order; pupil: the points
/// spot() traced; figures: spot()'s figures per field. Returns an empty string, or what went wrong.
std::string write_lens_pictures(const LensFile& file, const std::vector<Beam>& beams,
                                const std::vector<PupilPoint>& pupil,
                                const std::vector<SpotFigures>& figures, const std::string& spot_png,
                                const std::string& layout_png);

}  // namespace snell::cli
