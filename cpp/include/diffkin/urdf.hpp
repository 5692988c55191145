// diffkin::urdf: the serial chain between two links of a URDF, read with tinyxml2, and
// a robot written back as URDF. Conventions: spec/CONVENTIONS.md §6.4, §6.5.
#pragma once

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "robot.hpp"

namespace diffkin {
namespace io_detail {

/// Parses one number as C spells it, [+-]digits[.digits][(e|E)[+-]digits] (or inf,
/// infinity, nan in any case), whatever the process's locale: "0,5" is no number. False
/// for anything else. A value below the smallest subnormal reads as 0, one beyond the
/// double range as an infinity.
inline bool parse_double(std::string_view token, double& value) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < token.size() && token[i] >= '0' && token[i] <= '9') ++i;
    return i - from;
  };
  const bool negative = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '+' || token[0] == '-')) ++i;
  std::string word;
  for (std::size_t k = i; k < token.size() && word.size() < 9; ++k)
    word += char(std::tolower(static_cast<unsigned char>(token[k])));
  if (i + word.size() == token.size() && (word == "inf" || word == "infinity" || word == "nan")) {
    value = word == "nan" ? std::numeric_limits<double>::quiet_NaN()
                          : (negative ? -1.0 : 1.0) * std::numeric_limits<double>::infinity();
    return true;
  }
  // The decimal exponent of the leading nonzero digit, to tell overflow from underflow.
  const std::size_t integer_from = i;
  const std::size_t integer = digits();
  long long leading = 0;
  bool nonzero = false;
  for (std::size_t k = integer_from; k < integer_from + integer && !nonzero; ++k) {
    if (token[k] != '0') nonzero = true, leading = static_cast<long long>(integer_from + integer - k) - 1;
  }
  std::size_t fraction = 0;
  if (i < token.size() && token[i] == '.') {
    ++i;
    const std::size_t fraction_from = i;
    fraction = digits();
    for (std::size_t k = fraction_from; k < i && !nonzero; ++k) {
      if (token[k] != '0') nonzero = true, leading = -static_cast<long long>(k - fraction_from) - 1;
    }
  }
  if (integer + fraction == 0) return false;
  long long exponent = 0;
  if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
    ++i;
    const bool exponent_negative = i < token.size() && token[i] == '-';
    if (i < token.size() && (token[i] == '+' || token[i] == '-')) ++i;
    const std::size_t exponent_from = i;
    if (digits() == 0) return false;
    for (std::size_t k = exponent_from; k < i; ++k)
      exponent = std::min(exponent * 10 + (token[k] - '0'), 1000000000000LL);
    if (exponent_negative) exponent = -exponent;
  }
  if (i != token.size()) return false;
  const std::string_view body = token.substr(token[0] == '+' ? 1 : 0);
#if defined(__cpp_lib_to_chars)
  const auto result = std::from_chars(body.data(), body.data() + body.size(), value, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range) {
    value = (negative ? -1.0 : 1.0) * (leading + exponent > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  }
  return result.ec == std::errc() || result.ec == std::errc::result_out_of_range;
#else
  // No std::from_chars for double in this C++ library: strtod, given the locale's decimal point.
  (void)leading;
  std::string text;
  for (const char c : body) text += c == '.' ? std::string(std::localeconv()->decimal_point) : std::string(1, c);
  value = std::strtod(text.c_str(), nullptr);
  return true;
#endif
}

}  // namespace io_detail

namespace urdf {
namespace detail {

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // URDF's default axis
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool has_mimic = false;
  std::string mimic_leader;
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const char* code, const std::string& what) const {
    throw Error(code, io_detail::printable(source_ + ": " + what));
  }

  /// Up to `count` numbers from a space-separated attribute, or `fallback` when absent.
  std::vector<double> numbers(const tinyxml2::XMLElement* e, const char* attribute, std::size_t count,
                              const std::vector<double>& fallback, const std::string& where) const {
    const char* text = e ? e->Attribute(attribute) : nullptr;
    if (!text) return fallback;
    std::vector<double> values;
    const std::string_view all(text);
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    for (std::size_t at = 0; at < all.size();) {
      if (is_space(all[at])) {
        ++at;
        continue;
      }
      std::size_t end = at;
      while (end < all.size() && !is_space(all[end])) ++end;
      double value = 0.0;
      if (!io_detail::parse_double(all.substr(at, end - at), value)) {
        fail(errc::wrong_type, where + " " + attribute + ": expected numbers, got \"" + text + "\"");
      }
      if (!std::isfinite(value))
        fail(errc::non_finite, where + " " + attribute + ": expected finite numbers, got \"" + text + "\"");
      values.push_back(value);
      at = end;
    }
    if (values.size() != count) {
      fail(errc::wrong_shape,
           where + " " + attribute + ": expected " + std::to_string(count) + " numbers, got \"" + text + "\"");
    }
    return values;
  }

