// diffkin::Robot: an immutable serial chain, its forward kinematics and its Jacobians.
// Conventions (twist order, frames, DH, the canonical chain): spec/CONVENTIONS.md.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <algorithm>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dh.hpp"
#include "joint.hpp"
#include "kernel/buffers.hpp"
#include "kernel/chain.hpp"
#include "kernel/link_frames.hpp"
#include "poe.hpp"
#include "se3.hpp"
#include "simd.hpp"
#include "thread_pool.hpp"
#include "types.hpp"

namespace diffkin {

/// A joint that follows another: q_follower = multiplier * q_leader + offset (URDF <mimic>).
struct Mimic {
  /// The leader: its chain index 0..chain_size()-1 for a joint of the chain, or
  /// chain_size() + j for off-chain joint j (Robot::off_chain()[j]).
  int leader = -1;
  double multiplier = 1.0;
  double offset = 0.0;  // rad or m, by the follower's type
};

/// A joint off the chain that leads followers on it (spec/CONVENTIONS.md §6.5), such as the
/// other finger of a gripper: an entry of q that moves the chain only through its followers.
/// Its name is unique among all the robot's joint names; limits in rad or m (infinite when
/// absent).
struct OffChainJoint {
  std::string name;
  JointType type = JointType::Revolute;  // Revolute or Prismatic
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// What a model says about one joint of the chain besides its motion: a name, limits
/// (rad or m; infinite when absent) and, for a follower, whom it follows.
struct JointInfo {
  std::string name;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::optional<Mimic> mimic;
};

/// One joint of the canonical chain (spec/CONVENTIONS.md §6.3): the fixed transform F from
/// the previous joint frame to this one, the joint's motion about its local z axis, and L
/// from this joint frame to link frame i (§6.6).
struct ChainJoint {
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
  JointType type = JointType::Revolute;
  double pitch = 0.0;  // m/rad, Screw joints only
};

/// A link of a URDF that hangs from a chain link through fixed joints only (spec/CONVENTIONS.md
/// §6.7): its name, the link it hangs from (0 the base, i link i) and T_link_frame.
struct NamedFrame {
  std::string name;
  int link = 0;
  Eigen::Isometry3d T_link_frame = Eigen::Isometry3d::Identity();
};

/// A frame fixed on a link of one robot (spec/CONVENTIONS.md §6.7): T_w_f(q) = frames(q)[link]
/// T_link_frame. Made by Robot::frame, which checks it, and read by Robot::jacobians.
class FrameOnLink {
 public:
  /// The link it is fixed on: 0 the base, i in 1..chain_size() link i.
  int link() const { return link_; }
  /// Its pose in the link's frame.
  Eigen::Isometry3d T_link_frame() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) T.linear()(row, col) = T_link_frame_.R[3 * row + col];
      T.translation()[row] = T_link_frame_.p[row];
    }
    return T;
  }

 private:
  friend class Robot;
  FrameOnLink(int link, const Eigen::Isometry3d& T_link_frame) : link_(link), T_link_frame_(T_link_frame) {}
  int link_;
  kernel::Rigid T_link_frame_;
};

class Robot;

/// Per-evaluation buffers for one Robot, reused across calls so that fk and jacobian
/// allocate nothing. One Workspace belongs to one thread at a time.
class Workspace {
 public:
  explicit Workspace(const Robot& robot);

  /// The number of chain joints this workspace was made for.
  int chain_size() const { return buffers_.chain_size(); }

  /// The end-effector pose T_w_e of the latest fk or jacobian call on this workspace.
  Eigen::Matrix4d end_effector() const {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) T(row, col) = buffers_.T_w_e.R[3 * col + row];
    }
    for (int row = 0; row < 3; ++row) T(row, 3) = buffers_.T_w_e.p[row];
    return T;
  }

 private:
  friend class Robot;
  kernel::SingleBuffers buffers_;  // the joints' values, sines and cosines, world axes and origins, columns, T_w_e
  kernel::LinkBuffers links_;      // the link walk: space columns in rows of joints, link poses (jacobians)
};

/// An immutable serial manipulator, compiled from any description into the canonical chain
/// T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_{n+1} (spec/CONVENTIONS.md §6.3). Safe to share
/// between threads; every evaluation takes the caller's Workspace.
class Robot {
 public:
  /// A robot from DH rows (angles in radians) in the given convention, with optional base
  /// and tool: T = base A_1 ... A_n tool. Throws Error (non_finite, unknown_joint_type,
  /// not_rigid, empty_chain) naming the field, e.g. "dh.joints[2].alpha".
  static Robot from_dh(const std::vector<DHJoint>& joints, DHConvention convention,
                       const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                       const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity()) {
    if (joints.empty()) throw Error(errc::empty_chain, "dh.joints: a robot needs at least one joint");
    se3::check_rigid(base, "base");
    se3::check_rigid(tool, "tool");
    Robot robot;
    robot.base_ = base;
    robot.tool_ = tool;
    const int n = static_cast<int>(joints.size());
    std::vector<Eigen::Isometry3d> C(n);
    for (int i = 0; i < n; ++i) {
      const DHJoint& row = joints[i];
      const std::string where = "dh.joints[" + std::to_string(i) + "]";
      const std::pair<const char*, double> fields[] = {
          {"a", row.a}, {"alpha", row.alpha}, {"d", row.d}, {"theta", row.theta}};
      for (const auto& [field, value] : fields) {
        if (!std::isfinite(value)) {
          throw Error(errc::non_finite, where + "." + field + ": expected a finite number");
        }
      }
      if (row.type == JointType::Screw) {
        throw Error(errc::unknown_joint_type, where + ".type: a DH joint is revolute or prismatic, got screw");
      }
      C[i] = dh::fixed_transform(row, convention);
    }
    const Eigen::Isometry3d T_base(base);
    const Eigen::Isometry3d T_tool(tool);
    for (int i = 0; i < n; ++i) {
      Link link;
      link.type = joints[i].type;
      link.pitch = 0.0;
      if (convention == DHConvention::Standard) {
        link.F = i == 0 ? T_base : C[i - 1];
        link.L = C[i];
      } else {
        link.F = i == 0 ? T_base * C[0] : C[i];
        link.L = Eigen::Isometry3d::Identity();
      }
      robot.links_.push_back(link);
    }
    robot.F_end_ = convention == DHConvention::Standard ? C[n - 1] * T_tool : T_tool;
    return robot.finish();
  }

