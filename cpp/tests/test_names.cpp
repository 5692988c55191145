// spec/names.json, the one table of the ids of diffkin's enumerations and of its error codes,
// against the C++ library: each enumeration's table (diffkin::Names) has the table's ids and
// code, both ways, and parses every id; every enum class of the headers has all its values in
// its table; the constants of diffkin::errc are the codes the table lists for C++; the model
// reader takes every id of a model field and refuses another name with the field's code.
#include <diffkin/ik.hpp>
#include <algorithm>
#include <functional>
#include <map>
#include <regex>
#include <set>

#include "support.hpp"

namespace diffkin::test {
namespace {

const nlohmann::json& table() {
  static const nlohmann::json names = read_json_file(DIFFKIN_SPEC_DIR "/names.json");
  return names;
}

std::vector<std::string> ids_of(const nlohmann::json& enumeration) {
  std::vector<std::string> out;
  for (const auto& entry : enumeration.at("ids")) out.push_back(entry.at("id").get<std::string>());
  return out;
}

bool flagged(const nlohmann::json& enumeration, const std::string& id, const std::string& flag) {
  for (const auto& entry : enumeration.at("ids")) {
    if (entry.at("id") == id && entry.contains("flags")) {
      for (const auto& f : entry.at("flags")) {
        if (f == flag) return true;
      }
    }
  }
  return false;
}

/// A name that is no id of the enumeration (every id joined: longer than each), as the other
/// languages' tests make it.
std::string bogus(const nlohmann::json& enumeration) {
  std::string out;
  for (const std::string& id : ids_of(enumeration)) out += id + "_";
  return out + "x";
}

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return "{" + out + "}";
}

/// The same sets, or a message naming what one has and the other lacks.
::testing::AssertionResult same_sets(const std::set<std::string>& in_cpp, const std::set<std::string>& in_table) {
  std::set<std::string> extra, missing;
  for (const std::string& x : in_cpp) {
    if (!in_table.count(x)) extra.insert(x);
  }
  for (const std::string& x : in_table) {
    if (!in_cpp.count(x)) missing.insert(x);
  }
  if (extra.empty() && missing.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not in spec/names.json: " << joined(extra)
                                       << "; in spec/names.json, not in C++: " << joined(missing);
}

/// One C++ table, seen through what the test asks of it.
struct Binding {
  std::string type;                  // as spec/names.json's types.cpp spells it
  std::string code;                  // of a name outside the table
  std::vector<std::string> ids;      // of the table, in its order
  std::vector<std::string> spelled;  // to_string (or simd_level_id) of each entry's value
  std::function<std::string(const std::string&)> parse_then_id;  // throws what parse throws
};

template <class E, std::size_t N>
Binding bind(const std::string& type, const Names<E, N>& names, const char* (*to_string)(E) = nullptr) {
  Binding b{type, names.code, {}, {}, [&names](const std::string& id) { return names.id(names.parse(id, "test")); }};
  for (const Named<E>& entry : names.entries) {
    b.ids.push_back(entry.id);
    b.spelled.push_back(to_string ? to_string(entry.value) : names.id(entry.value));
  }
  return b;
}

const std::vector<Binding>& bindings() {
  static const std::vector<Binding> all = {
      bind("diffkin::Frame", frame_names, analysis::to_string),
      bind("diffkin::Order", order_names, analysis::to_string),
      bind("diffkin::SimdLevel", simd_level_names, simd_level_id),
      bind("diffkin::JointType", joint_type_names, to_string),
      bind("diffkin::DHConvention", dh_convention_names),
      bind("diffkin::PoeForm", poe_form_names),
      bind("diffkin::analysis::Measure", analysis::measure_names, analysis::to_string),
      bind("diffkin::analysis::Part", analysis::part_names, analysis::to_string),
      bind("diffkin::analysis::Representation", analysis::representation_names, analysis::to_string),
      bind("diffkin::analysis::EllipsoidKind", analysis::ellipsoid_kind_names, analysis::to_string),
      bind("diffkin::ik::Secondary", ik::secondary_names, ik::to_string),
  };
  return all;
}

/// The text of every header of the library, by its path under cpp/include/diffkin.
std::vector<std::pair<std::string, std::string>> headers() {
  const std::filesystem::path root = std::filesystem::path(DIFFKIN_SPEC_DIR) / ".." / "cpp" / "include" / "diffkin";
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream file(entry.path());
    std::stringstream text;
    text << file.rdbuf();
    out.emplace_back(std::filesystem::relative(entry.path(), root).string(), text.str());
  }
  EXPECT_GE(out.size(), 10u) << root;
  return out;
}

std::string without_line_comments(const std::string& text) {
  return std::regex_replace(text, std::regex("//[^\n]*"), "");
}

TEST(Names, EveryTableHasTheIdsAndTheCodeOfItsEnumeration) {
  std::set<std::string> bound;
  for (const Binding& b : bindings()) {
    SCOPED_TRACE(b.type);
    bound.insert(b.type);
    const nlohmann::json* enumeration = nullptr;
    for (const auto& [name, e] : table().at("enums").items()) {
      if (e.at("types").value("cpp", "") == b.type) enumeration = &e;
    }
    ASSERT_NE(enumeration, nullptr) << "spec/names.json has no enumeration whose types.cpp is " << b.type;
    EXPECT_EQ(b.code, enumeration->at("code").get<std::string>());
    const std::vector<std::string> listed = ids_of(*enumeration);
    const std::set<std::string> ids_in_cpp(b.ids.begin(), b.ids.end()), ids_in_table(listed.begin(), listed.end());
    EXPECT_TRUE(same_sets(ids_in_cpp, ids_in_table)) << "the ids";
    EXPECT_EQ(ids_in_cpp.size(), b.ids.size()) << "an id listed twice";
    EXPECT_EQ(b.spelled, b.ids) << "to_string is not the table's id";
    for (const std::string& id : listed) {
      try {
        EXPECT_EQ(b.parse_then_id(id), id);
      } catch (const Error& e) {
        ADD_FAILURE() << "the id \"" << id << "\" of spec/names.json does not parse: " << e.what();
      }
    }
    try {
      b.parse_then_id(bogus(*enumeration));
      ADD_FAILURE() << "\"" << bogus(*enumeration) << "\" parses";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), b.code) << e.what();
    }
  }
  std::set<std::string> listed;
  for (const auto& [name, e] : table().at("enums").items()) {
    if (e.at("types").contains("cpp")) listed.insert(e.at("types").at("cpp").get<std::string>());
    const bool in_cpp = std::count(e.at("languages").begin(), e.at("languages").end(), "cpp") > 0;
    EXPECT_TRUE(!in_cpp || e.at("types").contains("cpp") || e.contains("model_field"))
        << name << ": taken by C++, but neither a type nor a model field that this test could check";
  }
  EXPECT_TRUE(same_sets(bound, listed)) << "the enumerations with a C++ type";
}

