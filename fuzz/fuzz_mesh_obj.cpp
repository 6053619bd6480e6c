// libFuzzer target: snell::read_mesh on a .obj file (OpenMesh reader plus snell's own format scan).
#include "fuzz_support.hpp"

#include <snell/geometry/mesh_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  snell::fuzz::with_temp_file(data, size, ".obj", [](const std::string& path) {
    snell::MeshFileInfo info;
    (void)snell::read_mesh(path, &info);
  });
  return 0;
}