  double number(const tinyxml2::XMLElement* e, const char* attribute, double fallback, const std::string& where) const {
    return numbers(e, attribute, 1, {fallback}, where)[0];
  }

  std::string name(const tinyxml2::XMLElement* e, const std::string& where) const {
    const char* text =
        e ? e->Attribute(e->Name() == std::string("parent") || e->Name() == std::string("child") ? "link" : "name")
          : nullptr;
    if (!text || !*text) fail(errc::missing_field, where + ": the name is missing");
    return text;
  }

  Eigen::Isometry3d origin(const tinyxml2::XMLElement* joint, const std::string& where) const {
    const tinyxml2::XMLElement* e = joint->FirstChildElement("origin");
    const std::vector<double> xyz = numbers(e, "xyz", 3, {0, 0, 0}, where + " <origin>");
    const std::vector<double> rpy = numbers(e, "rpy", 3, {0, 0, 0}, where + " <origin>");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << xyz[0], xyz[1], xyz[2];
    T.linear() =
        (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return T;
  }

  UrdfJoint joint(const tinyxml2::XMLElement* e) const {
    UrdfJoint j;
    j.name = name(e, "<joint>");
    const std::string where = "joint \"" + j.name + "\"";
    const char* type = e->Attribute("type");
    if (!type) fail(errc::missing_field, where + ": the type is missing");
    j.type = type;
    j.parent = name(e->FirstChildElement("parent"), where + " <parent>");
    j.child = name(e->FirstChildElement("child"), where + " <child>");
    j.origin = origin(e, where);
    const std::vector<double> axis = numbers(e->FirstChildElement("axis"), "xyz", 3, {1, 0, 0}, where + " <axis>");
    j.axis << axis[0], axis[1], axis[2];
    if (const tinyxml2::XMLElement* limit = e->FirstChildElement("limit"); limit && j.type != "continuous") {
      j.lower = number(limit, "lower", 0.0, where + " <limit>");
      j.upper = number(limit, "upper", 0.0, where + " <limit>");
    }
    if (const tinyxml2::XMLElement* mimic = e->FirstChildElement("mimic")) {
      j.has_mimic = true;
      const char* leader = mimic->Attribute("joint");
      if (!leader) fail(errc::bad_mimic, where + " <mimic>: the leading joint is missing");
      j.mimic_leader = leader;
      j.mimic_multiplier = number(mimic, "multiplier", 1.0, where + " <mimic>");
      j.mimic_offset = number(mimic, "offset", 0.0, where + " <mimic>");
    }
    return j;
  }

  /// The robot along the chain from link `base` to link `tip` (empty: the root and the only leaf).
  Robot read(const std::string& text, std::string base, std::string tip) const {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      fail(errc::xml_syntax, std::string("not well-formed XML at line ") + std::to_string(doc.ErrorLineNum()) + ": " +
                                 (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
    }
    const tinyxml2::XMLElement* robot = doc.RootElement();
    if (!robot || std::string(robot->Name()) != "robot") fail(errc::missing_field, "expected a <robot> root element");
    std::set<std::string> links;
    for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      if (!links.insert(name(e, "<link>")).second)
        fail(errc::duplicate_name, "link \"" + name(e, "<link>") + "\" is defined twice");
    }
    std::map<std::string, UrdfJoint> joints;          // by name
    std::map<std::string, std::string> parent_joint;  // child link -> joint name
    for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      UrdfJoint j = joint(e);
      for (const std::string& link : {j.parent, j.child}) {
        if (!links.count(link))
          fail(errc::urdf_missing_link, "joint \"" + j.name + "\" names link \"" + link + "\", which is not defined");
      }
      if (parent_joint.count(j.child)) {
        fail(errc::urdf_two_parents, "link \"" + j.child + "\" has two parents, through joints \"" +
                                         parent_joint[j.child] + "\" and \"" + j.name + "\"");
      }
      parent_joint[j.child] = j.name;
      const std::string joint_name = j.name;
      if (!joints.emplace(joint_name, std::move(j)).second)
        fail(errc::duplicate_name, "joint \"" + joint_name + "\" is defined twice");
    }
    check_acyclic(links, joints, parent_joint);
    if (base.empty()) base = root(links, parent_joint);
    if (tip.empty()) tip = only_leaf(links, joints, base);
    for (const auto& [role, link] : {std::pair<const char*, std::string>{"base", base}, {"tip", tip}}) {
      if (!links.count(link))
        fail(errc::not_in_chain,
             std::string(role) + " link \"" + link + "\" is not in the URDF; links: " + list(links));
    }
    std::vector<const UrdfJoint*> chain;  // base to tip
    for (std::string link = tip; link != base;) {
      const auto it = parent_joint.find(link);
      if (it == parent_joint.end()) {
        fail(errc::not_in_chain, "tip link \"" + tip + "\" is not a descendant of base link \"" + base +
                                     "\"; descendants of \"" + base + "\": " + list(descendants(joints, base)));
      }
      chain.push_back(&joints.at(it->second));
      link = chain.back()->parent;
    }
    std::reverse(chain.begin(), chain.end());
    const char* robot_name = robot->Attribute("name");
    return build(chain, joints, base).with_name(robot_name ? robot_name : "");
  }