TEST(Names, EveryEnumClassOfTheHeadersHasATableOfAllItsValues) {
  std::map<std::string, std::size_t> table_sizes;
  for (const Binding& b : bindings()) table_sizes[b.type.substr(b.type.rfind(':') + 1)] = b.ids.size();
  const std::regex declaration(R"(enum\s+class\s+(\w+)(?:\s*:\s*[\w:]+)?\s*\{([^}]*)\})");
  int seen = 0;
  for (const auto& [path, text] : headers()) {
    const std::string code = without_line_comments(text);
    for (std::sregex_iterator m(code.begin(), code.end(), declaration), end; m != end; ++m, ++seen) {
      const std::string name = (*m)[1];
      const std::string body = (*m)[2];
      std::size_t values = 0;
      std::stringstream items(body);
      for (std::string item; std::getline(items, item, ',');) {
        if (item.find_first_not_of(" \t\n") != std::string::npos) ++values;
      }
      ASSERT_TRUE(table_sizes.count(name)) << path << ": enum class " << name << " has no table in this test";
      EXPECT_EQ(values, table_sizes[name])
          << path << ": enum class " << name << " has " << values << " values, its table " << table_sizes[name];
    }
  }
  EXPECT_EQ(seen, static_cast<int>(bindings().size()));
}

