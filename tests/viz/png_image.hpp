#pragma once
// A PNG read back with VTK for the viz tests: its size, its number of components and every
// pixel's first three components (0–255).
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace snell_test {

struct Image {
  int width = 0, height = 0, components = 0;
  std::vector<std::array<int, 3>> pixels;  // row-major from the bottom row (VTK's order)
  std::array<int, 3> at(int x, int y) const { return pixels[static_cast<std::size_t>(y * width + x)]; }
};

inline Image read_png(const std::string& path) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  Image out;
  out.width = dims[0];
  out.height = dims[1];
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (scalars == nullptr) return out;
  out.components = scalars->GetNumberOfComponents();
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i) {
    std::array<int, 3> p{};
    for (int k = 0; k < 3 && k < out.components; ++k) {
      p[static_cast<std::size_t>(k)] = static_cast<int>(scalars->GetComponent(i, k));
    }
    out.pixels.push_back(p);
  }
  return out;
}

}  // namespace snell_test