 private:
  static std::string list(const std::set<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "(none)" : out;
  }

  void check_acyclic(const std::set<std::string>& links, const std::map<std::string, UrdfJoint>& joints,
                     const std::map<std::string, std::string>& parent_joint) const {
    std::set<std::string> rooted;  // links whose chain of parents ends at a root
    for (const std::string& start : links) {
      std::vector<std::string> path;
      std::set<std::string> on_path;
      std::string link = start;
      while (!rooted.count(link)) {
        if (!on_path.insert(link).second)
          fail(errc::urdf_cycle, "the links form a cycle through link \"" + link + "\"");
        path.push_back(link);
        const auto it = parent_joint.find(link);
        if (it == parent_joint.end()) break;
        link = joints.at(it->second).parent;
      }
      rooted.insert(path.begin(), path.end());
    }
  }

  std::string root(const std::set<std::string>& links, const std::map<std::string, std::string>& parent_joint) const {
    std::set<std::string> roots;
    for (const std::string& link : links) {
      if (!parent_joint.count(link)) roots.insert(link);
    }
    if (roots.size() != 1)
      fail(errc::not_in_chain,
           "no base link given and the URDF has " + std::to_string(roots.size()) + " roots: " + list(roots));
    return *roots.begin();
  }

  /// The links below `base`, each found once from its parent (n log n in the number of joints).
  static std::set<std::string> descendants(const std::map<std::string, UrdfJoint>& joints, const std::string& base) {
    std::multimap<std::string, const std::string*> children;  // parent link -> child links
    for (const auto& [name, j] : joints) children.emplace(j.parent, &j.child);
    std::set<std::string> out;
    std::vector<const std::string*> frontier{&base};
    while (!frontier.empty()) {
      const std::string& link = *frontier.back();
      frontier.pop_back();
      const auto [first, last] = children.equal_range(link);
      for (auto it = first; it != last; ++it) {
        if (out.insert(*it->second).second) frontier.push_back(it->second);
      }
    }
    return out;
  }

  std::string only_leaf(const std::set<std::string>& links, const std::map<std::string, UrdfJoint>& joints,
                        const std::string& base) const {
    std::set<std::string> parents, leaves;
    for (const auto& [name, j] : joints) parents.insert(j.parent);
    for (const std::string& link : descendants(joints, base)) {
      if (!parents.count(link)) leaves.insert(link);
    }
    if (leaves.size() != 1)
      fail(errc::not_in_chain, "no tip link given and the tree under \"" + base + "\" has " +
                                   std::to_string(leaves.size()) + " leaves: " + list(leaves));
    (void)links;
    return *leaves.begin();
  }

  /// A rotation taking z to the unit vector `axis`.
  static Eigen::Matrix3d align_z(const Eigen::Vector3d& axis) {
    return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  }

