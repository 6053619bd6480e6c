// libFuzzer target: the neutral lens JSON reader (read_neutral_lens), and the solids of what it read.
#include "fuzz_support.hpp"

#include <snell/geometry/lens_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  snell::fuzz::with_temp_file(data, size, ".json", [](const std::string& path) {
    (void)snell::read_neutral_lens(path);
  });
  return 0;
}