  /// A robot from n screws (rows (omega, v)) and the home pose M, in space or body form
  /// (spec/CONVENTIONS.md §6.1), with optional base and tool: T = base T_poe(q) tool.
  /// Throws Error (non_finite, bad_screw_axis, bad_prismatic_axis, not_rigid, empty_chain)
  /// naming the field, e.g. "poe.screws[1]".
  static Robot from_poe(const Screws& screws, const Eigen::Matrix4d& M, PoeForm form,
                        const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                        const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity()) {
    if (screws.rows() == 0) throw Error(errc::empty_chain, "poe.screws: a robot needs at least one joint");
    se3::check_rigid(M, "poe.M");
    se3::check_rigid(base, "base");
    se3::check_rigid(tool, "tool");
    Robot robot;
    robot.base_ = base;
    robot.tool_ = tool;
    const Eigen::Isometry3d T_b_M(M);
    Eigen::Isometry3d G_prev = Eigen::Isometry3d::Identity();  // world pose of the previous joint frame
    for (Eigen::Index i = 0; i < screws.rows(); ++i) {
      const ScrewAxis axis = classify_screw(screws.row(i).transpose(), "poe.screws[" + std::to_string(i) + "]");
      // The axis in base coordinates: body screws are given in the home end-effector frame.
      const Eigen::Vector3d direction_b =
          form == PoeForm::Space ? axis.direction : Eigen::Vector3d(T_b_M.linear() * axis.direction);
      const Eigen::Vector3d point_b = form == PoeForm::Space ? axis.point : Eigen::Vector3d(T_b_M * axis.point);
      const Eigen::Isometry3d G = Eigen::Isometry3d(base) * frame_on_axis(direction_b, point_b);
      robot.links_.push_back({G_prev.inverse() * G, Eigen::Isometry3d::Identity(), axis.type, axis.pitch});
      G_prev = G;
    }
    robot.F_end_ = G_prev.inverse() * Eigen::Isometry3d(base) * T_b_M * Eigen::Isometry3d(tool);
    return robot.finish();
  }

