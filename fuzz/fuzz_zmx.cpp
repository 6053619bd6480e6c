// libFuzzer target: the Zemax .zmx reader (read_zmx and its conversion read_zmx_lens).
#include "fuzz_support.hpp"

#include <snell/geometry/zmx_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  snell::fuzz::with_temp_file(data, size, ".zmx", [](const std::string& path) {
    (void)snell::read_zmx_lens(path);
  });
  return 0;
}
