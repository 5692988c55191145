// The bodies of robot.hpp's declarations, in the order declared there, but for the compilation
// of DH and PoE descriptions (compile_dh.inl, compile_poe.inl) and the batches (batch.inl).
// robot.hpp includes this file at its end; it is not meant to be included alone.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace diffkin {

inline Eigen::Isometry3d FrameOnLink::T_link_frame() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) T.linear()(row, col) = T_link_frame_.R[3 * row + col];
    T.translation()[row] = T_link_frame_.p[row];
  }
  return T;
}

inline Workspace::Workspace(const Robot& robot) : buffers_(robot.chain_size()), links_(robot.chain_size()) {}

inline Eigen::Matrix4d Workspace::end_effector() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) T(row, col) = buffers_.T_w_e.R[3 * col + row];
  }
  for (int row = 0; row < 3; ++row) T(row, 3) = buffers_.T_w_e.p[row];
  return T;
}

inline Robot Robot::from_chain(const std::vector<ChainJoint>& joints, const Eigen::Isometry3d& F_end,
                               const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) {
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

inline Robot Robot::with_base_tool(const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const {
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

inline Robot Robot::with_joint_info(std::vector<JointInfo> info, std::vector<OffChainJoint> off_chain) const {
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

inline int Robot::variable_chain_index(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? v : -1;
}

inline const std::string& Robot::variable_name(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? joints_[v].name : off_chain_[v - chain_size()].name;
}

inline JointType Robot::variable_type(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? links_[v].type : off_chain_[v - chain_size()].type;
}

inline double Robot::variable_pitch(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? links_[v].pitch : 0.0;
}

inline double Robot::variable_lower(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? joints_[v].lower : off_chain_[v - chain_size()].lower;
}

inline double Robot::variable_upper(int k) const {
  const int v = variables_.at(k);
  return v < chain_size() ? joints_[v].upper : off_chain_[v - chain_size()].upper;
}

inline const std::string& Robot::leader_name(const Mimic& mimic) const {
  return mimic.leader < chain_size() ? joints_.at(mimic.leader).name : off_chain_.at(mimic.leader - chain_size()).name;
}

inline Robot Robot::with_name(std::string name) const {
  Robot copy = *this;
  copy.name_ = std::move(name);
  return copy;
}

inline Robot Robot::with_frames(std::vector<std::string> link_names, std::vector<NamedFrame> named_frames) const {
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

inline FrameOnLink Robot::frame(int link, const Eigen::Isometry3d& T_link_frame) const {
  if (link < 0 || link > chain_size()) {
    throw Error(errc::out_of_range,
                "link: expected an index in 0.." + std::to_string(chain_size()) + ", got " + std::to_string(link));
  }
  se3::check_rigid(T_link_frame.matrix(), "frame on link " + std::to_string(link));
  return FrameOnLink(link, T_link_frame);
}

inline FrameOnLink Robot::frame(const std::string& name, const Eigen::Isometry3d& T_frame_f) const {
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

inline FrameOnLink Robot::point(const std::string& name, const Eigen::Vector3d& p) const {
  if (!p.allFinite()) throw Error(errc::non_finite, "point on \"" + name + "\": expected 3 finite numbers");
  return frame(name, Eigen::Isometry3d(Eigen::Translation3d(p)));
}

inline std::vector<FrameOnLink> Robot::link_frames() const {
  std::vector<FrameOnLink> out;
  for (int i = 1; i <= chain_size(); ++i) out.push_back(FrameOnLink(i, Eigen::Isometry3d::Identity()));
  return out;
}

inline void Robot::jacobians(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                             const std::vector<FrameOnLink>& frames, double* J_out, double* T_out, Order order) const {
  check_input(q, ws);
  check_frames(frames);
  jacobians_of(q.data(), frame, ws.buffers_, ws.links_, frames, J_out, T_out, order);
}

template <class Derived>
inline Eigen::Matrix4d Robot::fk_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                                          const Eigen::MatrixBase<Derived>& J_out, Order order) const {
  jacobian(q, frame, ws, J_out, order);
  return ws.end_effector();
}

inline Eigen::Matrix4d Robot::fk(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
  check_input(q, ws);
  kernel::active().evaluate_one(chain_, q.data(), nullptr, ws.buffers_);
  return ws.end_effector();
}

inline std::vector<Eigen::Matrix4d> Robot::frames(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const {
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

template <class Derived>
inline void Robot::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                            const Eigen::MatrixBase<Derived>& J_out, Order order) const {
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

inline Screws Robot::screws(PoeForm form) const {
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

inline std::vector<Eigen::Matrix4d> Robot::chain_frames_home() const {
  std::vector<Eigen::Matrix4d> out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const Link& link : links_) {
    T = T * link.F;
    out.push_back(T.matrix());
  }
  out.push_back((T * F_end_).matrix());
  return out;
}

inline Eigen::Matrix4d Robot::home() const {
  Eigen::Isometry3d T = Eigen::Isometry3d(se3::inverse(base_));
  for (const Link& link : links_) T = T * link.F;
  return (T * F_end_ * Eigen::Isometry3d(se3::inverse(tool_))).matrix();
}

inline Robot Robot::to_poe(PoeForm form) const {
  return from_poe(screws(form), home(), form, base_, tool_).with_joint_info(joints_, off_chain_).with_name(name_);
}

inline Robot Robot::finish() const {
  Robot robot = with_joint_info(std::vector<JointInfo>(links_.size()));
  robot.link_names_ = {"base"};
  for (int i = 1; i <= chain_size(); ++i) robot.link_names_.push_back("link" + std::to_string(i));
  return robot;
}

inline void Robot::joint_values(const double* q, double* value) const {
  for (int i = 0; i < chain_size(); ++i) {
    value[i] = chain_.has_mimic ? chain_.multiplier[i] * q[chain_.variable[i]] + chain_.offset[i] : q[i];
  }
}

inline void Robot::check_frames(const std::vector<FrameOnLink>& frames) const {
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].link_ > chain_size()) {
      throw Error(errc::out_of_range, "frames[" + std::to_string(f) + "]: on link " + std::to_string(frames[f].link_) +
                                          ", but this robot has links 0.." + std::to_string(chain_size()));
    }
  }
}

inline void Robot::refuse_value(double q, const std::string& where) {
  std::ostringstream msg;
  msg << where
      << (std::isfinite(q) ? ": expected a joint value of magnitude at most 1e100, got "
                           : ": expected a finite joint value, got ")
      << q;
  throw Error(std::isfinite(q) ? errc::out_of_range : errc::non_finite, msg.str());
}

inline void Robot::jacobians_of(const double* q, Frame frame, kernel::SingleBuffers& values, kernel::LinkBuffers& b,
                                const std::vector<FrameOnLink>& frames, double* J_out, double* T_out,
                                Order order) const {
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

inline void Robot::check_input(const Eigen::Ref<const Eigen::VectorXd>& q, const Workspace& ws) const {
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

inline void Robot::compile() {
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

}  // namespace diffkin