  /// A robot from its canonical chain: T(q) = base F_1 J_1(q_1) ... F_n J_n(q_n) F_end tool.
  /// Throws Error (empty_chain, not_rigid, non_finite).
  static Robot from_chain(const std::vector<ChainJoint>& joints, const Eigen::Isometry3d& F_end,
                          const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                          const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity()) {
    if (joints.empty()) throw Error(errc::empty_chain, "chain: a robot needs at least one joint");
    se3::check_rigid(F_end.matrix(), "chain end");
    Robot robot;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      se3::check_rigid(joints[i].F.matrix(), "chain joint " + std::to_string(i));
      robot.links_.push_back({joints[i].F, joints[i].L, joints[i].type, joints[i].pitch});
    }
    robot.F_end_ = F_end;
    return robot.finish().with_base_tool(base, tool);
  }

  /// This robot between a further base and tool: T'(q) = base T(q) tool.
  /// Throws Error (not_rigid, non_finite) naming "base" or "tool".
  Robot with_base_tool(const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
    se3::check_rigid(base, "base");
    se3::check_rigid(tool, "tool");
    Robot robot = *this;
    robot.links_.front().F = Eigen::Isometry3d(base) * links_.front().F;
    robot.F_end_ = F_end_ * Eigen::Isometry3d(tool);
    robot.base_ = base * base_;
    robot.tool_ = tool_ * tool;
    robot.compile();
    return robot;
  }

  /// The same robot with names, limits and mimic relations for its chain joints, one
  /// JointInfo per chain joint (chain_size()), and the off-chain joints that lead some of
  /// them (a Mimic's leader chain_size() + j is off_chain[j]). The joint variables (dof(),
  /// the entries of q) are then the chain's independent joints and the off-chain joints, in
  /// chain order, each off-chain joint at the place of its first follower; off_chain() keeps
  /// that order, and the leaders of the mimics are renumbered to it. An empty chain-joint
  /// name becomes "joint<i + 1>". Throws Error naming the joint, e.g. "off_chain[0]
  /// (\"finger\")": wrong_shape (not one JointInfo per chain joint), missing_field (an
  /// off-chain joint without a name), duplicate_name (over chain and off-chain joints alike),
  /// unknown_joint_type (an off-chain joint neither revolute nor prismatic), bad_limits,
  /// bad_mimic (a leader that is missing, the follower itself or itself a follower; an
  /// off-chain joint that leads no chain joint), non_finite (a mimic's multiplier or offset).
  Robot with_joint_info(std::vector<JointInfo> info, std::vector<OffChainJoint> off_chain = {}) const {
    const int n = chain_size();
    const int m = static_cast<int>(off_chain.size());
    if (static_cast<int>(info.size()) != n) {
      throw Error(errc::wrong_shape,
                  "joints: expected " + std::to_string(n) + " entries, got " + std::to_string(info.size()));
    }
    std::unordered_map<std::string, std::string> seen;  // name -> where it is used
    const auto check_limits = [](const std::string& where, double lower, double upper) {
      if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
        std::ostringstream msg;
        msg << where << ": limits: expected lower <= upper, got [" << lower << ", " << upper << "]";
        throw Error(errc::bad_limits, msg.str());
      }
    };
    const auto check_name = [&seen](const std::string& name, const std::string& label) {
      const auto [it, fresh] = seen.emplace(name, label);
      if (!fresh) {
        throw Error(errc::duplicate_name, label + " (\"" + name + "\"): the name is already used by " + it->second);
      }
    };
    for (int i = 0; i < n; ++i) {
      JointInfo& joint = info[i];
      if (joint.name.empty()) joint.name = "joint" + std::to_string(i + 1);
      const std::string where = "joint " + std::to_string(i) + " (\"" + joint.name + "\")";
      check_name(joint.name, "joint " + std::to_string(i));
      check_limits(where, joint.lower, joint.upper);
    }
    for (int j = 0; j < m; ++j) {
      const OffChainJoint& joint = off_chain[j];
      const std::string at = "off_chain[" + std::to_string(j) + "]";
      if (joint.name.empty()) throw Error(errc::missing_field, at + ": an off-chain joint needs a name");
      const std::string where = at + " (\"" + joint.name + "\")";
      check_name(joint.name, at);
      if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic) {
        throw Error(errc::unknown_joint_type,
                    where + ": expected a revolute or prismatic joint, got " + to_string(joint.type));
      }
      check_limits(where, joint.lower, joint.upper);
    }
    std::vector<int> followers(m, 0);
    for (int i = 0; i < n; ++i) {
      const JointInfo& joint = info[i];
      if (!joint.mimic) continue;
      const std::string where = "joint " + std::to_string(i) + " (\"" + joint.name + "\")";
      const Mimic& mimic = *joint.mimic;
      if (mimic.leader < 0 || mimic.leader >= n + m || mimic.leader == i) {
        throw Error(errc::bad_mimic, where + ": mimics joint index " + std::to_string(mimic.leader) +
                                         ", which is neither another joint of the chain (0.." + std::to_string(n - 1) +
                                         ") nor an off-chain joint (" + std::to_string(n) + ".." +
                                         std::to_string(n + m - 1) + ")");
      }
      if (mimic.leader < n && info[mimic.leader].mimic) {
        throw Error(errc::bad_mimic, where + ": mimics joint " + std::to_string(mimic.leader) + " (\"" +
                                         info[mimic.leader].name + "\"), which is itself a follower");
      }
      if (!std::isfinite(mimic.multiplier) || !std::isfinite(mimic.offset)) {
        throw Error(errc::non_finite, where + ": mimic multiplier and offset must be finite");
      }
      if (mimic.leader >= n) ++followers[mimic.leader - n];
    }
    for (int j = 0; j < m; ++j) {
      if (followers[j] == 0) {
        throw Error(errc::bad_mimic, "off_chain[" + std::to_string(j) + "] (\"" + off_chain[j].name +
                                         "\"): no chain joint follows it; an off-chain joint must lead at least one");
      }
    }
    // The variables in chain order: each independent chain joint at its place, each
    // off-chain joint at its first follower's; off_chain_ in that order.
    Robot robot = *this;
    robot.variables_.clear();
    robot.off_chain_.clear();
    std::vector<int> renumbered(m, -1);  // off-chain joint j as given -> its place in off_chain_
    std::vector<int> variable_of(n + m, -1);  // leader index (as given) -> joint variable
    for (int i = 0; i < n; ++i) {
      const auto& mimic = info[i].mimic;
      if (!mimic) {
        variable_of[i] = robot.dof();
        robot.variables_.push_back(i);
      } else if (mimic->leader >= n && renumbered[mimic->leader - n] < 0) {
        const int j = mimic->leader - n;
        renumbered[j] = static_cast<int>(robot.off_chain_.size());
        variable_of[mimic->leader] = robot.dof();
        robot.variables_.push_back(n + renumbered[j]);
        robot.off_chain_.push_back(std::move(off_chain[j]));
      }
    }
    robot.has_followers_ = false;
    for (int i = 0; i < n; ++i) {
      Link& link = robot.links_[i];
      const auto& mimic = info[i].mimic;
      link.variable = mimic ? variable_of[mimic->leader] : variable_of[i];
      link.multiplier = mimic ? mimic->multiplier : 1.0;
      link.offset = mimic ? mimic->offset : 0.0;
      robot.has_followers_ = robot.has_followers_ || mimic.has_value();
    }
    for (JointInfo& joint : info) {
      if (joint.mimic && joint.mimic->leader >= n) joint.mimic->leader = n + renumbered[joint.mimic->leader - n];
    }
    robot.joints_ = std::move(info);
    robot.compile();
    return robot;
  }

  /// The number of joint variables n: the length of q and the columns of J (spec/CONVENTIONS.md
  /// §6.5): the chain's independent joints and the off-chain joints.
  int dof() const { return static_cast<int>(variables_.size()); }

  /// The number of moving joints in the chain (chain joints i), followers (mimic joints) included.
  int chain_size() const { return static_cast<int>(links_.size()); }

  /// Whether some chain joint follows another joint (a mimic joint): then q_chain = E q + c
  /// (spec/CONVENTIONS.md §6.5) and the closed forms of J-dot and the Hessian do not apply.
  bool has_followers() const { return has_followers_; }

  /// Names, limits and mimic relations of the chain joints, indexed by chain joint i
  /// (chain_size() entries).
  const std::vector<JointInfo>& joint_info() const { return joints_; }

  /// The off-chain joints that lead followers of the chain, in the order of their joint
  /// variables (each at its first follower's place); a Mimic's leader chain_size() + j is
  /// off_chain()[j].
  const std::vector<OffChainJoint>& off_chain() const { return off_chain_; }

  /// Chain joint i's type, i in [0, chain_size()).
  JointType chain_joint_type(int i) const { return links_.at(i).type; }
  /// Chain joint i's pitch (m/rad; 0 unless Screw), i in [0, chain_size()).
  double chain_joint_pitch(int i) const { return links_.at(i).pitch; }

  /// The chain index of joint variable k in [0, dof()), or -1 for an off-chain joint.
  int variable_chain_index(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? v : -1;
  }
  /// The name of joint variable k (entry k of q).
  const std::string& variable_name(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? joints_[v].name : off_chain_[v - chain_size()].name;
  }
  /// The type of joint variable k: its chain joint's, or its off-chain joint's.
  JointType variable_type(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? links_[v].type : off_chain_[v - chain_size()].type;
  }
  /// The pitch of joint variable k (m/rad; 0 unless a Screw chain joint, 0 off the chain).
  double variable_pitch(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? links_[v].pitch : 0.0;
  }
  /// The lower limit of joint variable k (rad or m; -inf when unlimited).
  double variable_lower(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? joints_[v].lower : off_chain_[v - chain_size()].lower;
  }
  /// The upper limit of joint variable k (rad or m; inf when unlimited).
  double variable_upper(int k) const {
    const int v = variables_.at(k);
    return v < chain_size() ? joints_[v].upper : off_chain_[v - chain_size()].upper;
  }
  /// The name of a mimic's leader: a chain joint's or an off-chain joint's.
  const std::string& leader_name(const Mimic& mimic) const {
    return mimic.leader < chain_size() ? joints_.at(mimic.leader).name
                                       : off_chain_.at(mimic.leader - chain_size()).name;
  }

  /// The robot's name ("" when none was given).
  const std::string& name() const { return name_; }

  /// A copy of this robot with another name.
  Robot with_name(std::string name) const {
    Robot copy = *this;
    copy.name_ = std::move(name);
    return copy;
  }

  /// The names of the base and the link frames (spec/CONVENTIONS.md §6.7), chain_size() + 1:
  /// link_names()[i] names frames(q)[i]. "base", "link1", ... unless a URDF named them.
  const std::vector<std::string>& link_names() const { return link_names_; }

  /// The frames a URDF hangs from the chain's links through fixed joints (none otherwise).
  const std::vector<NamedFrame>& named_frames() const { return named_frames_; }

  /// The same robot with other link names (chain_size() + 1) and named frames. Throws Error
  /// (wrong_shape, duplicate_name, out_of_range, not_rigid, non_finite) naming the entry.
  Robot with_frames(std::vector<std::string> link_names, std::vector<NamedFrame> named_frames) const {
    const int n = chain_size();
    if (static_cast<int>(link_names.size()) != n + 1) {
      throw Error(errc::wrong_shape, "link names: expected " + std::to_string(n + 1) + " (the base and " +
                                         std::to_string(n) + " links), got " + std::to_string(link_names.size()));
    }
    std::unordered_map<std::string, std::string> seen;
    const auto add = [&seen](const std::string& name, const std::string& what) {
      if (name.empty()) throw Error(errc::wrong_shape, what + ": the name is empty");
      const auto [it, fresh] = seen.emplace(name, what);
      if (!fresh)
        throw Error(errc::duplicate_name, what + ": the name \"" + name + "\" is already used by " + it->second);
    };
    for (int i = 0; i <= n; ++i) add(link_names[i], "link " + std::to_string(i));
    for (std::size_t f = 0; f < named_frames.size(); ++f) {
      const NamedFrame& named = named_frames[f];
      const std::string what = "named frame " + std::to_string(f) + " (\"" + named.name + "\")";
      add(named.name, what);
      if (named.link < 0 || named.link > n) {
        throw Error(errc::out_of_range,
                    what + ": link: expected 0.." + std::to_string(n) + ", got " + std::to_string(named.link));
      }
      se3::check_rigid(named.T_link_frame.matrix(), what + ": T_link_frame");
    }
    Robot robot = *this;
    robot.link_names_ = std::move(link_names);
    robot.named_frames_ = std::move(named_frames);
    return robot;
  }

  /// The frame of link `link` (0 the base, 1..chain_size() the links) moved by T_link_frame.
  /// Throws Error(out_of_range, not_rigid, non_finite).
  FrameOnLink frame(int link, const Eigen::Isometry3d& T_link_frame = Eigen::Isometry3d::Identity()) const {
    if (link < 0 || link > chain_size()) {
      throw Error(errc::out_of_range,
                  "link: expected an index in 0.." + std::to_string(chain_size()) + ", got " + std::to_string(link));
    }
    se3::check_rigid(T_link_frame.matrix(), "frame on link " + std::to_string(link));
    return FrameOnLink(link, T_link_frame);
  }

  /// The frame of the link or named frame `name`, moved by T_frame_f: T_w_f = T_w_name T_frame_f.
  /// Throws Error(not_in_chain) listing the names, or (not_rigid, non_finite).
  FrameOnLink frame(const std::string& name, const Eigen::Isometry3d& T_frame_f = Eigen::Isometry3d::Identity()) const {
    for (int i = 0; i <= chain_size(); ++i) {
      if (link_names_[i] == name) return frame(i, T_frame_f);
    }
    for (const NamedFrame& named : named_frames_) {
      if (named.name == name) {
        se3::check_rigid(T_frame_f.matrix(), "frame on \"" + name + "\"");
        return FrameOnLink(named.link, named.T_link_frame * T_frame_f);
      }
    }
    std::string names;
    for (const std::string& link : link_names_) names += (names.empty() ? "" : ", ") + link;
    for (const NamedFrame& named : named_frames_) names += ", " + named.name;
    throw Error(errc::not_in_chain, "frame \"" + name + "\": not a link or named frame of this robot; it has " + names);
  }

  /// A point fixed on the link or named frame `name`, given in that frame's coordinates.
  FrameOnLink point(const std::string& name, const Eigen::Vector3d& p) const {
    if (!p.allFinite()) throw Error(errc::non_finite, "point on \"" + name + "\": expected 3 finite numbers");
    return frame(name, Eigen::Isometry3d(Eigen::Translation3d(p)));
  }

  /// The link frames 1..chain_size(), the frames jacobians() gives by default.
  std::vector<FrameOnLink> link_frames() const {
    std::vector<FrameOnLink> out;
    for (int i = 1; i <= chain_size(); ++i) out.push_back(FrameOnLink(i, Eigen::Isometry3d::Identity()));
    return out;
  }

  /// The Jacobians of several frames on links from one walk of the chain (spec/CONVENTIONS.md
  /// §6.7), row-major (count, 6, dof) at J_out, and, unless null, their poses row-major
  /// (count, 4, 4) at T_out. Allocation-free. Throws Error(q_shape, non_finite, wrong_shape,
  /// out_of_range).
  void jacobians(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                 const std::vector<FrameOnLink>& frames, double* J_out, double* T_out = nullptr,
                 Order order = Order::WV) const {
    check_input(q, ws);
    check_frames(frames);
    jacobians_of(q.data(), frame, ws.buffers_, ws.links_, frames, J_out, T_out, order);
  }

  /// The same for N configurations: Q row-major (N, dof), J_out row-major (N, count, 6, dof),
  /// T_out (N, count, 4, 4) unless null; `threads` threads (0: all of ThreadPool::shared()).
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void jacobians_batch(const double* Q, std::size_t N, Frame frame, const std::vector<FrameOnLink>& frames,
                       double* J_out, double* T_out = nullptr, Order order = Order::WV, int threads = 0) const {
    check_batch(Q, N);
    check_frames(frames);
    const std::size_t n = std::size_t(dof()), count = frames.size();
    const auto run = [&](std::size_t first, std::size_t last) {
      thread_local std::unique_ptr<kernel::LinkBuffers> kept;
      if (!kept || kept->n != chain_size()) kept = std::make_unique<kernel::LinkBuffers>(chain_size());
      kernel::SingleBuffers& values = kept_single();
      for (std::size_t k = first; k < last; ++k) {
        jacobians_of(Q + k * n, frame, values, *kept, frames, J_out + k * count * 6 * n,
                     T_out ? T_out + k * count * 16 : nullptr, order);
      }
    };
    ThreadPool& pool = ThreadPool::shared();
    std::size_t workers = threads > 0 ? std::size_t(threads) : pool.threads();
    workers = std::max<std::size_t>(1, std::min({workers, pool.threads(), N * count / 512}));
    if (workers == 1) {
      run(0, N);
      return;
    }
    const std::size_t block = 16;
    std::atomic<std::size_t> next{0};
    pool.run(
        workers,
        [&](std::size_t) {
          for (std::size_t b; (b = next.fetch_add(1, std::memory_order_relaxed)) * block < N;)
            run(b * block, std::min(N, (b + 1) * block));
        },
        N >= 256 || pool.warm());
  }

  /// The end-effector pose T_w_e(q) and the Jacobian in `frame` from one evaluation: J as in
  /// jacobian(), the pose returned. Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  template <class Derived>
  Eigen::Matrix4d fk_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                              const Eigen::MatrixBase<Derived>& J_out, Order order = Order::WV) const {
    jacobian(q, frame, ws, J_out, order);
    return ws.end_effector();
  }

  /// The base transform T_w_base and the tool transform (identity when none was given).
  const Eigen::Matrix4d& base() const { return base_; }
  const Eigen::Matrix4d& tool() const { return tool_; }

  /// The end-effector pose T_w_e(q), 4x4. q: dof joint values (rad, m for prismatic).
  /// Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  Eigen::Matrix4d fk(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
    check_input(q, ws);
    kernel::active().evaluate_one(chain_, q.data(), nullptr, ws.buffers_);
    return ws.end_effector();
  }

  /// The base and the link frame of each chain joint in world coordinates, chain_size() + 1
  /// poses (spec/CONVENTIONS.md §6.6). Allocates the returned vector.
  std::vector<Eigen::Matrix4d> frames(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
    check_input(q, ws);
    kernel::SingleBuffers& b = ws.buffers_;
    joint_values(q.data(), b.value.data());
    kernel::active().sincos(b.value.data(), b.sin.data(), b.cos.data(), chain_size());
    kernel::walk_links(link_steps_, base_rigid_, b.value.data(), b.sin.data(), b.cos.data(), ws.links_);
    std::vector<Eigen::Matrix4d> out(links_.size() + 1);
    for (std::size_t i = 0; i < out.size(); ++i) {
      Eigen::Matrix<double, 4, 4, Eigen::RowMajor> T;
      kernel::store_rigid(ws.links_.links[i], T.data());
      out[i] = T;
    }
    return out;
  }

  /// The 6 x n geometric Jacobian in `frame` (Space: Js, Body: Jb, Hybrid: world-aligned at
  /// the end effector; spec/CONVENTIONS.md §4), rows in `order`, written into J (6 x dof,
  /// any Eigen dense expression that can be written to, e.g. a Matrix<double, 6, Dynamic>
  /// or a row-major Map). Columns per radian (per metre for prismatic joints).
  /// Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  template <class Derived>
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                const Eigen::MatrixBase<Derived>& J_out, Order order = Order::WV) const {
    check_input(q, ws);
    auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
    if (J.rows() != 6 || J.cols() != dof()) {
      std::ostringstream msg;
      msg << "jacobian output: expected a 6 x " << dof() << " matrix, got " << J.rows() << " x " << J.cols();
      throw Error(errc::wrong_shape, msg.str());
    }
    kernel::active().evaluate_one(chain_, q.data(), &frame, ws.buffers_);
    const int row_w = order == Order::WV ? ANGULAR : LINEAR;
    const int row_v = order == Order::WV ? LINEAR : ANGULAR;
    if (chain_.has_mimic) J.setZero();
    for (int i = 0; i < chain_size(); ++i) {
      const double* w = &ws.buffers_.columns[6 * i];
      const double* v = w + 3;
      const int col = chain_.variable[i];
      const double m = chain_.multiplier[i];
      for (int k = 0; k < 3; ++k) {
        if (chain_.has_mimic) {
          J(row_w + k, col) += m * w[k];
          J(row_v + k, col) += m * v[k];
        } else {
          J(row_w + k, col) = w[k];
          J(row_v + k, col) = v[k];
        }
      }
    }
  }

  /// FK of N configurations at once: Q row-major (N, dof), T_out row-major (N, 4, 4).
  /// SIMD across configurations (simd_level()), `threads` threads (0: all of
  /// ThreadPool::shared(), set_threads). Equals fk() to 1e-12.
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void fk_batch(const double* Q, std::size_t N, double* T_out, int threads = 0) const {
    batch(Q, N, Frame::Space, Order::WV, nullptr, T_out, threads);
  }

  /// Jacobians of N configurations at once: Q row-major (N, dof), J_out row-major
  /// (N, 6, dof), and, unless null, T_out row-major (N, 4, 4). SIMD across configurations
  /// (simd_level()), `threads` threads (0: all of ThreadPool::shared(), set_threads). Equals
  /// jacobian() to 1e-12.
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void jacobian_batch(const double* Q, std::size_t N, Frame frame, double* J_out, double* T_out = nullptr,
                      Order order = Order::WV, int threads = 0) const {
    batch(Q, N, frame, order, J_out, T_out, threads);
  }

  /// The screws of the chain joints at home, one row (omega, v) each (chain_size() rows):
  /// in the base frame (Space) or in the home end-effector frame before the tool (Body).
  Screws screws(PoeForm form) const {
    Screws S(chain_size(), 6);
    Eigen::Isometry3d G = Eigen::Isometry3d(se3::inverse(base_));
    for (int i = 0; i < chain_size(); ++i) {
      G = G * links_[i].F;
      Vector6d local = Vector6d::Zero();
      if (links_[i].type == JointType::Prismatic) {
        local[LINEAR + 2] = 1.0;
      } else {
        local[ANGULAR + 2] = 1.0;
        local[LINEAR + 2] = links_[i].pitch;
      }
      S.row(i) = (se3::adjoint(G.matrix()) * local).transpose();
    }
    return form == PoeForm::Space ? S : poe::space_to_body(S, home());
  }

  /// The world poses of the chain's joint frames at q = 0, then the end-effector pose
  /// T(0): chain_size() + 1 poses. Joint values are all zero, mimic offsets not applied.
  std::vector<Eigen::Matrix4d> chain_frames_home() const {
    std::vector<Eigen::Matrix4d> out;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (const Link& link : links_) {
      T = T * link.F;
      out.push_back(T.matrix());
    }
    out.push_back((T * F_end_).matrix());
    return out;
  }

  /// The home pose M of the PoE form: T(0) = base M tool.
  Eigen::Matrix4d home() const {
    Eigen::Isometry3d T = Eigen::Isometry3d(se3::inverse(base_));
    for (const Link& link : links_) T = T * link.F;
    return (T * F_end_ * Eigen::Isometry3d(se3::inverse(tool_))).matrix();
  }

  /// The same robot described by PoE screws in the given form, with the same base and tool.
  Robot to_poe(PoeForm form) const {
    return from_poe(screws(form), home(), form, base_, tool_).with_joint_info(joints_, off_chain_).with_name(name_);
  }

 private:
  struct Link {
    Eigen::Isometry3d F;  // fixed transform from the previous joint frame to this joint frame
    Eigen::Isometry3d L;  // this joint frame to link frame i (spec/CONVENTIONS.md §6.6)
    JointType type;
    double pitch;
    int variable = 0;  // the entry of q that drives this joint
    double multiplier = 1.0;  // joint value = multiplier * q[variable] + offset
    double offset = 0.0;
  };

  Robot() = default;

  /// Every factory ends here: default names and no limits or mimics.
  Robot finish() const {
    Robot robot = with_joint_info(std::vector<JointInfo>(links_.size()));
    robot.link_names_ = {"base"};
    for (int i = 1; i <= chain_size(); ++i) robot.link_names_.push_back("link" + std::to_string(i));
    return robot;
  }

  /// A frame with z along the unit `direction` and origin at `point`.
  static Eigen::Isometry3d frame_on_axis(const Eigen::Vector3d& direction, const Eigen::Vector3d& point) {
    const Eigen::Vector3d z = direction.normalized();
    const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
    Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
    G.linear() << x, z.cross(x), z;
    G.translation() = point;
    return G;
  }

  /// Each chain joint's value from q (dof entries): multiplier * q[variable] + offset.
  void joint_values(const double* q, double* value) const {
    for (int i = 0; i < chain_size(); ++i) {
      value[i] = chain_.has_mimic ? chain_.multiplier[i] * q[chain_.variable[i]] + chain_.offset[i] : q[i];
    }
  }

  void check_frames(const std::vector<FrameOnLink>& frames) const {
    for (std::size_t f = 0; f < frames.size(); ++f) {
      if (frames[f].link_ > chain_size()) {
        throw Error(errc::out_of_range, "frames[" + std::to_string(f) + "]: on link " +
                                            std::to_string(frames[f].link_) + ", but this robot has links 0.." +
                                            std::to_string(chain_size()));
      }
    }
  }

  /// The largest joint value in magnitude (spec/CONVENTIONS.md §8.1): beyond it a pose may
  /// overflow to infinity from finite input.
  static constexpr double kMaxJointValue = 1e100;

  /// Refuses joint value q (named `where`), non-finite (non_finite) or beyond kMaxJointValue
  /// in magnitude (out_of_range).
  [[noreturn]] static void refuse_value(double q, const std::string& where) {
    std::ostringstream msg;
    msg << where
        << (std::isfinite(q) ? ": expected a joint value of magnitude at most 1e100, got "
                             : ": expected a finite joint value, got ")
        << q;
    throw Error(std::isfinite(q) ? errc::out_of_range : errc::non_finite, msg.str());
  }

  /// Refuses a batch with a non-finite joint value (non_finite) or one beyond 1e100 in
  /// magnitude (out_of_range), naming the configuration and the joint: one SIMD pass, then,
  /// only where it fails, a search for the first value outside.
  void check_batch(const double* Q, std::size_t N) const {
    const int n = dof();
    if (kernel::active().all_within(Q, N * std::size_t(n), kMaxJointValue)) return;
    for (std::size_t k = 0; k < N; ++k) {
      for (int j = 0; j < n; ++j) {
        if (std::abs(Q[k * n + j]) <= kMaxJointValue) continue;
        refuse_value(Q[k * n + j], "q[" + std::to_string(k) + "][" + std::to_string(j) + "]");
      }
    }
  }

  /// One configuration's link walk and the Jacobians (and poses) of `frames`.
  void jacobians_of(const double* q, Frame frame, kernel::SingleBuffers& values, kernel::LinkBuffers& b,
                    const std::vector<FrameOnLink>& frames, double* J_out, double* T_out, Order order) const {
    joint_values(q, values.value.data());
    kernel::active().sincos(values.value.data(), values.sin.data(), values.cos.data(), chain_size());
    kernel::walk_links(link_steps_, base_rigid_, values.value.data(), values.sin.data(), values.cos.data(), b);
    const std::size_t size = 6 * std::size_t(dof());
    kernel::Rigid T_w_f;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const FrameOnLink& on = frames[f];
      kernel::frame_pose(b.links[on.link_], on.T_link_frame_, T_w_f);
      if (chain_.has_mimic) {
        kernel::frame_jacobian_mimic(b, on.link_, T_w_f, frame, order, chain_, J_out + f * size);
      } else {
        kernel::frame_jacobian(b, on.link_, T_w_f, frame, order, J_out + f * size);
      }
      if (T_out) kernel::store_rigid(T_w_f, T_out + 16 * f);
    }
  }

  void check_input(const Eigen::Ref<const Eigen::VectorXd>& q, const Workspace& ws) const {
    if (q.size() != dof()) {
      std::ostringstream msg;
      msg << "q: expected " << dof() << " joint values, got " << q.size();
      throw Error(errc::q_shape, msg.str());
    }
    if (!(q.array().abs() <= kMaxJointValue).all()) {  // false for NaN, infinities and huge values
      for (int i = 0; i < dof(); ++i) {
        if (!(std::abs(q[i]) <= kMaxJointValue)) refuse_value(q[i], "q[" + std::to_string(i) + "]");
      }
    }
    if (ws.chain_size() != chain_size()) {
      std::ostringstream msg;
      msg << "workspace: made for a chain of " << ws.chain_size() << " joints, this robot has " << chain_size();
      throw Error(errc::wrong_shape, msg.str());
    }
  }

  /// Rebuilds the compiled chain from links_ and joints_; every change of either ends here.
  void compile() {
    kernel::Chain chain;
    std::vector<Eigen::Matrix4d> F;
    for (const Link& link : links_) {
      F.push_back(link.F.matrix());
      chain.kind.push_back(link.type == JointType::Prismatic ? kernel::Chain::Prismatic
                           : link.type == JointType::Screw   ? kernel::Chain::Screw
                                                             : kernel::Chain::Revolute);
      chain.pitch.push_back(link.pitch);
      chain.variable.push_back(link.variable);
      chain.multiplier.push_back(link.multiplier);
      chain.offset.push_back(link.offset);
    }
    link_steps_.clear();
    for (const Link& link : links_) {
      kernel::LinkStep step;
      step.F = kernel::Rigid(link.F);
      step.L = kernel::Rigid(link.L);
      step.kind = link.type == JointType::Prismatic ? kernel::Chain::Prismatic
                  : link.type == JointType::Screw   ? kernel::Chain::Screw
                                                    : kernel::Chain::Revolute;
      step.pitch = link.pitch;
      link_steps_.push_back(step);
    }
    base_rigid_ = kernel::Rigid(Eigen::Isometry3d(base_));
    chain.dof = dof();
    chain.F_end = F_end_.matrix();
    chain.has_mimic = has_followers_;
    kernel::plan_batch_walk(chain, F);
    chain_ = std::move(chain);
  }

  /// The batched FK and Jacobians: packs of the active level's lanes through its kernel, the
  /// rest through its single path, split over threads.
  void batch(const double* Q, std::size_t N, Frame frame, Order order, double* J_out, double* T_out,
             int threads) const {
    const int n = dof();
    const kernel::Level& level = kernel::active();
    check_batch(Q, N);
    const std::size_t lanes = std::size_t(level.lanes);
    const std::size_t packs = N / lanes;  // whole packs; the rest of N goes through the single path
    kernel::BatchJob job;
    job.Q = Q, job.N = N, job.order = order, job.J = J_out, job.T = T_out;
    job.stream = N * sizeof(double) * ((J_out ? 6 * n : 0) + (T_out ? 16 : 0)) > kernel::stream_threshold();
    if (packs == 0) {  // a few configurations: the single path on this thread's kept buffers
      for (std::size_t k = 0; k < N; ++k) evaluate_one(level, Q + k * n, k, frame, order, J_out, T_out, kept_single());
      return;
    }
    ThreadPool& pool = ThreadPool::shared();
    std::size_t workers = threads > 0 ? std::size_t(threads) : pool.threads();
    workers = std::max<std::size_t>(1, std::min({workers, pool.threads(), N / 256}));  // >= 256 configurations each
    const auto run = [&](std::size_t first_pack, std::size_t last_pack) {
      thread_local std::unique_ptr<kernel::BatchBuffers> kept;  // per thread, made again only for a larger robot
      if (!kept || kept->chain_capacity < chain_size() || kept->dof_capacity < n) {
        kept = std::make_unique<kernel::BatchBuffers>(chain_size(), n);
      }
      level.evaluate_batch(chain_, frame, job, first_pack, last_pack, *kept);
    };
    const auto rest = [&] {
      for (std::size_t k = packs * lanes; k < N; ++k)
        evaluate_one(level, Q + k * n, k, frame, order, J_out, T_out, kept_single());
    };
    if (workers == 1) {
      run(0, packs);
      rest();
      return;
    }
    // The threads take blocks of packs in turn until none is left, so that a worker that
    // wakes late takes less, or none. A sleeping worker takes tens of microseconds to wake
    // (ThreadPool): worth it for a long batch, or where batches follow each other and the
    // workers then spin between them.
    const bool wake = N >= 2048 || pool.warm();
    const std::size_t block = 128 / lanes;  // 128 configurations
    const std::size_t blocks = (packs + block - 1) / block;
    std::atomic<std::size_t> next_block{0};
    pool.run(
        workers,
        [&](std::size_t task) {
          for (std::size_t b; (b = next_block.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
            run(b * block, std::min(packs, (b + 1) * block));
          }
          if (task == 0) rest();
        },
        wake);
  }

  /// This thread's buffers for the single path of batches (made again for another chain length).
  kernel::SingleBuffers& kept_single() const {
    thread_local std::unique_ptr<kernel::SingleBuffers> kept;
    if (!kept || kept->chain_size() != chain_size()) kept = std::make_unique<kernel::SingleBuffers>(chain_size());
    return *kept;
  }

  /// Configuration k of a batch through the single path of `level`.
  void evaluate_one(const kernel::Level& level, const double* q, std::size_t k, Frame frame, Order order, double* J_out,
                    double* T_out, kernel::SingleBuffers& b) const {
    const int n = dof();
    level.evaluate_one(chain_, q, J_out ? &frame : nullptr, b);
    if (J_out) write_columns(b, order, J_out + 6 * n * k);
    if (T_out) kernel::store_pose(b.T_w_e, T_out + 16 * k);
  }

  /// The Jacobian of b.columns, row-major 6 x dof at J, rows in `order`.
  void write_columns(const kernel::SingleBuffers& b, Order order, double* J) const {
    const int n = dof();
    const int row_w = order == Order::WV ? ANGULAR : LINEAR;
    const int row_v = order == Order::WV ? LINEAR : ANGULAR;
    if (chain_.has_mimic) std::fill(J, J + 6 * n, 0.0);
    for (int i = 0; i < chain_size(); ++i) {
      const double* w = &b.columns[6 * i];
      const int col = chain_.variable[i];
      const double m = chain_.has_mimic ? chain_.multiplier[i] : 1.0;
      for (int k = 0; k < 3; ++k) {
        double& J_w = J[(row_w + k) * n + col];
        double& J_v = J[(row_v + k) * n + col];
        J_w = chain_.has_mimic ? J_w + m * w[k] : w[k];
        J_v = chain_.has_mimic ? J_v + m * w[3 + k] : w[3 + k];
      }
    }
  }

  std::vector<Link> links_;
  std::vector<JointInfo> joints_;  // one per link
  std::vector<OffChainJoint> off_chain_;  // in the order of their variables
  std::vector<int> variables_;  // per joint variable: its chain index, or chain_size() + j for off_chain_[j]
  bool has_followers_ = false;
  Eigen::Isometry3d F_end_ = Eigen::Isometry3d::Identity();
  kernel::Chain chain_;  // compiled from links_ and joints_ by compile()
  std::vector<kernel::LinkStep> link_steps_;  // the link walk (frames, jacobians), by compile()
  kernel::Rigid base_rigid_;                   // base_, as the link walk reads it
  std::vector<std::string> link_names_;        // chain_size() + 1
  std::vector<NamedFrame> named_frames_;
  Eigen::Matrix4d base_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool_ = Eigen::Matrix4d::Identity();
  std::string name_;
};

inline Workspace::Workspace(const Robot& robot) : buffers_(robot.chain_size()), links_(robot.chain_size()) {}

}  // namespace diffkin
