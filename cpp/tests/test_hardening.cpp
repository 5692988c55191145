// Hostile input (spec/CONVENTIONS.md §8, §8.1): numbers under any locale, files that are not
// regular files, JSON text by the strict rules, exported URDFs with any names, long URDF
// chains, and joint values beyond 1e100.
#include <fcntl.h>
#include <sys/stat.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <chrono>
#include <clocale>
#include <cstdlib>
#include <functional>
#include <future>
#include <locale>
#include <map>
#include <memory>
#include <thread>

#include "support.hpp"

namespace diffkin::test {
namespace {

namespace fs = std::filesystem;

const std::string kJoints = R"([{"type": "revolute", "a": 0.5, "alpha": 0.3, "d": 0.1, "theta": 0.0},
  {"type": "revolute", "a": 0.4, "alpha": 0.3, "d": 0.1, "theta": 0.0},
  {"type": "prismatic", "a": 0.0, "alpha": 0.0, "d": 0.2, "theta": 0.1}])";

std::string dh_model(const std::string& extra = "") {
  return R"({"dh": {"convention": "standard", "joints": )" + kJoints + "}" + extra + "}";
}

std::string code_of_text(const std::string& text) {
  try {
    load_json(text, "odd.json");
  } catch (const Error& e) {
    return e.code();
  }
  return "no error";
}

