// libFuzzer target: the JSON-lines input of `snell refract` and `snell intersect`
// (apps/snell/jsonl.*): the input is split into lines as the commands do (std::getline), each
// non-blank line parsed with both commands' schemas, and a rejected line's message written as the
// commands write it (append_error_line).
#include "fuzz_support.hpp"

#include "jsonl.hpp"

#include <sstream>

using snell::cli::FieldKind;
using snell::cli::RecordParser;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static RecordParser refract({{"d", FieldKind::vec3},
                               {"n", FieldKind::vec3},
                               {"n1", FieldKind::scalar},
                               {"n2", FieldKind::scalar}});
  static RecordParser intersect({{"o", FieldKind::vec3},
                                 {"d", FieldKind::vec3},
                                 {"t_min", FieldKind::scalar, false},
                                 {"t_max", FieldKind::scalar, false}});
  std::istringstream in{std::string(snell::fuzz::as_text(data, size))};
  std::string line, out;
  long long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (snell::cli::is_blank(line)) continue;
    for (RecordParser* parser : {&refract, &intersect}) {
      out.clear();
      try {
        parser->parse(line);
        snell::cli::JsonLine(out, snell::cli::NumberFormat::hex).vec3("d", parser->vec3(1)).end();
      } catch (const snell::InvalidInput& e) {
        snell::cli::append_error_line(out, line_no, e.what());
      }
    }
  }
  return 0;
}