  Robot build(const std::vector<const UrdfJoint*>& chain, const std::map<std::string, UrdfJoint>& joints,
              const std::string& base) const {
    std::vector<ChainJoint> links;
    std::vector<JointInfo> info;
    std::map<std::string, int> index;  // moving joint name -> chain index
    Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
    for (const UrdfJoint* j : chain) {
      const std::string where = "joint \"" + j->name + "\"";
      if (j->type == "fixed") {
        pending = pending * j->origin;
        continue;
      }
      if (j->type != "revolute" && j->type != "continuous" && j->type != "prismatic") {
        fail(errc::unsupported_joint,
             where + ": type \"" + j->type +
                 "\" is not a serial-manipulator joint (revolute, continuous, prismatic or fixed)");
      }
      const double norm = j->axis.norm();
      if (norm <= kZeroTolerance) fail(errc::zero_axis, where + " <axis>: the axis is zero");
      Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
      A.linear() = align_z(j->axis / norm);
      links.push_back({pending * j->origin * A, A.inverse(),
                       j->type == "prismatic" ? JointType::Prismatic : JointType::Revolute, 0.0});
      pending = A.inverse();
      info.push_back({j->name, j->lower, j->upper, std::nullopt});
      index[j->name] = static_cast<int>(links.size()) - 1;
    }
    // A follower's leader off the chain becomes an off-chain leader (spec/CONVENTIONS.md §6.4):
    // a revolute, continuous or prismatic joint of the file that follows no other.
    const int n = static_cast<int>(links.size());
    std::vector<OffChainJoint> off_chain;
    std::map<std::string, int> off_index;  // off-chain leader name -> Mimic::leader
    for (std::size_t i = 0, k = 0; i < chain.size(); ++i) {
      const UrdfJoint* j = chain[i];
      if (!index.count(j->name)) continue;
      if (j->has_mimic) {
        const std::string where = "joint \"" + j->name + "\" mimics \"" + j->mimic_leader + "\"";
        int leader = -1;
        if (const auto on_chain = index.find(j->mimic_leader); on_chain != index.end()) {
          leader = on_chain->second;
        } else if (const auto known = off_index.find(j->mimic_leader); known != off_index.end()) {
          leader = known->second;
        } else {
          const auto found = joints.find(j->mimic_leader);
          if (found == joints.end()) fail(errc::bad_mimic, where + ", which is not in the URDF");
          const UrdfJoint& off = found->second;
          if (off.type == "fixed" &&
              std::any_of(chain.begin(), chain.end(), [&](const UrdfJoint* c) { return c == &off; })) {
            fail(errc::bad_mimic, where + ", a fixed joint of the chain, which does not move");
          }
          if (off.type != "revolute" && off.type != "continuous" && off.type != "prismatic") {
            fail(errc::bad_mimic, where + ", which is off the chain and of type \"" + off.type +
                                      "\"; an off-chain leader is revolute, continuous or prismatic");
          }
          if (off.has_mimic) {
            fail(errc::bad_mimic, where + ", which is off the chain and itself follows \"" + off.mimic_leader +
                                      "\"; a leader follows no other joint");
          }
          leader = n + static_cast<int>(off_chain.size());
          off_index[off.name] = leader;
          off_chain.push_back(
              {off.name, off.type == "prismatic" ? JointType::Prismatic : JointType::Revolute, off.lower, off.upper});
        }
        info[k].mimic = Mimic{leader, j->mimic_multiplier, j->mimic_offset};
      }
      ++k;
    }
    if (links.empty()) fail(errc::empty_chain, "the chain has no moving joint");
    // Link names: the base link and each moving joint's child.
    std::vector<std::string> link_names{base};
    for (const UrdfJoint* j : chain) {
      if (index.count(j->name)) link_names.push_back(j->child);
    }
    return Robot::from_chain(links, pending)
        .with_joint_info(info, off_chain)
        .with_frames(link_names, named_frames(joints, link_names));
  }