TEST(Names, ErrcHoldsTheCodesTheTableListsForCpp) {
  const std::regex block(R"(namespace\s+errc\s*\{([^}]*)\})");
  const std::regex constant(R"re(inline\s+constexpr\s+const\s+char\s*\*\s*(\w+)\s*=\s*"([^"]*)"\s*;)re");
  std::set<std::string> constants;
  for (const auto& [path, text] : headers()) {
    const std::string code = without_line_comments(text);
    for (std::sregex_iterator b(code.begin(), code.end(), block), end; b != end; ++b) {
      const std::string body = (*b)[1];
      for (std::sregex_iterator c(body.begin(), body.end(), constant); c != end; ++c) {
        EXPECT_EQ((*c)[1], (*c)[2]) << path << ": errc::" << (*c)[1] << " is not its own name";
        EXPECT_TRUE(constants.insert((*c)[1]).second) << path << ": errc::" << (*c)[1] << " defined twice";
      }
    }
  }
  std::set<std::string> listed, known;
  for (const char* list : {"error_codes", "other_codes"}) {
    for (const auto& entry : table().at(list)) {
      known.insert(entry.at("code").get<std::string>());
      for (const auto& language : entry.at("languages")) {
        if (language == "cpp") listed.insert(entry.at("code").get<std::string>());
      }
    }
  }
  EXPECT_GE(constants.size(), 30u) << "the headers' errc constants are no longer found";
  EXPECT_TRUE(same_sets(constants, listed)) << "the constants of diffkin::errc";
  for (const Binding& b : bindings()) EXPECT_TRUE(known.count(b.code)) << b.type << ": " << b.code;
}

TEST(Names, SimdLevelOfTakesEveryLevel) {
  const nlohmann::json& levels = table().at("enums").at("simd_level");
  for (const std::string& id : ids_of(levels)) EXPECT_STREQ(simd_level_id(simd_level_of(id)), id.c_str());
  try {
    simd_level_of(bogus(levels));
    ADD_FAILURE() << "\"" << bogus(levels) << "\" is a level";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), levels.at("code").get<std::string>());
  }
}

/// The smallest model that a model field of the table fits into: DH, or PoE for poe fields.
nlohmann::json base_model(const std::string& field) {
  if (field.rfind("/poe/", 0) == 0) {
    return nlohmann::json::parse(R"({"poe": {"form": "space", "screws": [[0, 0, 1, 0, 0, 0]],
        "M": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}})");
  }
  return nlohmann::json::parse(R"({"dh": {"convention": "standard",
      "joints": [{"type": "revolute", "a": 0.5, "alpha": 0, "d": 0, "theta": 0}]}})");
}

TEST(Names, TheModelReaderTakesTheIdsOfEveryModelField) {
  int fields = 0;
  for (const auto& [name, enumeration] : table().at("enums").items()) {
    if (!enumeration.contains("model_field")) continue;
    const std::string field = enumeration.at("model_field");
    const std::string code = enumeration.at("code");
    SCOPED_TRACE(name + " " + field);
    ++fields;
    std::vector<std::string> refused = {bogus(enumeration)};
    for (const std::string& id : ids_of(enumeration)) {
      if (flagged(enumeration, id, "reported_only")) {
        refused.push_back(id);
        continue;
      }
      nlohmann::json model = base_model(field);
      model[nlohmann::json::json_pointer(field)] = id;
      try {
        from_json(model);
      } catch (const Error& e) {
        ADD_FAILURE() << "the model reader refuses \"" << id << "\": " << e.what();
      }
    }
    for (const std::string& id : refused) {
      nlohmann::json model = base_model(field);
      model[nlohmann::json::json_pointer(field)] = id;
      try {
        from_json(model);
        ADD_FAILURE() << "the model reader takes \"" << id << "\"";
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
      }
    }
  }
  EXPECT_GE(fields, 4);
}

}  // namespace
}  // namespace diffkin::test
