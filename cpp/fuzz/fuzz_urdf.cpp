// libFuzzer target: URDF text (spec/CONVENTIONS.md §6.4, §8.1) through diffkin::urdf::from_urdf,
// with base and tip empty (the root and the only leaf), and again between the first two link
// names of the text (either way round); FK and the Jacobians of what it accepts.
#include "harness.hpp"

#include <vector>

namespace {

/// The values of the first `count` name attributes of <link> elements, found by a plain scan
/// (the text need not be XML).
std::vector<std::string> link_names(const std::string& text, std::size_t count) {
  std::vector<std::string> names;
  for (std::size_t at = text.find("<link"); at != std::string::npos && names.size() < count;
       at = text.find("<link", at + 1)) {
    const std::size_t end = text.find('>', at);
    const std::size_t name = text.find("name=", at);
    if (name == std::string::npos || (end != std::string::npos && name > end) || name + 6 > text.size()) continue;
    const char quote = text[name + 5];
    if (quote != '"' && quote != '\'') continue;
    const std::size_t close = text.find(quote, name + 6);
    if (close == std::string::npos) break;
    names.push_back(text.substr(name + 6, close - name - 6));
  }
  return names;
}

void read(const std::string& text, const std::string& base, const std::string& tip) {
  diffkin_fuzz::expect_only_diffkin_errors("from_urdf", [&] {
    const diffkin::Robot robot = diffkin::urdf::from_urdf(text, base, tip, "<fuzz>");
    diffkin_fuzz::evaluate(robot, "from_urdf");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  read(text, "", "");
  const std::vector<std::string> names = link_names(text, 2);
  if (names.size() == 2) {
    read(text, names[0], names[1]);
    read(text, names[1], names[0]);
  }
  return 0;
}