  /// The other links rigidly attached to a chain link through fixed joints alone
  /// (spec/CONVENTIONS.md §6.7): those that hang from it, and for the base link also the
  /// links it hangs from and what hangs from those. By link, then breadth first, joints in
  /// name order; above the base, each link up, then what hangs from it.
  static std::vector<NamedFrame> named_frames(const std::map<std::string, UrdfJoint>& joints,
                                              const std::vector<std::string>& link_names) {
    std::multimap<std::string, const UrdfJoint*> fixed_children;  // parent link -> its fixed joints
    std::map<std::string, const UrdfJoint*> parent_joint;          // child link -> its joint
    for (const auto& [name, j] : joints) {
      if (j.type == "fixed") fixed_children.emplace(j.parent, &j);
      parent_joint.emplace(j.child, &j);
    }
    std::vector<NamedFrame> named;
    // Every link below `from` (at T_link_from on link k) through fixed joints, but `skip`.
    const auto hang = [&](int k, const std::string& from, const Eigen::Isometry3d& T_link_from,
                          const std::string& skip) {
      std::deque<std::pair<std::string, Eigen::Isometry3d>> frontier{{from, T_link_from}};
      while (!frontier.empty()) {
        const auto [parent, T_link_parent] = frontier.front();
        frontier.pop_front();
        const auto [first, last] = fixed_children.equal_range(parent);
        for (auto it = first; it != last; ++it) {
          if (it->second->child == skip) continue;
          const Eigen::Isometry3d T_link_child = T_link_parent * it->second->origin;
          named.push_back({it->second->child, k, T_link_child});
          frontier.emplace_back(it->second->child, T_link_child);
        }
      }
    };
    for (int k = 0; k < static_cast<int>(link_names.size()); ++k)
      hang(k, link_names[k], Eigen::Isometry3d::Identity(), "");
    std::string below = link_names[0];
    Eigen::Isometry3d T_base_below = Eigen::Isometry3d::Identity();
    for (auto up = parent_joint.find(below); up != parent_joint.end() && up->second->type == "fixed";
         up = parent_joint.find(below)) {
      const UrdfJoint& joint = *up->second;
      const Eigen::Isometry3d T_base_parent = T_base_below * joint.origin.inverse();
      named.push_back({joint.parent, 0, T_base_parent});
      hang(0, joint.parent, T_base_parent, below);
      below = joint.parent;
      T_base_below = T_base_parent;
    }
    return named;
  }

  std::string source_;
};

}  // namespace detail

/// A robot from URDF text: the chain from link `base` to link `tip` (empty strings: the
/// root and the only leaf). Fixed joints fold into the neighbouring transforms; revolute,
/// continuous and prismatic joints move about their (normalised) axes; <limit> and <mimic>
/// are kept, a follower's leader off the chain becoming an off-chain leader of the robot
/// (Robot::off_chain) with its type and limits. Throws Error (xml_syntax, urdf_cycle, urdf_two_parents,
/// urdf_missing_link, duplicate_name, not_in_chain, unsupported_joint, zero_axis, bad_mimic, ...) naming the source and
/// the joint or link.
inline Robot from_urdf(const std::string& text, const std::string& base = "", const std::string& tip = "",
                       const std::string& source = "<urdf>") {
  try {
    return detail::Reader(source).read(text, base, tip);
  } catch (const Error& e) {  // the robot's own checks quote names as they came
    throw Error(e.code(), io_detail::printable(e.what()));
  }
}

}  // namespace urdf

/// The robot as URDF text (spec/CONVENTIONS.md §8): links "base_link", one link per chain
/// joint (its joint frame), and "tool0"; names escaped for XML, so that any name round-trips.
/// Revolute joints with limits as "revolute", without as "continuous" (unless a mimic
/// couples them to a joint of another kind: then "revolute" with -1e9 and 1e9); prismatic
/// joints with their limits, or with -1e9 and 1e9 when they have none (URDF has no unlimited
/// prismatic joint); a missing side of a limit as -1e9 or 1e9; effort and velocity limits
/// of 1e9, the bound that stands for none.
/// Numbers are written in the C locale's spelling whatever the process's locale.
/// Each off-chain leader is a joint of its type about z from base_link to a link "off_chain1",
/// "off_chain2", ... (a branch beside the chain), which its followers' <mimic> names; the
/// chain then hangs from base_link by a fixed joint to a link "chain_base", its name the
/// greatest leader name (in byte order) and "_chain", so that a reader walking the children
/// of base_link in the order of their joint names, as Pinocchio does, meets the leaders first.
/// Loading it with base "base_link" and tip "tool0" gives the same T(q) and Jacobians.
/// Throws Error(unsupported_joint) for a screw joint, which URDF cannot describe.
inline std::string to_urdf(const Robot& robot);

}  // namespace diffkin

#include "detail/urdf_writer.inl"
