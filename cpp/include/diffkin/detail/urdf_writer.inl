// diffkin::to_urdf's body: a robot written as URDF text (declared, with its documentation, in
// urdf.hpp, which includes this file at its end).
#pragma once

namespace diffkin {

inline std::string to_urdf(const Robot& robot) {
  const auto number = [](double x) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, x);  // shortest text that reads back as x
    return std::string(text, result.ptr);
  };
  const auto escape = [](const std::string& name) {  // for an XML attribute value
    std::string out;
    for (const char c : name) {
      switch (c) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {  // kept through attribute-value normalisation
            out += "&#" + std::to_string(static_cast<unsigned char>(c)) + ";";
          } else {
            out += c;
          }
      }
    }
    return out;
  };
  const auto origin = [&](const Eigen::Matrix4d& T) {
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
    double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
    if (std::hypot(R(0, 0), R(1, 0)) < 1e-12) {  // gimbal lock: put the whole turn in yaw
      roll = 0.0;
      yaw = std::atan2(-R(0, 1), R(1, 1));
    }
    return "<origin xyz=\"" + number(T(0, 3)) + " " + number(T(1, 3)) + " " + number(T(2, 3)) + "\" rpy=\"" +
           number(roll) + " " + number(pitch) + " " + number(yaw) + "\"/>";
  };
  // The fixed joint to tool0, named apart from every chain joint.
  std::set<std::string> names;
  for (const JointInfo& info : robot.joint_info()) names.insert(info.name);
  for (const OffChainJoint& leader : robot.off_chain()) names.insert(leader.name);
  // With off-chain leaders the chain hangs from base_link by a fixed joint to "chain_base",
  // named to sort after every leader's name: urdfdom and Pinocchio meet a link's children
  // in the byte order of their joint names, and Pinocchio refuses a follower met before its
  // leader. An extension of the greatest name sorts after all of them.
  std::string chain_mount;
  if (!robot.off_chain().empty()) {
    for (const OffChainJoint& leader : robot.off_chain()) chain_mount = std::max(chain_mount, leader.name);
    chain_mount += "_chain";
    while (names.count(chain_mount)) chain_mount += "_";
    names.insert(chain_mount);
  }
  std::string tool_joint = "tool0_fixed";
  for (int k = 1; names.count(tool_joint); ++k) tool_joint = "tool0_fixed_" + std::to_string(k);
  // The chain's fixed transforms, recovered from the joint frames at q = 0.
  const std::vector<Eigen::Matrix4d> frames_home = robot.chain_frames_home();
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << escape(robot.name().empty() ? "robot" : robot.name()) << "\">\n";
  out << "  <link name=\"base_link\"/>\n";
  // The revolute joints without limits that a mimic couples to a joint of another kind
  // (prismatic or limited): written as revolute with limits of 1e9, since Pinocchio couples
  // only joints whose configurations have the same size, and a continuous joint's has two.
  std::map<std::string, bool> unlimited_revolute;
  for (int i = 0; i < robot.chain_size(); ++i) {
    const JointInfo& info = robot.joint_info()[i];
    unlimited_revolute[info.name] =
        robot.chain_joint_type(i) == JointType::Revolute && !std::isfinite(info.lower) && !std::isfinite(info.upper);
  }
  for (const OffChainJoint& leader : robot.off_chain()) {
    unlimited_revolute[leader.name] =
        leader.type == JointType::Revolute && !std::isfinite(leader.lower) && !std::isfinite(leader.upper);
  }
  std::map<std::string, std::vector<std::string>> couplings;  // a leader, then its followers
  for (const JointInfo& info : robot.joint_info()) {
    if (!info.mimic) continue;
    std::vector<std::string>& members = couplings[robot.leader_name(*info.mimic)];
    if (members.empty()) members.push_back(robot.leader_name(*info.mimic));
    members.push_back(info.name);
  }
  std::set<std::string> held_limited;
  for (const auto& [leader, members] : couplings) {
    if (std::all_of(members.begin(), members.end(), [&](const std::string& name) { return unlimited_revolute[name]; }))
      continue;
    for (const std::string& name : members) {
      if (unlimited_revolute[name]) held_limited.insert(name);
    }
  }
  // A moving joint's element up to its limits: type, parent, child, origin, axis z, limits.
  const auto moving_joint = [&](const std::string& name, JointType type, double lower, double upper,
                                const std::string& parent, const std::string& child,
                                const Eigen::Matrix4d& T_parent_joint) {
    const bool limited = std::isfinite(lower) || std::isfinite(upper) || held_limited.count(name) > 0;
    const char* urdf_type = type == JointType::Prismatic ? "prismatic" : limited ? "revolute" : "continuous";
    out << "  <link name=\"" << child << "\"/>\n  <joint name=\"" << escape(name) << "\" type=\"" << urdf_type
        << "\">\n    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n    "
        << origin(T_parent_joint) << "\n    <axis xyz=\"0 0 1\"/>\n";
    if (limited || type == JointType::Prismatic) {
      out << "    <limit lower=\"" << (std::isfinite(lower) ? number(lower) : "-1e9") << "\" upper=\""
          << (std::isfinite(upper) ? number(upper) : "1e9") << "\" effort=\"1e9\" velocity=\"1e9\"/>\n";
    }
  };
  for (std::size_t j = 0; j < robot.off_chain().size(); ++j) {
    const OffChainJoint& leader = robot.off_chain()[j];
    moving_joint(leader.name, leader.type, leader.lower, leader.upper, "base_link", "off_chain" + std::to_string(j + 1),
                 Eigen::Matrix4d::Identity());
    out << "  </joint>\n";
  }
  std::string parent = "base_link";
  if (!chain_mount.empty()) {
    out << "  <link name=\"chain_base\"/>\n  <joint name=\"" << escape(chain_mount)
        << "\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n    <child link=\"chain_base\"/>\n  </joint>\n";
    parent = "chain_base";
  }
  Eigen::Matrix4d T_w_parent = Eigen::Matrix4d::Identity();
  for (int i = 0; i < robot.chain_size(); ++i) {
    const JointInfo& info = robot.joint_info()[i];
    const JointType type = robot.chain_joint_type(i);
    if (type == JointType::Screw) {
      throw Error(errc::unsupported_joint,
                  io_detail::printable("joint \"" + info.name + "\": a screw joint (pitch " +
                                       number(robot.chain_joint_pitch(i)) + " m/rad) has no URDF equivalent"));
    }
    const std::string child = "link" + std::to_string(i + 1);
    moving_joint(info.name, type, info.lower, info.upper, parent, child, se3::inverse(T_w_parent) * frames_home[i]);
    if (info.mimic) {
      out << "    <mimic joint=\"" << escape(robot.leader_name(*info.mimic)) << "\" multiplier=\""
          << number(info.mimic->multiplier) << "\" offset=\"" << number(info.mimic->offset) << "\"/>\n";
    }
    out << "  </joint>\n";
    parent = child;
    T_w_parent = frames_home[i];
  }
  out << "  <link name=\"tool0\"/>\n  <joint name=\"" << escape(tool_joint) << "\" type=\"fixed\">\n    <parent link=\""
      << parent << "\"/>\n    <child link=\"tool0\"/>\n    " << origin(se3::inverse(T_w_parent) * frames_home.back())
      << "\n  </joint>\n</robot>\n";
  return out.str();
}

}  // namespace diffkin
