// libFuzzer target: scene JSON (parse_scene, the function read_scene calls on the file's text).
// Relative mesh paths resolve against a folder that does not exist, so a scene naming a mesh file
// gets the "cannot read" error rather than whatever happens to lie in the working directory.
#include "fuzz_support.hpp"

#include <snell/geometry/scene_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)snell::parse_scene(snell::fuzz::as_text(data, size), "fuzz.json", "/nonexistent-snell-fuzz");
  } catch (const snell::InvalidInput&) {
  }
  return 0;
}
