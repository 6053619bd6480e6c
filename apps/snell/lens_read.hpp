#pragma once
// apps/snell/lens_read.hpp — a lens file of any form snell reads, by extension (case-insensitive):
// .zmx is Zemax, .lens snell's own format, anything else the neutral JSON form. Shared by
// `snell lens` and `snell design`. The wavelengths (and f-number) the JSON has no field for come
// along. Throws snell::InvalidInput as the readers do.
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>

#include <cctype>
#include <string>
#include <utility>

namespace snell::cli {

inline SnellLens read_lens(const std::string& path) {
  const auto dot = path.find_last_of("./");
  std::string ext = dot != std::string::npos && path[dot] == '.' ? path.substr(dot) : "";
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".lens") return read_snell_lens(path);
  SnellLens z;
  if (ext == ".zmx") {
    ZmxLens zmx = read_zmx(path);
    z.file = std::move(zmx.file);
    z.wavelengths = std::move(zmx.wavelengths);
    z.primary_wavelength = zmx.primary_wavelength;
    z.f_number = zmx.f_number;
  } else {
    z.file = read_neutral_lens(path);
  }
  return z;
}

}  // namespace snell::cli
