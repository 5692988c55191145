// libFuzzer target: a model file's text (spec/CONVENTIONS.md §8, §8.1), read as diffkin::load_json
// reads it (io_detail::parse, then from_json), and FK and the Jacobians of what it accepts.
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  diffkin_fuzz::expect_only_diffkin_errors("load_json", [&] {
    const diffkin::Robot robot = diffkin::load_json(text, "<fuzz>");
    diffkin_fuzz::evaluate(robot, "load_json");
  });
  return 0;
}