std::string message_of_text(const std::string& text) {
  try {
    load_json(text, "odd.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// Whether every byte of `text` is printable ASCII.
bool printable_ascii(const std::string& text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

const std::string kUrdf = R"(<robot name="three"><link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0.125 -0.5 0.3" rpy="0.1 0.25 0.3"/>
    <axis xyz="0 0.6 0.8"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="b" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0.05" rpy="0 0.5 0"/>
    <axis xyz="1 0 0"/><limit lower="-0.25" upper="0.75" effort="1" velocity="1"/></joint>
  <joint name="flange" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0 0 0.15" rpy="0 0 1.5"/></joint></robot>)";

/// The first locale with a decimal comma that this machine has, set for the C and the C++
/// library until the end of the scope; none leaves both as they were.
class CommaLocale {
 public:
  CommaLocale() : saved_c_(std::setlocale(LC_ALL, nullptr)), saved_cpp_(std::locale()) {
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "fr_FR.utf8", "fr_FR", "nl_NL.UTF-8",
                             "it_IT.UTF-8", "es_ES.UTF-8", "ru_RU.UTF-8", "pt_BR.UTF-8"}) {
      if (!std::setlocale(LC_ALL, name)) continue;
      if (std::string(std::localeconv()->decimal_point) != ",") continue;
      try {
        std::locale::global(std::locale(name));
      } catch (const std::runtime_error&) {
        continue;
      }
      name_ = name;
      return;
    }
    std::setlocale(LC_ALL, saved_c_.c_str());
  }
  ~CommaLocale() {
    std::setlocale(LC_ALL, saved_c_.c_str());
    std::locale::global(saved_cpp_);
  }
  const std::string& name() const { return name_; }

 private:
  std::string saved_c_;
  std::locale saved_cpp_;
  std::string name_;
};

void expect_same_robot(const Robot& actual, const Robot& expected, double tol, const std::string& what) {
  ASSERT_EQ(actual.dof(), expected.dof()) << what;
  Eigen::VectorXd q(expected.dof());
  for (int i = 0; i < q.size(); ++i) q[i] = 0.1 * (i + 1);
  for (const Eigen::VectorXd& at : {Eigen::VectorXd(Eigen::VectorXd::Zero(q.size())), q}) {
    expect_near(fk(actual, at), fk(expected, at), tol, what + " fk");
    for (Frame frame : {Frame::Space, Frame::Body, Frame::Hybrid}) {
      expect_near(jacobian(actual, at, frame), jacobian(expected, at, frame), tol, what + " jacobian");
    }
  }
}

TEST(Hardening, UrdfNumbersAreReadAsCSpellsThem) {
  double value = -1.0;
  EXPECT_TRUE(io_detail::parse_double("0.5", value));
  EXPECT_EQ(value, 0.5);
  EXPECT_TRUE(io_detail::parse_double("+2.5e-1", value));
  EXPECT_EQ(value, 0.25);
  EXPECT_TRUE(io_detail::parse_double("-.5E1", value));
  EXPECT_EQ(value, -5.0);
  EXPECT_TRUE(io_detail::parse_double("7.", value));
  EXPECT_EQ(value, 7.0);
  EXPECT_TRUE(io_detail::parse_double("0.1", value));
  EXPECT_EQ(value, 0.1);
  // Below the smallest subnormal: 0 (with its sign); beyond the double range: infinite.
  EXPECT_TRUE(io_detail::parse_double("1e-400", value));
  EXPECT_EQ(value, 0.0);
  EXPECT_TRUE(io_detail::parse_double("-0.000000000000000000001e-2147483649", value));
  EXPECT_TRUE(value == 0.0 && std::signbit(value));
  EXPECT_TRUE(io_detail::parse_double("4.9406564584124654e-324", value));
  EXPECT_EQ(value, std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(io_detail::parse_double("1e400", value));
  EXPECT_EQ(value, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(io_detail::parse_double("-12345678901234567890e300", value));
  EXPECT_EQ(value, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(io_detail::parse_double("0.0000000001e315", value));
  EXPECT_EQ(value, 1e305);
  EXPECT_TRUE(io_detail::parse_double("nan", value));
  EXPECT_TRUE(std::isnan(value));
  EXPECT_TRUE(io_detail::parse_double("-Infinity", value));
  EXPECT_EQ(value, -std::numeric_limits<double>::infinity());
  // Not numbers in C's spelling: a decimal comma, C99's hexadecimal floats, fragments.
  for (const char* text : {"0,5", "1,0", "0x1p3", "0X10", "", ".", "+", "-", "e5", "1e", "1e+", "1.2.3", "1e5.0", "+-1",
                           "--1", " 1", "1 ", "1_000", "١"}) {
    EXPECT_FALSE(io_detail::parse_double(text, value)) << "\"" << text << "\"";
  }
  try {
    urdf::from_urdf(std::string(kUrdf).replace(kUrdf.find("0.125"), 5, "0,125"), "", "", "comma.urdf");
    FAIL() << "a decimal comma was read as a number";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "wrong_type");
    EXPECT_NE(std::string(e.what()).find("comma.urdf: joint \"a\" <origin> xyz"), std::string::npos) << e.what();
  }
  try {
    urdf::from_urdf(std::string(kUrdf).replace(kUrdf.find("0.125"), 5, "0x1p3"), "", "", "hex.urdf");
    FAIL() << "a hexadecimal float was read as a number";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), "wrong_type") << e.what();
  }
}

TEST(Hardening, UrdfAndExportIgnoreTheLocale) {
  const Robot in_c = urdf::from_urdf(kUrdf);
  const std::string urdf_in_c = to_urdf(in_c), json_in_c = to_json(in_c).dump();
  const CommaLocale locale;
  if (locale.name().empty()) {
    GTEST_SKIP() << "no locale with a decimal comma is installed (tried de_DE.UTF-8, fr_FR.UTF-8, ...); "
                    "UrdfNumbersAreReadAsCSpellsThem checks the parser alone";
  }
  ASSERT_EQ(std::string(std::localeconv()->decimal_point), ",") << locale.name();
  // The same robot from the same text, "0.125" read as 0.125, not 0 or an error.
  const Robot in_locale = urdf::from_urdf(kUrdf);
  expect_same_robot(in_locale, in_c, 0.0, locale.name());
  EXPECT_EQ(in_locale.joint_info()[1].lower, -0.25);
  EXPECT_EQ(in_locale.joint_info()[1].upper, 0.75);
  // "0,125" is no number in any locale.
  EXPECT_THROW(urdf::from_urdf(std::string(kUrdf).replace(kUrdf.find("0.125"), 5, "0,125")), Error);
  // Export writes the same text, which reads back as the same robot.
  EXPECT_EQ(to_urdf(in_locale), urdf_in_c);
  EXPECT_EQ(to_json(in_locale).dump(), json_in_c);
  expect_same_robot(urdf::from_urdf(to_urdf(in_locale), "base_link", "tool0"), in_c, 1e-12, "exported");
  expect_same_robot(load_json(to_json(in_locale).dump()), in_c, 1e-12, "exported model");
}

/// What load(path) throws, from another thread: a hang shows as "timed out" after 10 s,
/// and `unblock` (when given) then frees the thread.
std::string load_error(const std::string& path, const std::function<void()>& unblock = {}) {
  auto result = std::make_shared<std::promise<std::string>>();
  std::future<std::string> answer = result->get_future();
  std::thread([path, result] {
    try {
      load(path);
      result->set_value("no error");
    } catch (const Error& e) {
      result->set_value(std::string(e.code()) + ": " + e.what());
    }
  }).detach();
  if (answer.wait_for(std::chrono::seconds(10)) == std::future_status::ready) return answer.get();
  if (unblock) unblock();
  return "timed out";
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("diffkin-hardening-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Hardening, FilesThatAreNotRegularFilesAreRefused) {
  const fs::path dir = scratch_dir("files");
  // A directory, named as a model file and as a URDF.
  fs::create_directory(dir / "robot.json");
  std::string error = load_error((dir / "robot.json").string());
  EXPECT_EQ(error.rfind("io_error: " + (dir / "robot.json").string() + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("directory"), std::string::npos) << error;
  std::ofstream(dir / "urdf_dir.json") << R"({"urdf": {"path": "robot.json"}})";
  error = load_error((dir / "urdf_dir.json").string());
  EXPECT_EQ(error.rfind("io_error: ", 0), 0u) << error;
  EXPECT_NE(error.find("directory"), std::string::npos) << error;
  // A FIFO that nobody writes: opening it to read would wait for a writer.
  const fs::path fifo = dir / "robot.urdf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto unblock = [&] {
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  };
  error = load_error(fifo.string(), unblock);
  EXPECT_EQ(error.rfind("io_error: " + fifo.string() + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("FIFO"), std::string::npos) << error;
  // The same FIFO named by a model's urdf.path, and through a link.
  std::ofstream(dir / "fifo_model.json") << R"({"urdf": {"path": "robot.urdf"}})";
  error = load_error((dir / "fifo_model.json").string(), unblock);
  EXPECT_EQ(error.rfind("io_error: ", 0), 0u) << error;
  EXPECT_NE(error.find("FIFO"), std::string::npos) << error;
  fs::create_symlink(fifo, dir / "link.urdf");
  error = load_error((dir / "link.urdf").string(), unblock);
  EXPECT_NE(error.find("FIFO"), std::string::npos) << error;
  // A device that never ends.
  if (fs::exists("/dev/zero")) {
    fs::create_symlink("/dev/zero", dir / "zero.json");
    error = load_error((dir / "zero.json").string());
    EXPECT_EQ(error.rfind("io_error: ", 0), 0u) << error;
    EXPECT_NE(error.find("device"), std::string::npos) << error;
    std::ofstream(dir / "zero_model.json") << R"({"urdf": {"path": "/dev/zero"}})";
    error = load_error((dir / "zero_model.json").string());
    EXPECT_EQ(error.rfind("io_error: ", 0), 0u) << error;
    EXPECT_NE(error.find("/dev/zero"), std::string::npos) << error;
  }
  // A regular file through a link loads.
  std::ofstream(dir / "real.json") << dh_model();
  fs::create_symlink(dir / "real.json", dir / "alias.json");
  EXPECT_EQ(load((dir / "alias.json").string()).dof(), 3);
  fs::remove_all(dir);
}

TEST(Hardening, FilesOver64MiBAreRefused) {
  const fs::path dir = scratch_dir("size");
  const fs::path big = dir / "big.json";
  std::ofstream(big) << dh_model();
  fs::resize_file(big, (std::uintmax_t(64) << 20) + 1);  // sparse: no disk used
  const std::string error = load_error(big.string());
  EXPECT_EQ(error.rfind("io_error: " + big.string() + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("64 MiB"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(Hardening, JsonDuplicateKeysAreRefusedByName) {
  const std::string text = R"({"dh": {"convention": "standard", "joints": [{"type": "revolute", "a": 0.5, "alpha": 0.3,
    "d": 0.1, "theta": 0.0}, {"type": "revolute", "a": 0.4, "alpha": 0.3, "d": 0.1, "theta": 0.0, "alpha": 0.2}]}})";
  EXPECT_EQ(code_of_text(text), "json_syntax");
  const std::string message = message_of_text(text);
  EXPECT_NE(message.find("odd.json: dh.joints[1]: the key \"alpha\" is given twice"), std::string::npos) << message;
  EXPECT_EQ(code_of_text(R"({"name": "x", "name": "x", )" + dh_model().substr(1)), "json_syntax");
  // The same key in two objects, or as a value, is no duplicate.
  EXPECT_EQ(code_of_text(R"({"name": "dh", "source": "dh", )" + dh_model().substr(1)), "no error");
}

TEST(Hardening, JsonNestedDeeperThan64IsRefused) {
  // The model object is level 1; "source" must be a string, so a list there is wrong_type
  // as long as the nesting itself is allowed.
  const auto nested = [](int levels) {
    return R"({"source": )" + std::string(levels - 1, '[') + std::string(levels - 1, ']') + ", " + dh_model().substr(1);
  };
  EXPECT_EQ(code_of_text(nested(64)), "wrong_type");
  EXPECT_EQ(code_of_text(nested(65)), "json_syntax");
  EXPECT_NE(message_of_text(nested(65)).find("nested deeper than 64"), std::string::npos)
      << message_of_text(nested(65));
  EXPECT_EQ(code_of_text(std::string(100000, '[') + std::string(100000, ']')), "json_syntax");
  EXPECT_EQ(code_of_text(std::string(100000, '[')), "json_syntax");
}

TEST(Hardening, JsonTextMustBeUtf8AndMessagesQuoteNoRawBytes) {
  for (const std::string& bad : {std::string("\xff"), std::string("\xc3\x28"), std::string("\xed\xa0\x80"),
                                 std::string("\xf4\x90\x80\x80"), std::string("\xc0\xaf"), std::string("a\x01")}) {
    const std::string text = R"({"name": ")" + bad + R"(", )" + dh_model().substr(1);
    EXPECT_EQ(code_of_text(text), "json_syntax");
    EXPECT_TRUE(printable_ascii(message_of_text(text))) << message_of_text(text);
  }
  for (const char* escape : {"\\ud800", "\\udc00", "\\ud800\\u0041", "\\udbff\\ud800"}) {
    EXPECT_EQ(code_of_text(R"({"name": ")" + std::string(escape) + R"(", )" + dh_model().substr(1)), "json_syntax")
        << escape;
  }
  EXPECT_EQ(code_of_text(R"({"name": "\ud83e\udd16 \u00e9", )" + dh_model().substr(1)), "no error");
  // A name that came as valid UTF-8 is quoted with its bytes escaped.
  const std::string message = message_of_text(R"({"dh": {"convention": "stándard", "joints": )" + kJoints + "}}");
  EXPECT_NE(message.find("st\\xc3\\xa1ndard"), std::string::npos) << message;
  EXPECT_TRUE(printable_ascii(message)) << message;
}

TEST(Hardening, OneByteOrderMarkIsSkipped) {
  const std::string bom = "\xef\xbb\xbf";
  expect_same_robot(load_json(bom + dh_model()), load_json(dh_model()), 0.0, "json bom");
  EXPECT_EQ(code_of_text(bom + bom + dh_model()), "json_syntax");
  expect_same_robot(urdf::from_urdf(bom + kUrdf), urdf::from_urdf(kUrdf), 0.0, "urdf bom");
  const fs::path dir = scratch_dir("bom");
  std::ofstream(dir / "bom.urdf") << bom << kUrdf;
  std::ofstream(dir / "bom.json") << bom << R"({"urdf": {"path": "bom.urdf"}})";
  expect_same_robot(load((dir / "bom.json").string()), urdf::from_urdf(kUrdf), 0.0, "urdf bom file");
  fs::remove_all(dir);
}

TEST(Hardening, JsonNumbersOfAnySpelling) {
  const auto number = [](const std::string& text) {
    return io_detail::ModelReader("n.json", "").number(io_detail::parse(text, "n.json"), "x");
  };
  const auto code = [&](const std::string& text) {
    try {
      number(text);
    } catch (const Error& e) {
      return e.code();
    }
    return std::string("no error");
  };
  EXPECT_EQ(number("2"), 2.0);
  EXPECT_EQ(number("-0"), 0.0);
  EXPECT_EQ(number("1e-2147483649"), 0.0);
  EXPECT_EQ(number("-1e-400"), 0.0);
  EXPECT_EQ(number("18446744073709551615"), 18446744073709551616.0);  // the largest uint64, nearest double 2^64
  EXPECT_EQ(number("18446744073709551616"), 18446744073709551616.0);  // 2^64, beyond it
  EXPECT_EQ(number("-9223372036854775809"), -9223372036854775808.0);
  EXPECT_EQ(number("9007199254740993"), 9007199254740992.0);  // 2^53 + 1: the nearest double, ties to even
  EXPECT_EQ(number("1" + std::string(300, '0')), 1e300);
  EXPECT_EQ(number("0." + std::string(600, '0') + "1e600"), 0.1);
  EXPECT_EQ(code("1e400"), "non_finite");
  EXPECT_EQ(code("-1e2147483648"), "non_finite");
  EXPECT_EQ(code("1" + std::string(399, '0')), "non_finite");
  EXPECT_EQ(code("-" + std::string(5000, '9')), "non_finite");
  EXPECT_EQ(code("true"), "wrong_type");
  EXPECT_EQ(code("null"), "wrong_type");
  EXPECT_EQ(code("\"0.1\""), "wrong_type");
}

TEST(Hardening, EnumerationsOfAnotherTypeAreWrongType) {
  const auto with = [](const std::string& from, const std::string& to) {
    std::string text = dh_model();
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_EQ(code_of_text(with(R"("standard")", "2")), "wrong_type");
  EXPECT_EQ(code_of_text(with(R"("prismatic")", "null")), "wrong_type");
  EXPECT_EQ(code_of_text(dh_model(R"(, "angle_unit": ["deg"])")), "wrong_type");
  EXPECT_EQ(code_of_text(
                R"({"poe": {"form": {}, "screws": [[0,0,1,0,0,0]], "M": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}})"),
            "wrong_type");
  EXPECT_EQ(code_of_text(with(R"("standard")", R"("Standard")")), "unknown_convention");
}

/// A robot whose names need escaping in XML: quotes, angle brackets, ampersands, apostrophes,
/// whitespace, a name that looks like markup, and one equal to the exporter's fixed joint.
Robot robot_with_odd_names() {
  std::vector<DHJoint> joints = {{JointType::Revolute, 0.5, 0.3, 0.1, 0.0},
                                 {JointType::Prismatic, 0.1, -0.4, 0.2, 0.3},
                                 {JointType::Revolute, 0.4, 0.2, 0.1, 0.5},
                                 {JointType::Revolute, 0.2, 0.7, 0.0, 0.1},
                                 {JointType::Prismatic, 0.0, 0.5, 0.3, 0.0}};
  std::vector<JointInfo> info(joints.size());
  info[0].name = "shoulder\" type=\"fixed";
  info[0].lower = -1.5, info[0].upper = 2.0;
  info[1].name = "<slide> & 'go'";
  info[2].name = "a&amp;b&lt;\"'<>";
  info[3].name = "tool0_fixed";
  info[3].mimic = Mimic{0, -0.5, 0.25};
  info[4].name = "tab\tnew\nline\r\x01";
  info[4].lower = -0.1, info[4].upper = 0.3;
  return Robot::from_dh(joints, DHConvention::Standard).with_joint_info(info).with_name("r\"<&>'");
}

TEST(Hardening, ExportedUrdfRoundTripsAnyName) {
  const Robot robot = robot_with_odd_names();
  const std::string text = to_urdf(robot);
  const Robot again = urdf::from_urdf(text, "base_link", "tool0");
  EXPECT_EQ(again.name(), robot.name());
  ASSERT_EQ(again.chain_size(), robot.chain_size());
  for (int i = 0; i < robot.chain_size(); ++i) {
    EXPECT_EQ(again.joint_info()[i].name, robot.joint_info()[i].name) << i;
    EXPECT_EQ(again.chain_joint_type(i), robot.chain_joint_type(i)) << i;
  }
  ASSERT_TRUE(again.joint_info()[3].mimic.has_value());
  EXPECT_EQ(again.joint_info()[3].mimic->leader, 0);
  expect_same_robot(again, robot, 1e-12, "odd names");
}

TEST(Hardening, ExportedUrdfLimits) {
  const Robot robot = robot_with_odd_names();
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(to_urdf(robot).c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, const tinyxml2::XMLElement*> joints;
  for (const auto* e = doc.RootElement()->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    ASSERT_TRUE(joints.emplace(e->Attribute("name"), e).second) << "two joints named " << e->Attribute("name");
  }
  ASSERT_EQ(joints.size(), 6u);
  const auto type = [&](int i) { return std::string(joints.at(robot.joint_info()[i].name)->Attribute("type")); };
  const auto limit = [&](int i) { return joints.at(robot.joint_info()[i].name)->FirstChildElement("limit"); };
  // spec/CONVENTIONS.md §8: a revolute or prismatic joint gets lower, upper, and effort and
  // velocity of 1e9; a revolute joint without limits is continuous; a prismatic one gets ±1e9,
  // and so does a revolute one without limits that follows a limited joint (joint 3 of joint 0:
  // Pinocchio couples no continuous joint to a revolute one).
  EXPECT_EQ(type(0), "revolute");
  EXPECT_EQ(type(1), "prismatic");
  EXPECT_EQ(type(2), "continuous");
  EXPECT_EQ(type(3), "revolute");
  EXPECT_EQ(type(4), "prismatic");
  EXPECT_EQ(limit(2), nullptr);
  ASSERT_NE(limit(3), nullptr);
  EXPECT_EQ(limit(3)->DoubleAttribute("lower"), -1e9);
  EXPECT_EQ(limit(3)->DoubleAttribute("upper"), 1e9);
  for (int i : {0, 1, 3, 4}) {
    ASSERT_NE(limit(i), nullptr) << i;
    EXPECT_EQ(limit(i)->DoubleAttribute("effort"), 1e9) << i;
    EXPECT_EQ(limit(i)->DoubleAttribute("velocity"), 1e9) << i;
  }
  EXPECT_EQ(limit(0)->DoubleAttribute("lower"), -1.5);
  EXPECT_EQ(limit(0)->DoubleAttribute("upper"), 2.0);
  EXPECT_EQ(limit(1)->DoubleAttribute("lower"), -1e9);
  EXPECT_EQ(limit(1)->DoubleAttribute("upper"), 1e9);
  EXPECT_EQ(limit(4)->DoubleAttribute("lower"), -0.1);
  EXPECT_EQ(limit(4)->DoubleAttribute("upper"), 0.3);
  const Robot again = urdf::from_urdf(to_urdf(robot), "base_link", "tool0");
  EXPECT_EQ(again.joint_info()[1].lower, -1e9);
  EXPECT_EQ(again.joint_info()[1].upper, 1e9);
  EXPECT_TRUE(std::isinf(again.joint_info()[2].lower) && std::isinf(again.joint_info()[2].upper));
}

TEST(Hardening, ExportedUrdfPassesCheckUrdf) {
  if (std::system("command -v check_urdf >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "check_urdf (Debian's liburdfdom-tools) is not installed";
  }
  const fs::path dir = scratch_dir("check_urdf");
  for (const Robot& robot : {robot_with_odd_names(), load("ur5"), load("panda")}) {
    const fs::path path = dir / "exported.urdf";
    std::ofstream(path) << to_urdf(robot);
    EXPECT_EQ(std::system(("check_urdf '" + path.string() + "' >/dev/null").c_str()), 0) << robot.name();
  }
  fs::remove_all(dir);
}

TEST(Hardening, DefaultTipOfALongChainWhoseNamesSortAgainstIt) {
  // Joint and link names sort in the reverse of the chain's order.
  const int n = 20000;
  const auto padded = [](int k) {
    std::string digits = std::to_string(k);
    return std::string(6 - digits.size(), '0') + digits;
  };
  std::string text = "<robot name=\"long\">\n";
  for (int i = 0; i <= n; ++i) text += "<link name=\"l" + padded(n - i) + "\"/>\n";
  for (int i = 0; i < n; ++i) {
    text += "<joint name=\"j" + padded(n - i) + "\" type=\"continuous\"><parent link=\"l" + padded(n - i) +
            "\"/><child link=\"l" + padded(n - i - 1) +
            "\"/><origin xyz=\"0 0 0.001\"/><axis xyz=\"0 0 1\"/></joint>\n";
  }
  text += "</robot>\n";
  const auto start = std::chrono::steady_clock::now();
  const Robot robot = urdf::from_urdf(text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(robot.dof(), n);
  EXPECT_EQ(robot.joint_info().front().name, "j" + padded(n));
  EXPECT_EQ(robot.link_names().back(), "l" + padded(0));
  EXPECT_NEAR(fk(robot, Eigen::VectorXd::Zero(n))(2, 3), n * 0.001, 1e-6);
  EXPECT_LT(seconds, 5.0) << "a sanity bound: finding the tip must not be quadratic";
}

TEST(Hardening, JointValuesBeyond1e100AreOutOfRange) {
  const Robot robot = load_json(dh_model());
  Workspace ws(robot);
  Matrix6Xd J(6, 3);
  const auto single = [&](const Eigen::Vector3d& q) {
    try {
      robot.jacobian(q, Frame::Space, ws, J);
      robot.fk(q, ws);
    } catch (const Error& e) {
      return std::string(e.code()) + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_EQ(single(Eigen::Vector3d(0.1, 0.2, 1e300)).rfind("out_of_range: q[2]: ", 0), 0u)
      << single(Eigen::Vector3d(0.1, 0.2, 1e300));
  EXPECT_EQ(single(Eigen::Vector3d(-2e100, 0, 0)).rfind("out_of_range: q[0]: ", 0), 0u);
  EXPECT_EQ(single(Eigen::Vector3d(std::nextafter(1e100, 2e100), 0, 0)).rfind("out_of_range", 0), 0u);
  EXPECT_EQ(single(Eigen::Vector3d(0, -std::numeric_limits<double>::max(), 0)).rfind("out_of_range: q[1]", 0), 0u);
  EXPECT_EQ(single(Eigen::Vector3d(0, 0, 1e100)), "no error");  // at the bound
  EXPECT_EQ(single(Eigen::Vector3d(1e100, 0, -1e100)), "no error");
  EXPECT_EQ(single(Eigen::Vector3d(1e200, std::nan(""), 0)).rfind("out_of_range: q[0]", 0), 0u);  // the first wins
  EXPECT_EQ(single(Eigen::Vector3d(0, std::nan(""), 1e200)).rfind("non_finite: q[1]", 0), 0u);
  // Batches name the configuration and the joint, in every batched call.
  const std::size_t N = 37;
  std::vector<double> Q(N * 3, 0.25), T(N * 16), J_out(N * 18);
  const auto batch = [&](int which) {
    try {
      if (which == 0) robot.fk_batch(Q.data(), N, T.data());
      if (which == 1) robot.jacobian_batch(Q.data(), N, Frame::Body, J_out.data(), T.data());
      if (which == 2)
        robot.jacobians_batch(Q.data(), N, Frame::Hybrid, robot.link_frames(), std::vector<double>(N * 3 * 18).data());
    } catch (const Error& e) {
      return std::string(e.code()) + ": " + e.what();
    }
    return std::string("no error");
  };
  for (int which = 0; which < 3; ++which) {
    EXPECT_EQ(batch(which), "no error");
    Q[35 * 3 + 2] = -1e300;
    EXPECT_EQ(
        batch(which).rfind("out_of_range: q[35][2]: expected a joint value of magnitude at most 1e100, got -1e+300", 0),
        0u)
        << batch(which);
    Q[3 * 3 + 1] = INFINITY;
    EXPECT_EQ(batch(which).rfind("non_finite: q[3][1]: expected a finite joint value", 0), 0u) << batch(which);
    Q[0] = 1e101;
    EXPECT_EQ(batch(which).rfind("out_of_range: q[0][0]", 0), 0u) << batch(which);
    std::fill(Q.begin(), Q.end(), 1e100);
    EXPECT_EQ(batch(which), "no error");
    std::fill(Q.begin(), Q.end(), 0.25);
  }
}

}  // namespace
}  // namespace diffkin::test
